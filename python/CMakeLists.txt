# The Python module `loom` (docs/python.md): the package's Python half (loom/*.py)
# beside the extension loom/_loom, both in build/python/loom, importable with
# PYTHONPATH=build/python, for the interpreter the top-level CMakeLists.txt picks.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

set(package_dir ${PROJECT_BINARY_DIR}/python/loom)
pybind11_add_module(loom_python MODULE
    src/bcsdf_bindings.cpp
    src/bindings.h
    src/command_bindings.cpp
    src/module.cpp
)
set_target_properties(loom_python PROPERTIES
    OUTPUT_NAME _loom
    LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(loom_python PRIVATE loom_cli loom_io loom_inverse loom_fiber
    loom_core nlohmann_json::nlohmann_json fmt::fmt loom_warnings)

# The Python half, copied on every build (the tests import the copy).
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/loom/*.py)
foreach(source ${package_sources})
    get_filename_component(name ${source} NAME)
    add_custom_command(OUTPUT ${package_dir}/${name}
        COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${package_dir}/${name}
        DEPENDS ${source})
    list(APPEND package_copies ${package_dir}/${name})
endforeach()
add_custom_target(loom_python_package ALL DEPENDS ${package_copies})
add_dependencies(loom_python loom_python_package)
