// libm probe (docs/pil.md): how often sinf / cosf / tanf are not the correctly rounded float of
// the double-precision result, on 262144 arguments evenly spaced in [-1.6, 1.6] (the range of the
// steering and heading angles). Built as the image m7_libm_probe (newlib) and as libm_probe in the
// host twin project (glibc); neither is a test, both print "<fn> <count differing> <max ulp>".
#include <cmath>
#include <cstdint>
#include <cstring>

#ifdef TT_PROBE_M7
#include "semihosting.hpp"
namespace {
void out(const char* n, std::uint32_t c, std::uint32_t d) {
  namespace sh = tt::board::semihost;
  sh::write(n);
  sh::write(" ");
  sh::write_uint(c);
  sh::write(" ");
  sh::write_uint(d);
  sh::write_line("");
}
}  // namespace
#define TT_PROBE_ENTRY extern "C" int tt_image_main()
#else
#include <cstdio>
namespace {
void out(const char* n, std::uint32_t c, std::uint32_t d) { std::printf("%s %u %u\n", n, c, d); }
}  // namespace
#define TT_PROBE_ENTRY int main()
#endif

namespace {
std::int32_t bits(float f) {
  std::int32_t b = 0;
  std::memcpy(&b, &f, sizeof b);
  return b;
}
volatile float g_scale = 1.0F;  // keeps the compiler from folding the calls
}  // namespace

TT_PROBE_ENTRY {
  constexpr std::uint32_t kN = 262144U;
  const char* names[3] = {"sinf", "cosf", "tanf"};
  for (int fn = 0; fn < 3; ++fn) {
    std::uint32_t n = 0U;
    std::uint32_t max_ulp = 0U;
    for (std::uint32_t i = 0U; i < kN; ++i) {
      const float x = g_scale * (-1.6F + 3.2F * static_cast<float>(i) / static_cast<float>(kN));
      const double xd = static_cast<double>(x);
      const float y = fn == 0 ? std::sin(x) : (fn == 1 ? std::cos(x) : std::tan(x));
      const float r = static_cast<float>(fn == 0 ? std::sin(xd) : (fn == 1 ? std::cos(xd) : std::tan(xd)));
      const std::int32_t d = bits(y) - bits(r);
      const auto ad = static_cast<std::uint32_t>(d < 0 ? -d : d);
      n += ad != 0U ? 1U : 0U;
      max_ulp = ad > max_ulp ? ad : max_ulp;
    }
    out(names[fn], n, max_ulp);
  }
  return 0;
}
