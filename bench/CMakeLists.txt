add_executable(loom_bench chiang_bench.cpp)
target_link_libraries(loom_bench PRIVATE loom_fiber benchmark::benchmark_main loom_warnings)
