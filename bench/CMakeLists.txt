add_executable(loom_bench chiang_bench.cpp fit_bench.cpp sim2d_bench.cpp sim2d_yardstick.h)
target_link_libraries(loom_bench PRIVATE loom_fiber loom_fit loom_sim2d benchmark::benchmark_main
    loom_warnings)

# End-to-end render benchmark (a plain program: one run is seconds long).
add_executable(render_hairball render_hairball.cpp)
target_link_libraries(render_hairball PRIVATE loom_render loom_io loom_test_support
    loom_warnings)
add_executable(render_fabric render_fabric.cpp)
target_link_libraries(render_fabric PRIVATE loom_render loom_warnings)
add_executable(invert_roundtrip invert_roundtrip.cpp)
target_link_libraries(invert_roundtrip PRIVATE loom_inverse loom_warnings)
add_executable(invert_models invert_models.cpp)
target_link_libraries(invert_models PRIVATE loom_inverse loom_warnings)
add_executable(cloth_noise cloth_noise.cpp)
target_link_libraries(cloth_noise PRIVATE loom_predict loom_io loom_warnings)
add_executable(highlight_band highlight_band.cpp)
target_link_libraries(highlight_band PRIVATE loom_render loom_io loom_warnings)
