find_package(GTest REQUIRED)
include(GoogleTest)

# loom_test_suite(NAME LABEL label SOURCES ... LIBS ...): one GoogleTest binary per module and
# label. Label "fast" is the default suite (minutes in all); "slow" holds the long statistical
# runs (pbrt's full sample counts), run separately.
function(loom_test_suite name)
    cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main loom_warnings)
    gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

loom_test_suite(core_tests LABEL fast
    SOURCES core/atomic_file_test.cpp core/error_test.cpp core/error_line_test.cpp
            core/parallel_test.cpp
            core/progress_test.cpp core/rng_test.cpp
    LIBS loom_core)
# rng_test holds Rng to pcg-cpp's pcg32, the reference implementation of PCG32.
target_include_directories(core_tests SYSTEM PRIVATE ${PCG_INCLUDE_DIR})

loom_test_suite(math_tests LABEL fast
    SOURCES math/bspline_test.cpp math/frame_test.cpp math/fresnel_test.cpp
            math/microfacet_test.cpp
            math/sampling_test.cpp math/special_test.cpp math/spectrum_test.cpp
    LIBS loom_math)

loom_test_suite(fiber_tests LABEL fast
    SOURCES fiber/chiang_derivative_test.cpp fiber/chiang_sampling_test.cpp
            fiber/chiang_test.cpp fiber/fiber_frame_test.cpp fiber/furnace_test.cpp
            fiber/parameters_test.cpp fiber/thread_derivative_test.cpp fiber/thread_sampling_test.cpp
            fiber/thread_test.cpp
    LIBS loom_fiber)

loom_test_suite(fiber_slow_tests LABEL slow
    SOURCES fiber/chiang_slow_test.cpp fiber/thread_slow_test.cpp
    LIBS loom_fiber)

loom_test_suite(sim2d_tests LABEL fast
    SOURCES sim2d/angle_bins_test.cpp sim2d/circle_grid_test.cpp sim2d/cross_section_test.cpp
            sim2d/lane_fresnel_test.cpp sim2d/lane_tracer_test.cpp sim2d/ray_tally_test.cpp
            sim2d/rough_trace_test.cpp sim2d/shard_test.cpp sim2d/simulation_test.cpp
    LIBS loom_sim2d)
# The test includes the kernels' header lane_simd.h, whose 32-byte vectors pass between
# functions of that one file (as in the kernels' own files) and most of whose functions
# (internal to the file) it does not call.
set_source_files_properties(sim2d/lane_fresnel_test.cpp PROPERTIES COMPILE_OPTIONS
    "-Wno-psabi;-Wno-unused-function")

loom_test_suite(sim2d_slow_tests LABEL slow
    SOURCES sim2d/sim2d_slow_test.cpp
    LIBS loom_sim2d)

loom_test_suite(yarn_slow_tests LABEL slow
    SOURCES yarn/relax_slow_test.cpp
    LIBS loom_yarn)

loom_test_suite(yarn_tests LABEL fast
    SOURCES yarn/contact_grid_test.cpp yarn/cover_test.cpp yarn/gauss_newton_test.cpp
            yarn/plies_test.cpp
            yarn/relax_test.cpp
            yarn/weave_draft_test.cpp
            yarn/weave_test.cpp
    LIBS loom_yarn)

loom_test_suite(render_tests LABEL fast
    SOURCES render/direct_lighting_test.cpp render/fabric_test.cpp render/hit_point_test.cpp render/curve_frame_test.cpp
            render/highlight_band_test.cpp
            render/image_compare_test.cpp
            render/light_test.cpp render/pixel_loop_test.cpp render/render_test.cpp render/two_scale_walk_test.cpp
    LIBS loom_render loom_test_support)

loom_test_suite(inverse_tests LABEL fast
    SOURCES inverse/invert_test.cpp inverse/invert_models_test.cpp
        inverse/photo_lighting_test.cpp inverse/replay_test.cpp inverse/synthetic_test.cpp
        inverse/uncertainty_test.cpp
    LIBS loom_inverse)

