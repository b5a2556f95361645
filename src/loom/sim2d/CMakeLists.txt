add_library(loom_sim2d STATIC
    angle_bins.cpp     angle_bins.h
    circle_grid.cpp    circle_grid.h
    cross_section.cpp  cross_section.h
    lane_kernel_avx2.cpp lane_kernel_generic.cpp lane_kernel.h lane_simd.h
    rough_lane_kernel.h tally_kernel.h
    lane_tracer.cpp    lane_tracer.h
    ray_tally.cpp      ray_tally.h
    rough_tracer.cpp   rough_tracer.h
    simulation.cpp     simulation.h
    tracer.cpp         tracer.h
)
target_link_libraries(loom_sim2d PUBLIC loom_math loom_core PRIVATE loom_warnings)
# The 8-lane kernels (the lane tracer's and the tally's): lane_kernel_avx2.cpp for CPUs
# with AVX2 and FMA (contracted into FMA: its bits differ from the generic kernel's, the
# same distribution), chosen at
# run time (LaneTracer::uses_avx2); the generic one for any x86-64 CPU, without
# contraction. Their 32-byte vectors pass between functions of one file only
# (-Wno-psabi: no ABI crosses a file).
set_source_files_properties(lane_kernel_avx2.cpp lane_kernel_generic.cpp
    PROPERTIES COMPILE_OPTIONS "-Wno-psabi")
set_property(SOURCE lane_kernel_avx2.cpp APPEND PROPERTY COMPILE_OPTIONS
    "-mavx2;-mfma;-ffp-contract=fast")
set_property(SOURCE lane_kernel_generic.cpp APPEND PROPERTY COMPILE_OPTIONS
    "-ffp-contract=off")
