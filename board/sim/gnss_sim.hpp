// Simulated GNSS receiver (host only): encodes fixes along a truth trajectory into NMEA
// GGA/RMC, UBX NAV-PVT(+HPPOSLLH) or SBF PVTGeodetic with white position noise and random
// dropouts, and a simulated UART (drivers::hal::Uart) that serves the bytes in chunks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "drivers/gnss/geodesy.hpp"
#include "drivers/gnss/types.hpp"
#include "drivers/hal/uart.hpp"
#include "gnss_encoder.hpp"

namespace tt::board::sim {

enum class GnssProtocol : std::uint8_t { kNmea, kUbx, kSbf };

/// Truth position in the local ENU frame about the configured origin [m].
struct EnuPoint {
  double east_m = 0.0;
  double north_m = 0.0;
  double up_m = 0.0;
};

struct GnssSimConfig {
  drivers::gnss::Geodetic origin{};      ///< ENU origin of the truth trajectory
  GnssProtocol protocol = GnssProtocol::kNmea;
  FixQuality quality = FixQuality::kRtkFixed;
  double noise_m = 0.02;                  ///< 1-sigma white noise per axis [m]
  double dropout_probability = 0.0;       ///< probability that an epoch is not sent
  std::uint32_t seed = 1U;
  std::uint16_t gps_week = 2360U;
  std::uint32_t start_tow_ms = 212400000U;  ///< GPS time of week at t = 0 [ms]
  std::uint32_t leap_seconds = 18U;       ///< GPS - UTC
  std::uint16_t year = 2025U;             ///< UTC date written into RMC / NAV-PVT
  std::uint8_t month = 4U;
  std::uint8_t day = 15U;
  bool ubx_high_precision = true;         ///< also send NAV-HPPOSLLH
  const char* talker = "GN";
  int nmea_decimals = 8;                  ///< decimals of minutes in GGA/RMC
};

/// One simulated epoch: the truth, the (noisy) fix that was encoded, whether it was sent.
struct GnssSimEpoch {
  double t_s = 0.0;
  EnuPoint truth{};
  GnssFix sent{};  ///< the encoded fix (noise included), as a decoder should reproduce it
  bool dropped = false;
};

class GnssStreamGenerator {
 public:
  using Trajectory = std::function<EnuPoint(double t_s)>;
  GnssStreamGenerator(const GnssSimConfig& cfg, Trajectory truth);

  /// Bytes of the epoch at time t (empty when dropped); the epoch is recorded in epochs().
  Bytes epoch(double t_s);
  /// Bytes of the epochs t0, t0 + dt, ... while t < t1.
  Bytes run(double t0_s, double t1_s, double dt_s);
  [[nodiscard]] const std::vector<GnssSimEpoch>& epochs() const { return epochs_; }
  [[nodiscard]] const drivers::gnss::LocalFrame& frame() const { return frame_; }

 private:
  GnssSimConfig cfg_;
  Trajectory truth_;
  drivers::gnss::LocalFrame frame_{};
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::vector<GnssSimEpoch> epochs_;
};

/// Simulated UART: serves queued bytes, at most `chunk` per read() (0 = unlimited).
class SimUart final : public drivers::hal::Uart {
 public:
  explicit SimUart(std::size_t chunk = 0U) : chunk_(chunk) {}
  void push(const Bytes& b) { pending_.insert(pending_.end(), b.begin(), b.end()); }
  void push(const std::string& s) { pending_.insert(pending_.end(), s.begin(), s.end()); }
  void set_chunk(std::size_t c) { chunk_ = c; }
  /// Model a receive overrun: drop `n` pending bytes and count one overrun error.
  void overrun(std::size_t n);
  [[nodiscard]] std::size_t pending() const { return pending_.size(); }

  std::size_t read(std::uint8_t* buf, std::size_t max) noexcept override;
  drivers::hal::UartErrors errors() const noexcept override { return errors_; }

 private:
  std::deque<std::uint8_t> pending_;
  std::size_t chunk_;
  drivers::hal::UartErrors errors_{};
};

}  // namespace tt::board::sim
