// SAE J1939-21 / ISO 11783-3 29-bit identifier packing and unpacking.
//
//   bits 28..26  priority (0 = highest, 7 = lowest)
//   bit  25      extended data page (EDP)
//   bit  24      data page (DP)
//   bits 23..16  PDU format (PF)
//   bits 15..8   PDU specific (PS): destination address if PF < 240 (PDU1), group extension
//                if PF >= 240 (PDU2)
//   bits  7..0   source address (SA)
//
// The parameter group number (PGN) is EDP:DP:PF:PS with PS forced to 0 for PDU1 formats.
#pragma once

#include <cstdint>

namespace tt::drivers::j1939 {

inline constexpr std::uint8_t kGlobalAddress = 0xFFU;  ///< broadcast destination
inline constexpr std::uint8_t kNullAddress = 0xFEU;    ///< "no address claimed"
inline constexpr std::uint32_t kIdMask = 0x1FFFFFFFU;

struct Id {
  std::uint8_t priority = 6U;     ///< 0..7
  std::uint32_t pgn = 0U;         ///< 18-bit PGN (PS = 0 for PDU1)
  std::uint8_t destination = kGlobalAddress;  ///< PDU1 only; kGlobalAddress for PDU2
  std::uint8_t source = kNullAddress;
};

/// True for PDU1 (destination-specific) PGNs.
[[nodiscard]] constexpr bool is_pdu1(std::uint32_t pgn) noexcept { return ((pgn >> 8U) & 0xFFU) < 240U; }

/// Pack into a 29-bit identifier. Out-of-range fields are masked to their width; for PDU1
/// PGNs the low byte of `pgn` is ignored and replaced by the destination.
[[nodiscard]] constexpr std::uint32_t pack(const Id& id) noexcept {
  const std::uint32_t prio = static_cast<std::uint32_t>(id.priority & 0x7U) << 26U;
  const std::uint32_t pgn = id.pgn & 0x3FFFFU;
  std::uint32_t ps = pgn & 0xFFU;
  if (is_pdu1(pgn)) {
    ps = id.destination;
  }
  const std::uint32_t upper = (pgn >> 8U) & 0x3FFU;  // EDP, DP, PF
  return prio | (upper << 16U) | (ps << 8U) | id.source;
}

/// Unpack a 29-bit identifier (bits above 28 are ignored).
[[nodiscard]] constexpr Id unpack(std::uint32_t can_id) noexcept {
  const std::uint32_t raw = can_id & kIdMask;
  Id id{};
  id.priority = static_cast<std::uint8_t>((raw >> 26U) & 0x7U);
  id.source = static_cast<std::uint8_t>(raw & 0xFFU);
  const std::uint32_t upper = (raw >> 16U) & 0x3FFU;
  const std::uint32_t ps = (raw >> 8U) & 0xFFU;
  if ((upper & 0xFFU) < 240U) {
    id.pgn = upper << 8U;
    id.destination = static_cast<std::uint8_t>(ps);
  } else {
    id.pgn = (upper << 8U) | ps;
    id.destination = kGlobalAddress;
  }
  return id;
}

}  // namespace tt::drivers::j1939
