// The 8-lane kernels (the lane tracer's 2D and rough 3D traces, the tally's bins and
// weights) for AVX2 CPUs (built with -mavx2; lane_kernel.h, tally_kernel.h).
#define LOOM_LANE_KERNEL trace_avx2
#define LOOM_ROUGH_KERNEL trace_rough_avx2
#include "lane_kernel.h"
#include "rough_lane_kernel.h"
#define LOOM_BINS_KERNEL azimuth_bins_avx2
#define LOOM_WEIGHTS_KERNEL add_weights_avx2
#include "tally_kernel.h"
