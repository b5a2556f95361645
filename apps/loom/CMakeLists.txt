add_executable(loom
    commands.h
    furnace_command.cpp
    main.cpp
)
target_link_libraries(loom PRIVATE loom_fiber loom_core CLI11::CLI11 nlohmann_json::nlohmann_json
    loom_warnings)
set_target_properties(loom PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
