// libFuzzer harness: the board configuration parser. Properties (abort = finding): bounded
// error list, every recorded key NUL-terminated, and an accepted configuration passes every
// validator the board relies on (calibration record incl. CRC, CAN node, string fields).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "drivers/config/board_config.hpp"
#include "drivers/sensors/calibration.hpp"

namespace cfg = tt::drivers::config;

namespace {
template <std::size_t N>
bool terminated(const char (&s)[N]) {
  return std::memchr(s, '\0', N) != nullptr;
}
/// An accepted pedal calibration (record v3) has a span and its fault rails outside it, fitted
/// or not (docs/plcmap.md, docs/pedalcal.md).
bool pedal_ok(const tt::drivers::sensors::PedalCalibration& p) {
  const std::uint16_t lo = p.zero_counts < p.full_counts ? p.zero_counts : p.full_counts;
  const std::uint16_t hi = p.zero_counts < p.full_counts ? p.full_counts : p.zero_counts;
  return lo < hi && p.open_below <= lo && p.short_above >= hi;
}
cfg::BoardConfig g_out;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const cfg::ConfigResult r = cfg::parse_board_config(reinterpret_cast<const char*>(data), size, g_out);
  if (r.error_count > cfg::kMaxErrors) {
    std::abort();
  }
  for (std::size_t i = 0U; i < r.error_count; ++i) {
    if (!terminated(r.errors[i].key) || r.errors[i].message == nullptr) {
      std::abort();
    }
  }
  if (r.ok()) {
    if (!tt::drivers::sensors::validate(g_out.calibration).ok() || !tt::drivers::can::validate(g_out.can, nullptr) ||
        !terminated(g_out.can_interface) || !terminated(g_out.gnss_device) || !terminated(g_out.path_file) ||
        !terminated(g_out.adc_pot_path) || !terminated(g_out.adc_drawbar_path) || !terminated(g_out.adc_hitch_path) ||
        !terminated(g_out.gnss2_device) || !terminated(g_out.adc_pedal_path) ||
        (g_out.calibration.pedal_fitted == 1U) != (g_out.adc_pedal_path[0] != '\0') ||
        g_out.calibration.pedal_fitted > 1U || !pedal_ok(g_out.calibration.pedal) ||
        g_out.calibration.hitch_fitted > 1U || g_out.origin.lat_deg > 90.0 ||
        g_out.origin.lat_deg < -90.0) {
      std::abort();
    }
  }
  return 0;
}
