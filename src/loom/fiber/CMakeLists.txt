add_library(loom_fiber STATIC
                 bcsdf.h
                 bcsdf_sample.h
                 check_parameter.h
                 chiang.h
                 fiber_frame.h
    furnace.cpp  furnace.h
                 lobes.h
                 outgoing_direction.h
                 thread.h
)
target_link_libraries(loom_fiber PUBLIC loom_math loom_core PRIVATE loom_warnings)
