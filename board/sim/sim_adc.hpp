// Simulated ADC at the level the drivers see it: per channel an input voltage, converted
// with the board's resolution (quantisation: floor(v / vref * 2^bits), clamped), plus
// Gaussian noise in counts and forced statuses for fault injection.
//
// Sensor models that drive a channel:
//   SimPotentiometer  front-wheel angle -> wiper voltage (linear or with a cubic
//                     non-linearity), optional mechanical resolution (the paper's 1 deg),
//                     open- and short-circuit injection
//   SimInductiveSensor drawbar angle -> analogue output inside a live-zero window
//                     (e.g. 0.5..4.5 V), signal-loss and freeze (stuck) injection
#pragma once

#include <array>
#include <cstdint>

#include "drivers/hal/adc.hpp"
#include "sim_rng.hpp"

namespace tt::board::sim {

class SimAdc final : public drivers::hal::Adc {
 public:
  static constexpr std::uint8_t kChannels = 8U;

  explicit SimAdc(std::uint8_t bits = 12U, double vref = 5.0, std::uint64_t seed = 1U) noexcept
      : bits_(bits < 8U ? std::uint8_t{8U} : (bits > 16U ? std::uint8_t{16U} : bits)), vref_(vref), rng_(seed) {}

  void set_voltage(std::uint8_t ch, double volts) noexcept;
  void set_noise_counts(std::uint8_t ch, double sigma) noexcept;
  /// Force a status (Ok = normal conversion). Stale repeats the previous counts.
  void force_status(std::uint8_t ch, drivers::hal::AdcStatus s) noexcept;

  [[nodiscard]] drivers::hal::AdcReading read(std::uint8_t channel) noexcept override;
  [[nodiscard]] std::uint8_t resolution_bits() const noexcept override { return bits_; }
  [[nodiscard]] std::uint32_t full_scale() const noexcept { return (std::uint32_t{1} << bits_) - 1U; }
  [[nodiscard]] double vref() const noexcept { return vref_; }
  /// Noise-free counts of a voltage (the quantiser alone).
  [[nodiscard]] std::uint32_t quantise(double volts) const noexcept;

 private:
  struct Channel {
    double volts = 0.0;
    double noise = 0.0;
    std::uint32_t last = 0U;
    drivers::hal::AdcStatus forced = drivers::hal::AdcStatus::Ok;
    bool used = false;
  };
  std::array<Channel, kChannels> ch_{};
  std::uint8_t bits_;
  double vref_;
  SimRng rng_;
};

struct SimPotParams {
  double volts_at_zero = 2.5;     ///< wiper voltage at 0 deg
  double volts_per_deg = 0.05;    ///< slope
  double cubic_volts = 0.0;       ///< non-linearity: + cubic_volts * (deg / 40)^3
  double resolution_deg = 1.0;    ///< mechanical resolution (0 = continuous); the paper: 1 deg
};

class SimPotentiometer {
 public:
  SimPotentiometer(SimAdc& adc, std::uint8_t channel, const SimPotParams& p) noexcept
      : adc_(adc), ch_(channel), p_(p) {}
  void set_angle_deg(double deg) noexcept;
  void open_circuit() noexcept { adc_.set_voltage(ch_, 0.0); }
  void short_circuit() noexcept { adc_.set_voltage(ch_, adc_.vref()); }
  /// Voltage the model produces for an angle (what a calibration run would measure).
  [[nodiscard]] double volts_at(double deg) const noexcept;

 private:
  SimAdc& adc_;
  std::uint8_t ch_;
  SimPotParams p_;
};

struct SimInductiveParams {
  double volts_at_zero = 2.5;
  double volts_per_deg = 0.04;
  double min_volts = 0.5;  ///< output clamps here (live zero)
  double max_volts = 4.5;
};

class SimInductiveSensor {
 public:
  SimInductiveSensor(SimAdc& adc, std::uint8_t channel, const SimInductiveParams& p) noexcept
      : adc_(adc), ch_(channel), p_(p) {}
  void set_angle_deg(double deg) noexcept;
  /// Freeze the output at its present value (angle changes are ignored until unfreeze()).
  void freeze() noexcept { frozen_ = true; }
  void unfreeze() noexcept { frozen_ = false; }
  void signal_loss() noexcept { adc_.set_voltage(ch_, 0.0); }
  [[nodiscard]] double volts_at(double deg) const noexcept;

 private:
  SimAdc& adc_;
  std::uint8_t ch_;
  SimInductiveParams p_;
  bool frozen_ = false;
};

}  // namespace tt::board::sim