loom_test_suite(predict_tests LABEL fast
    SOURCES predict/cloth_cylinder_test.cpp
    LIBS loom_predict loom_io)
target_compile_definitions(predict_tests PRIVATE LOOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

loom_test_suite(io_tests LABEL fast
    SOURCES io/fiber_models_test.cpp io/fuzz_regression_test.cpp
            io/scene/scene_build_test.cpp io/scene/scene_xml_test.cpp
            io/scene/yarn_bsdfs_test.cpp
            io/formats/circles_file_test.cpp io/formats/curve_file_test.cpp
            io/formats/image_file_test.cpp io/formats/mesh_file_test.cpp
            io/formats/wif_file_test.cpp
            io/schemas/capture_json_test.cpp io/schemas/fiber_json_test.cpp
            io/schemas/fit_json_test.cpp io/schemas/json_read_test.cpp
            io/schemas/sim2d_json_test.cpp io/schemas/sim2d_part_test.cpp
            io/schemas/sim2d_read_test.cpp
    LIBS loom_io OpenEXR::OpenEXR JPEG::JPEG)
target_compile_definitions(io_tests PRIVATE LOOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

loom_test_suite(app_tests LABEL fast
    SOURCES apps/cli_error_line_test.cpp apps/cli_invert_test.cpp apps/cli_render_test.cpp
            apps/cli_shard_test.cpp apps/cli_test.cpp
    LIBS loom_io loom_core nlohmann_json::nlohmann_json)
loom_test_suite(app_slow_tests LABEL slow
    SOURCES apps/cli_predict_slow_test.cpp
    LIBS loom_io loom_core)
foreach(suite app_tests app_slow_tests)
    target_compile_definitions(${suite} PRIVATE LOOM_EXE="$<TARGET_FILE:loom>"
        LOOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${suite} loom)
endforeach()

loom_test_suite(fit_tests LABEL fast
    SOURCES fit/adam_test.cpp fit/azimuthal_curve_test.cpp fit/fitter_test.cpp
            fit/levenberg_marquardt_test.cpp fit/models_test.cpp fit/parameters_test.cpp
    LIBS loom_fit loom_sim2d)

# The commands of README.md and docs/*.md (their ```sh blocks), run in a scratch directory
# with small counts (tests/docs/run_doc_commands.py); the full `loom predict` runs in "slow".
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(doc_commands ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doc_commands.py ${PROJECT_SOURCE_DIR}
    ${PROJECT_BINARY_DIR})
add_test(NAME DocCommands COMMAND Python3::Interpreter ${doc_commands})
set_tests_properties(DocCommands PROPERTIES LABELS fast TIMEOUT 600)
add_test(NAME DocCommandsSlow COMMAND Python3::Interpreter ${doc_commands} --slow)
set_tests_properties(DocCommandsSlow PROPERTIES LABELS slow TIMEOUT 1800)

# The Python module's tests (tests/python, pytest): one ctest test per file, against the
# module in build/python and the loom executable; the slow ones (marked slow) apart.
if(LOOM_BUILD_PYTHON)
    file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
    set(python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1"
        "LOOM_EXE=$<TARGET_FILE:loom>")
    foreach(file ${python_tests})
        get_filename_component(name ${file} NAME_WE)
        # test_*_slow.py: slow tests only; elsewhere tests marked slow run apart.
        set(kinds fast)
        file(STRINGS ${file} marked REGEX "pytest[.]mark[.]slow")
        if(name MATCHES "_slow$")
            set(kinds slow)
        elseif(marked)
            list(APPEND kinds slow)
        endif()
        foreach(kind ${kinds})
            set(select "not slow")
            if(kind STREQUAL "slow")
                set(select "slow")
            endif()
            add_test(NAME python.${name}.${kind}
                COMMAND Python3::Interpreter -m pytest -q -p no:cacheprovider -m ${select}
                    ${file}
                WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
            set_tests_properties(python.${name}.${kind} PROPERTIES LABELS ${kind}
                ENVIRONMENT "${python_env}" TIMEOUT 1800)
        endforeach()
    endforeach()
endif()
