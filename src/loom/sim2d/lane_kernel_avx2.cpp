// The lane tracer's kernels (2D and rough 3D) for AVX2 CPUs (built with -mavx2;
// lane_kernel.h).
#define LOOM_LANE_KERNEL trace_avx2
#define LOOM_ROUGH_KERNEL trace_rough_avx2
#include "lane_kernel.h"
#include "rough_lane_kernel.h"
