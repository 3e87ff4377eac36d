#include "sim_adc.hpp"

#include <cmath>

namespace tt::board::sim {

using drivers::hal::AdcReading;
using drivers::hal::AdcStatus;

void SimAdc::set_voltage(std::uint8_t ch, double volts) noexcept {
  if (ch < kChannels) {
    ch_[ch].volts = volts;
    ch_[ch].used = true;
  }
}

void SimAdc::set_noise_counts(std::uint8_t ch, double sigma) noexcept {
  if (ch < kChannels) {
    ch_[ch].noise = sigma < 0.0 ? 0.0 : sigma;
  }
}

void SimAdc::force_status(std::uint8_t ch, AdcStatus s) noexcept {
  if (ch < kChannels) {
    ch_[ch].forced = s;
  }
}

std::uint32_t SimAdc::quantise(double volts) const noexcept {
  const double fs = static_cast<double>(full_scale());
  double c = std::floor(volts / vref_ * (fs + 1.0));
  if (!(c >= 0.0)) {
    c = 0.0;
  }
  if (c > fs) {
    c = fs;
  }
  return static_cast<std::uint32_t>(c);
}

AdcReading SimAdc::read(std::uint8_t channel) noexcept {
  AdcReading r{};
  if (channel >= kChannels || !ch_[channel].used) {
    r.status = AdcStatus::BadChannel;
    return r;
  }
  Channel& c = ch_[channel];
  if (c.forced == AdcStatus::Error || c.forced == AdcStatus::BadChannel) {
    r.status = c.forced;
    return r;
  }
  if (c.forced == AdcStatus::Stale) {
    r.counts = c.last;
    r.status = AdcStatus::Stale;
    return r;
  }
  const double fs = static_cast<double>(full_scale());
  double v = c.volts;
  if (c.noise > 0.0) {
    v += rng_.gauss() * c.noise * vref_ / (fs + 1.0);
  }
  r.counts = quantise(v);
  r.status = AdcStatus::Ok;
  c.last = r.counts;
  return r;
}

double SimPotentiometer::volts_at(double deg) const noexcept {
  const double x = deg / 40.0;
  return p_.volts_at_zero + p_.volts_per_deg * deg + p_.cubic_volts * x * x * x;
}

void SimPotentiometer::set_angle_deg(double deg) noexcept {
  double d = deg;
  if (p_.resolution_deg > 0.0) {
    d = std::round(deg / p_.resolution_deg) * p_.resolution_deg;
  }
  adc_.set_voltage(ch_, volts_at(d));
}

double SimInductiveSensor::volts_at(double deg) const noexcept {
  double v = p_.volts_at_zero + p_.volts_per_deg * deg;
  if (v < p_.min_volts) {
    v = p_.min_volts;
  }
  if (v > p_.max_volts) {
    v = p_.max_volts;
  }
  return v;
}

void SimInductiveSensor::set_angle_deg(double deg) noexcept {
  if (!frozen_) {
    adc_.set_voltage(ch_, volts_at(deg));
  }
}

}  // namespace tt::board::sim
