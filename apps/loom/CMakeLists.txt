# The command line as a library (what `loom` parses and the Python module runs, python/),
# and the executable around it.
add_library(loom_cli STATIC
    arguments.cpp  arguments.h
    cloth_outputs.cpp  cloth_outputs.h
    command_line.cpp  command_line.h
                   commands.h
    fit_command.cpp
    furnace_command.cpp
    invert_command.cpp
    inversion_outputs.cpp  inversion_outputs.h
    json_output.cpp  json_output.h
    plotting.cpp   plotting.h
    predict_command.cpp
    render_command.cpp
    serve_command.cpp
    sim2d_command.cpp
    weave_command.cpp
)
target_include_directories(loom_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(loom_cli
    PUBLIC CLI11::CLI11
    PRIVATE loom_serve loom_io loom_predict loom_inverse loom_render loom_fit loom_yarn loom_sim2d
            loom_fiber loom_core nlohmann_json::nlohmann_json loom_warnings)
# --plot runs the matplotlib script from the source tree.
target_compile_definitions(loom_cli PRIVATE LOOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(loom main.cpp)
target_link_libraries(loom PRIVATE loom_cli loom_core loom_warnings)
set_target_properties(loom PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
