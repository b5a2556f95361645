// The lane tracer's kernel for any x86-64 CPU (SSE2; lane_kernel.h).
#define LOOM_LANE_KERNEL trace_generic
#include "lane_kernel.h"
