add_library(loom_sim2d STATIC
    circle_grid.cpp    circle_grid.h
    cross_section.cpp  cross_section.h
    lane_kernel_avx2.cpp lane_kernel_generic.cpp lane_kernel.h
    lane_tracer.cpp    lane_tracer.h
    rough_tracer.cpp   rough_tracer.h
    simulation.cpp     simulation.h
    tracer.cpp         tracer.h
)
target_link_libraries(loom_sim2d PUBLIC loom_math loom_core PRIVATE loom_warnings)
# The lane tracer's two kernels compute the same bits: no contraction into FMA, and the
# AVX2 one only where the CPU has it (LaneTracer::uses_avx2). Their 32-byte vectors pass
# between functions of one file only (-Wno-psabi: no ABI crosses a file).
set_source_files_properties(lane_kernel_avx2.cpp lane_kernel_generic.cpp
    PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
set_property(SOURCE lane_kernel_avx2.cpp APPEND PROPERTY COMPILE_OPTIONS "-mavx2")
