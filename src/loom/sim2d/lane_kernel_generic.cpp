// The 8-lane kernels (the lane tracer's 2D and rough 3D traces, the tally's bins and
// weights) for any x86-64 CPU (SSE2; lane_kernel.h, tally_kernel.h).
#define LOOM_LANE_KERNEL trace_generic
#define LOOM_ROUGH_KERNEL trace_rough_generic
#include "lane_kernel.h"
#include "rough_lane_kernel.h"
#define LOOM_BINS_KERNEL azimuth_bins_generic
#define LOOM_WEIGHTS_KERNEL add_weights_generic
#include "tally_kernel.h"
