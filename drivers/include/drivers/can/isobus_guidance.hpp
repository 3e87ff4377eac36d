// ISO 11783-7 agricultural guidance messages (the "curvature" interface of ISOBUS steering
// valves) and the guidance system's side of the engage / reset handshake.
//
// Guidance System Command, PGN 0xAD00 (44288), PDU1, priority 3, DLC 8, sent by us:
//   bytes 0-1  commanded curvature, little-endian, 0.25 km^-1 per bit, offset -8032 km^-1
//              (raw 32128 = 0 km^-1; valid raw 0..64255 = -8032 .. +8031.75 km^-1);
//              positive = turning to the driver's right when moving forward
//   byte 2     bits 0-1 curvature command status: 0 not intended to steer, 1 intended to
//              steer; bits 2-7 reserved = 1, so the byte is 0xFC / 0xFD
//   bytes 3-7  reserved 0xFF
//
// Guidance Machine Info, PGN 0xAC00 (44032), PDU1, DLC 8, sent by the steering valve:
//   bytes 0-1  estimated curvature, same scaling (SPN 5238); raw > 64255 = not available
//   byte 2     bits 0-1 mechanical system lockout (SPN 5243), bits 2-3 steering system
//              readiness (SPN 5242), bits 4-5 steering input position status (SPN 5241),
//              bits 6-7 request reset command status (SPN 5240)
//   byte 3     bits 5-7 guidance limit status (SPN 5726)
//   byte 4     bits 0-5 command exit reason code (SPN 5725), bits 6-7 remote engage switch
//              status (SPN 9726)
//   bytes 5-7  reserved
// Sources for this layout: see docs/io.md ("Sources").
#pragma once

#include <cstdint>

#include "base/fixed_point.hpp"
#include "drivers/hal/can.hpp"

namespace tt::drivers::isobus {

inline constexpr std::uint32_t kPgnGuidanceSystemCommand = 0xAD00U;
inline constexpr std::uint32_t kPgnGuidanceMachineInfo = 0xAC00U;
inline constexpr std::uint8_t kGuidancePriority = 3U;
inline constexpr std::uint16_t kCurvatureZeroRaw = 32128U;   ///< raw value of 0 km^-1
inline constexpr std::uint16_t kCurvatureMaxRaw = 64255U;    ///< +8031.75 km^-1
inline constexpr std::uint8_t kStatusNotIntended = 0xFCU;
inline constexpr std::uint8_t kStatusIntended = 0xFDU;
inline constexpr std::uint32_t kMaxCommandPeriodUs = 100000U;  ///< ISO 11783-7: at least every 100 ms

/// J1939 two-bit state (SAE "bs02").
enum class TwoBit : std::uint8_t { Off = 0U, On = 1U, Error = 2U, NotAvailable = 3U };

/// SPN 5725 values (ISO 11783-7); other values are manufacturer specific and kept raw.
enum class ExitReason : std::uint8_t {
  AllClear = 0U,
  OperatorNotPresent = 1U,
  ImplementReleasedControl = 2U,
  OperatorOverride = 3U,
  OperatorControlNotInValidPosition = 4U,
  RemoteCommandTimeout = 5U,
  RemoteCommandOutOfRange = 6U,
  NotCalibrated = 7U,
  OperatorControlFault = 8U,
  FunctionFault = 9U,
  HydraulicOilLevelLow = 20U,
  HydraulicOilTemperatureLow = 21U,
  TransmissionGearForbids = 22U,
  SpeedTooLow = 23U,
  SpeedTooHigh = 24U,
  AlternateGuidanceActive = 25U,
  DiagnosticMode = 26U,
  Error = 62U,
  NotAvailable = 63U,
};

/// Curvature in km^-1 as Q16_16 (range +-32768 covers the message's +-8032).
using Curvature = fx::Q16_16;

/// Curvature to its 16-bit message value, rounded to the nearest 0.25 km^-1 and clamped to
/// the valid range. `clamped` (optional) reports whether clamping happened.
[[nodiscard]] std::uint16_t encode_curvature(Curvature km_inv, bool* clamped = nullptr) noexcept;
/// Message value to curvature; false for "error" / "not available" raw values (> 64255).
[[nodiscard]] bool decode_curvature(std::uint16_t raw, Curvature& km_inv) noexcept;

/// Build a Guidance System Command frame.
[[nodiscard]] hal::CanFrame encode_system_command(Curvature km_inv, bool intended_to_steer, std::uint8_t source,
                                                  std::uint8_t destination) noexcept;

struct MachineInfo {
  bool curvature_valid = false;
  Curvature estimated_curvature{};
  TwoBit lockout = TwoBit::NotAvailable;
  TwoBit readiness = TwoBit::NotAvailable;
  TwoBit input_position = TwoBit::NotAvailable;
  TwoBit reset_request = TwoBit::NotAvailable;  ///< On = "reset required"
  std::uint8_t limit_status = 7U;               ///< SPN 5726, 0..7 (7 = not available)
  std::uint8_t exit_reason = 63U;               ///< SPN 5725, 0..63 (see ExitReason)
  TwoBit remote_engage = TwoBit::NotAvailable;
};

/// Decode the 8 data bytes of a Guidance Machine Info frame (DLC checked by the caller).
[[nodiscard]] MachineInfo decode_machine_info(const std::uint8_t (&data)[8]) noexcept;
[[nodiscard]] MachineInfo decode_machine_info(const hal::CanFrame& frame) noexcept;
/// Encode (used by the simulated valve and by tests).
[[nodiscard]] hal::CanFrame encode_machine_info(const MachineInfo& info, std::uint8_t source,
                                                std::uint8_t destination) noexcept;

}  // namespace tt::drivers::isobus
