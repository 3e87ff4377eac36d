// Pinned float libm for the bit-exact PIL agreement check (m7.pil_agreement, "exact libm"
// pair): linked with -Wl,--wrap=<fn> into a second image and a second host twin, it replaces
// the float32 transcendental functions by the double-precision ones rounded to float. glibc's
// and newlib's sinf/cosf/tanf differ by 1 ulp on roughly 10 % of arguments (docs/pil.md); their
// double versions rounded to float agree except on double-rounding ties (probability ~2^-29
// per call). With these, the only remaining host/target difference would be the compiled code.
// Test-only: the deployable images use the target libm unchanged.
#include <cmath>

extern "C" {  // MISRA-DEV DEV-5.10.1-01 linker --wrap names (reserved identifiers), test images only
float __wrap_sinf(float x);
float __wrap_cosf(float x);
void __wrap_sincosf(float x, float* s, float* c);
float __wrap_tanf(float x);
float __wrap_atanf(float x);
float __wrap_asinf(float x);
float __wrap_atan2f(float y, float x);
}

float __wrap_sinf(float x) { return static_cast<float>(std::sin(static_cast<double>(x))); }
float __wrap_cosf(float x) { return static_cast<float>(std::cos(static_cast<double>(x))); }
void __wrap_sincosf(float x, float* s, float* c) {
  *s = static_cast<float>(std::sin(static_cast<double>(x)));
  *c = static_cast<float>(std::cos(static_cast<double>(x)));
}
float __wrap_tanf(float x) { return static_cast<float>(std::tan(static_cast<double>(x))); }
float __wrap_atanf(float x) { return static_cast<float>(std::atan(static_cast<double>(x))); }
float __wrap_asinf(float x) { return static_cast<float>(std::asin(static_cast<double>(x))); }
float __wrap_atan2f(float y, float x) {
  return static_cast<float>(std::atan2(static_cast<double>(y), static_cast<double>(x)));
}
