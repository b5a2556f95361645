# libFuzzer targets, one per reader of src/loom/io (docs/fuzzing.md). Configured by
# -DLOOM_BUILD_FUZZ=ON with clang, which the top-level CMakeLists.txt turns into ASan +
# UBSan + coverage instrumentation of every Loom target; scripts/fuzz.sh builds and runs
# them in build-fuzz/. `cmake --build build-fuzz --target fuzzers` builds them all.

# What every target shares: the per-process scratch files and the catch of loom::Error.
add_library(loom_fuzz_support STATIC fuzz_support.cpp fuzz_support.h fit_target.h)
target_link_libraries(loom_fuzz_support PUBLIC loom_io PRIVATE loom_warnings)
target_compile_definitions(loom_fuzz_support
    PRIVATE LOOM_FUZZ_ASSETS="${CMAKE_CURRENT_SOURCE_DIR}/assets")

# fuzz_<name> is built from fuzz_<name>.cpp and seeded from corpus/<name>/.
set(LOOM_FUZZ_TARGETS
    wif scene_xml scene_build patch thread sim2d sim3d sim2d_part capture circles obj ply
    curve hair exr png_jpeg pfm serve_settings)
add_custom_target(fuzzers)
foreach(name IN LISTS LOOM_FUZZ_TARGETS)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE loom_fuzz_support loom_warnings)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers fuzz_${name})
endforeach()
target_link_libraries(fuzz_serve_settings PRIVATE loom_serve)
