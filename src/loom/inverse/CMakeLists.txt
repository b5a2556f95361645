add_library(loom_inverse STATIC
    capture.cpp  capture.h
    invert.cpp   invert.h
    inverted_params.h
    photo_lighting.cpp photo_lighting.h
    replay.cpp   replay.h
    synthetic.cpp synthetic.h
    targets.cpp  targets.h
    uncertainty.cpp uncertainty.h
)
target_link_libraries(loom_inverse PUBLIC loom_render loom_fit loom_yarn loom_core
    PRIVATE loom_warnings)
