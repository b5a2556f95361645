add_library(loom_predict STATIC
    cloth_cylinder.cpp  cloth_cylinder.h
    predict.cpp         predict.h
)
target_link_libraries(loom_predict PUBLIC loom_inverse loom_render loom_yarn loom_core
    PRIVATE loom_warnings)
