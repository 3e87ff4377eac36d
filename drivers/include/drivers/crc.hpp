// Checksums used by the receiver protocols and the configuration store.
#pragma once

#include <cstddef>
#include <cstdint>

namespace tt::drivers {

/// CRC-16-CCITT, polynomial 0x1021, initial value 0, no reflection, no final XOR
/// (Septentrio SBF block CRC). `crc` continues a previous call.
std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t len, std::uint16_t crc = 0U) noexcept;

/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, init and final XOR 0xFFFFFFFF),
/// used for calibration and configuration records. `crc` continues a previous call.
std::uint32_t crc32_ieee(const std::uint8_t* data, std::size_t len, std::uint32_t crc = 0U) noexcept;

}  // namespace tt::drivers
