#include "drivers/can/actuator_command.hpp"

#include <limits>

#include "drivers/can/j1939.hpp"

namespace tt::drivers::can {
namespace {

std::int64_t scale_raw(const ActuatorConfig& c, fx::Q16_16 cmd) noexcept {
  const std::int64_t p = static_cast<std::int64_t>(cmd.raw) * static_cast<std::int64_t>(c.raw_per_unit.raw);  // Q32
  return fx::detail::round_shift_right(p, 32U) + static_cast<std::int64_t>(c.raw_offset);
}

bool fits_i16(std::int64_t v) noexcept {
  return v >= std::numeric_limits<std::int16_t>::min() && v <= std::numeric_limits<std::int16_t>::max();
}

}  // namespace

bool validate(const ActuatorConfig& c, const char** field) noexcept {
  const char* bad = nullptr;
  if (c.can_id > j1939::kIdMask) {
    bad = "can_id";
  } else if (!(c.min_command < c.max_command)) {
    bad = "min_command";
  } else if (c.raw_per_unit.raw == 0) {
    bad = "raw_per_unit";
  } else if (!fits_i16(c.raw_offset)) {
    bad = "raw_offset";
  } else if (!fits_i16(scale_raw(c, c.min_command)) || !fits_i16(scale_raw(c, c.max_command))) {
    bad = "raw_per_unit";  // the commanded range does not fit the 16-bit field
  } else if (c.period_us == 0U || c.period_us > 1000000U) {
    bad = "period_us";
  } else if (c.tx_fault_after == 0U || c.tx_fault_after > 1000U) {
    bad = "tx_fault_after";
  }
  if (field != nullptr) {
    *field = bad;
  }
  return bad == nullptr;
}

hal::CanFrame encode_actuator_command(const ActuatorConfig& c, fx::Q16_16 cmd, bool enable, std::uint8_t counter,
                                      bool* clamped) noexcept {
  bool sat = false;
  if (cmd < c.min_command) {
    cmd = c.min_command;
    sat = true;
  } else if (cmd > c.max_command) {
    cmd = c.max_command;
    sat = true;
  }
  std::int64_t raw = scale_raw(c, cmd);
  if (raw < std::numeric_limits<std::int16_t>::min()) {
    raw = std::numeric_limits<std::int16_t>::min();
    sat = true;
  } else if (raw > std::numeric_limits<std::int16_t>::max()) {
    raw = std::numeric_limits<std::int16_t>::max();
    sat = true;
  }
  if (clamped != nullptr) {
    *clamped = sat;
  }
  // Two's-complement bytes of the int16 without a signed shift.
  const auto u = static_cast<std::uint16_t>(static_cast<std::uint32_t>(raw + 65536) & 0xFFFFU);
  hal::CanFrame f{};
  f.id = c.can_id & j1939::kIdMask;
  f.extended = true;
  f.dlc = 8U;
  for (auto& b : f.data) {
    b = 0xFFU;
  }
  f.data[0] = static_cast<std::uint8_t>(u & 0xFFU);
  f.data[1] = static_cast<std::uint8_t>(u >> 8U);
  f.data[2] = static_cast<std::uint8_t>(0xFEU | (enable ? 1U : 0U));
  f.data[3] = static_cast<std::uint8_t>(0xF0U | (counter & 0x0FU));
  return f;
}

fx::Q16_16 actuator_raw_to_command(const ActuatorConfig& c, std::int16_t raw) noexcept {
  const std::int64_t counts = static_cast<std::int64_t>(raw) - static_cast<std::int64_t>(c.raw_offset);
  if (c.raw_per_unit.raw == 0) {
    return fx::Q16_16::zero();
  }
  // cmd = counts / raw_per_unit: Q16.16 result = counts * 2^32 / rpu.raw, rounded.
  const std::int64_t num = counts * (std::int64_t{1} << 32);  // |counts| < 2^17: fits
  return fx::Q16_16::from_raw(fx::detail::saturate<std::int32_t>(fx::detail::round_div(num, c.raw_per_unit.raw)));
}

void ActuatorChannel::service(hal::CanBus& bus, std::uint64_t now_us) noexcept {
  const bool due = !started_ || (now_us - last_tx_us_) >= cfg_.period_us;
  if (!due && !tx_.pending()) {
    return;
  }
  if (due) {
    started_ = true;
    last_tx_us_ = now_us;
  }
  bool clamped = false;
  tx_.stage(encode_actuator_command(cfg_, cmd_, enable_, counter_, &clamped));
  if (clamped && due) {
    ++counters_.commands_clamped;
  }
  if (tx_.flush(bus) == hal::CanTxResult::Ok) {
    counter_ = static_cast<std::uint8_t>((counter_ + 1U) & 0x0FU);
  }
}

}  // namespace tt::drivers::can
