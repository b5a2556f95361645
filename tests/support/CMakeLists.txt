# The compiled fixtures of tests/support/ that the benchmarks share (the rest of the folder
# is header-only, for the tests alone). Included as "support/<name>.h".
add_library(loom_test_support STATIC hair_ball.cpp hair_ball.h)
target_include_directories(loom_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(loom_test_support PUBLIC loom_render PRIVATE loom_warnings)
