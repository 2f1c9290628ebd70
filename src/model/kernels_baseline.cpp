// The hot kernels for the architecture's baseline (x86-64: SSE2), built with the component's flags.
#define CSG_KERNELS_NAME kernels_baseline
#include "kernels_isa.inc"
