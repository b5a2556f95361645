// The lane tracer's kernel for AVX2 CPUs (built with -mavx2; lane_kernel.h).
#define LOOM_LANE_KERNEL trace_avx2
#include "lane_kernel.h"
