// The lane tracer's kernels (2D and rough 3D) for any x86-64 CPU (SSE2; lane_kernel.h).
#define LOOM_LANE_KERNEL trace_generic
#define LOOM_ROUGH_KERNEL trace_rough_generic
#include "lane_kernel.h"
#include "rough_lane_kernel.h"
