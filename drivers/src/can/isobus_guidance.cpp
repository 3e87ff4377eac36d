#include "drivers/can/isobus_guidance.hpp"

#include "drivers/can/j1939.hpp"

namespace tt::drivers::isobus {
namespace {
// 0.25 km^-1 per bit = 2^14 raw units of Q16_16.
constexpr unsigned kShift = 14U;

hal::CanFrame guidance_frame(std::uint32_t pgn, std::uint8_t source, std::uint8_t destination) noexcept {
  hal::CanFrame f{};
  j1939::Id id{};
  id.priority = kGuidancePriority;
  id.pgn = pgn;
  id.destination = destination;
  id.source = source;
  f.id = j1939::pack(id);
  f.extended = true;
  f.dlc = 8U;
  for (auto& b : f.data) {
    b = 0xFFU;
  }
  return f;
}

TwoBit two_bit(std::uint8_t byte, unsigned shift) noexcept {
  return static_cast<TwoBit>(static_cast<std::uint8_t>((byte >> shift) & 0x3U));
}
}  // namespace

std::uint16_t encode_curvature(Curvature km_inv, bool* clamped) noexcept {
  const std::int64_t steps = fx::detail::round_shift_right(static_cast<std::int64_t>(km_inv.raw), kShift);
  std::int64_t raw = steps + static_cast<std::int64_t>(kCurvatureZeroRaw);
  bool c = false;
  if (raw < 0) {
    raw = 0;
    c = true;
  } else if (raw > static_cast<std::int64_t>(kCurvatureMaxRaw)) {
    raw = kCurvatureMaxRaw;
    c = true;
  }
  if (clamped != nullptr) {
    *clamped = c;
  }
  return static_cast<std::uint16_t>(raw);
}

bool decode_curvature(std::uint16_t raw, Curvature& km_inv) noexcept {
  if (raw > kCurvatureMaxRaw) {
    return false;
  }
  const std::int32_t steps = static_cast<std::int32_t>(raw) - static_cast<std::int32_t>(kCurvatureZeroRaw);
  km_inv = Curvature::from_raw(steps * (std::int32_t{1} << kShift));  // |steps| <= 32128: fits
  return true;
}

hal::CanFrame encode_system_command(Curvature km_inv, bool intended_to_steer, std::uint8_t source,
                                    std::uint8_t destination) noexcept {
  hal::CanFrame f = guidance_frame(kPgnGuidanceSystemCommand, source, destination);
  const std::uint16_t raw = encode_curvature(km_inv);
  f.data[0] = static_cast<std::uint8_t>(raw & 0xFFU);
  f.data[1] = static_cast<std::uint8_t>(raw >> 8U);
  f.data[2] = intended_to_steer ? kStatusIntended : kStatusNotIntended;
  return f;
}

MachineInfo decode_machine_info(const std::uint8_t (&data)[8]) noexcept {
  MachineInfo m{};
  const auto raw = static_cast<std::uint16_t>(static_cast<std::uint16_t>(data[0]) |
                                              static_cast<std::uint16_t>(static_cast<std::uint16_t>(data[1]) << 8U));
  m.curvature_valid = decode_curvature(raw, m.estimated_curvature);
  m.lockout = two_bit(data[2], 0U);
  m.readiness = two_bit(data[2], 2U);
  m.input_position = two_bit(data[2], 4U);
  m.reset_request = two_bit(data[2], 6U);
  m.limit_status = static_cast<std::uint8_t>((data[3] >> 5U) & 0x7U);
  m.exit_reason = static_cast<std::uint8_t>(data[4] & 0x3FU);
  m.remote_engage = two_bit(data[4], 6U);
  return m;
}

MachineInfo decode_machine_info(const hal::CanFrame& frame) noexcept {
  std::uint8_t d[8];
  for (std::size_t i = 0U; i < 8U; ++i) {
    d[i] = frame.data[i];
  }
  return decode_machine_info(d);
}

hal::CanFrame encode_machine_info(const MachineInfo& info, std::uint8_t source, std::uint8_t destination) noexcept {
  hal::CanFrame f = guidance_frame(kPgnGuidanceMachineInfo, source, destination);
  const std::uint16_t raw = info.curvature_valid ? encode_curvature(info.estimated_curvature) : std::uint16_t{0xFFFFU};
  f.data[0] = static_cast<std::uint8_t>(raw & 0xFFU);
  f.data[1] = static_cast<std::uint8_t>(raw >> 8U);
  f.data[2] = static_cast<std::uint8_t>((static_cast<unsigned>(info.lockout) & 0x3U) |
                                        ((static_cast<unsigned>(info.readiness) & 0x3U) << 2U) |
                                        ((static_cast<unsigned>(info.input_position) & 0x3U) << 4U) |
                                        ((static_cast<unsigned>(info.reset_request) & 0x3U) << 6U));
  f.data[3] = static_cast<std::uint8_t>(((static_cast<unsigned>(info.limit_status) & 0x7U) << 5U) | 0x1FU);
  f.data[4] = static_cast<std::uint8_t>((static_cast<unsigned>(info.exit_reason) & 0x3FU) |
                                        ((static_cast<unsigned>(info.remote_engage) & 0x3U) << 6U));
  return f;
}

}  // namespace tt::drivers::isobus
