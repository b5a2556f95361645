add_executable(loom
    arguments.cpp  arguments.h
    cloth_outputs.cpp  cloth_outputs.h
                   commands.h
    fit_command.cpp
    furnace_command.cpp
    invert_command.cpp
    inversion_outputs.cpp  inversion_outputs.h
    json_output.cpp  json_output.h
    main.cpp
    plotting.cpp   plotting.h
    predict_command.cpp
    render_command.cpp
    sim2d_command.cpp
    weave_command.cpp
)
target_link_libraries(loom PRIVATE loom_io loom_predict loom_inverse loom_render loom_fit loom_yarn loom_sim2d loom_fiber loom_core CLI11::CLI11
    nlohmann_json::nlohmann_json loom_warnings)
# --plot runs the matplotlib script from the source tree.
target_compile_definitions(loom PRIVATE LOOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(loom PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
