add_library(loom_sim2d STATIC
    circle_grid.cpp    circle_grid.h
    cross_section.cpp  cross_section.h
    rough_tracer.cpp   rough_tracer.h
    simulation.cpp     simulation.h
    tracer.cpp         tracer.h
)
target_link_libraries(loom_sim2d PUBLIC loom_math loom_core PRIVATE loom_warnings)
