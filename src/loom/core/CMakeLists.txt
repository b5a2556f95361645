add_library(loom_core STATIC
    atomic_file.cpp  atomic_file.h
    error.cpp        error.h
    error_line.cpp   error_line.h
    interrupt.cpp    interrupt.h
    log.cpp          log.h
    parallel.cpp     parallel.h
    progress.cpp     progress.h
    rng.cpp          rng.h
                     timer.h
)
target_include_directories(loom_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(loom_core
    PUBLIC TBB::tbb spdlog::spdlog fmt::fmt loom_options
    PRIVATE loom_warnings)
