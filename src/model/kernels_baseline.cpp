// The hot kernels for the architecture's baseline, built with the component's flags: SSE2 on
// x86-64; on AArch64, whose baseline already has the NEON variant (kernels_neon.cpp), the
// portable one-float-per-vector code, so that the NEON kernels have a reference to be tested
// against and CSG_CPU=baseline means the same "no hand-written vectors" everywhere but x86-64.
#if defined(__aarch64__)
#define CSG_KERNELS_SCALAR 1
#endif
#define CSG_KERNELS_NAME kernels_baseline
#include "kernels_isa.inc"
