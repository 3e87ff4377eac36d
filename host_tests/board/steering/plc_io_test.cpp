// tt_steering's 100 Hz I/O cycle on the simulated board (SimCanBus, SimAdc, SimUart) with the
// shipped configuration: without a steering valve on the bus and without GNSS the firmware never
// becomes ready, never engages and never enables an actuator, but the cycle runs and keeps the
// actuators' periodic (disabled, neutral) commands going; release() sends neutral frames. With
// the hitch sensor fitted (calibration.hitch_fitted = 1) beta is sampled on kHitchChannel.
#include "plc_io.hpp"

#include <gtest/gtest.h>

#include <string>

#include "config_file_linux.hpp"
#include "config_text.hpp"
#include "sim_adc.hpp"
#include "sim_can.hpp"
#include "gnss_sim.hpp"

namespace {

struct Frames {
  std::size_t drawbar = 0U;
  std::size_t pedal = 0U;
  std::size_t enabled_or_nonzero = 0U;
};

Frames scan(const tt::board::sim::SimCanBus& bus, const tt::drivers::config::BoardConfig& bc) {
  Frames f{};
  for (std::size_t i = 0U; i < bus.captured().size(); ++i) {
    const auto& fr = bus.captured().at(i);
    const bool is_drawbar = fr.id == bc.can.drawbar.can_id;
    const bool is_pedal = fr.id == bc.can.pedal.can_id;
    if (!is_drawbar && !is_pedal) {
      continue;
    }
    f.drawbar += is_drawbar ? 1U : 0U;
    f.pedal += is_pedal ? 1U : 0U;
    const auto raw = static_cast<std::int16_t>(fr.data[0] | (fr.data[1] << 8U));
    const bool enabled = (fr.data[2] & 1U) != 0U;
    const std::int32_t offset = is_drawbar ? bc.can.drawbar.raw_offset : bc.can.pedal.raw_offset;
    if (enabled || raw != offset) {
      ++f.enabled_or_nonzero;
    }
  }
  return f;
}

TEST(PlcIo, WithoutValveAndGnssNothingIsEverEnabled) {
  static tt::drivers::config::BoardConfig bc;
  ASSERT_TRUE(tt::board::linux_config::load_config_file(TT_EXAMPLE_CONFIG, bc).ok());
  static tt::fw::App app;
  ASSERT_EQ(app.init(tt::fw::default_config(), tt::perf::CycleClock{}), tt::fw::InitStatus::kOk);
  tt::board::sim::SimCanBus bus;
  tt::board::sim::SimAdc adc;
  adc.set_voltage(tt::board::plc::kPotChannel, 2.5);      // mid-scale: a valid steering angle
  adc.set_voltage(tt::board::plc::kDrawbarChannel, 2.5);
  tt::board::sim::SimUart uart;
  tt::board::plc::PlcIo io(bc, uart);
  ASSERT_TRUE(io.configure());
  std::size_t drawbar = 0U;
  std::size_t pedal = 0U;
  for (std::uint64_t k = 0U; k < 300U; ++k) {  // 3 s at 100 Hz
    const std::uint64_t now = 1000000U + 10000U * k;
    io.cycle(now, bus, adc, app);
    bus.step(now);
    EXPECT_FALSE(io.outputs().autonomous);
    EXPECT_FALSE(io.node().guidance().engaged());
    const Frames f = scan(bus, bc);
    EXPECT_EQ(f.enabled_or_nonzero, 0U) << "tick " << k;
    drawbar += f.drawbar;
    pedal += f.pedal;
    bus.clear_capture();
  }
  EXPECT_NE(app.mode(), tt::fw::Mode::kEngaged);
  EXPECT_FALSE(app.telemetry().ready);
  // The actuators' 10 ms periodic commands went out (disabled), about one per tick each.
  EXPECT_GE(drawbar, 290U);
  EXPECT_GE(pedal, 290U);
  EXPECT_EQ(app.telemetry().tick, 300U);
  io.release(1000000U + 10000U * 300U, bus);
  bus.step(1000000U + 10000U * 300U);
  EXPECT_EQ(scan(bus, bc).enabled_or_nonzero, 0U);
}

namespace s = tt::drivers::sensors;
namespace c = tt::drivers::config;

/// The shipped configuration with the hitch sensor fitted (zero 2048 counts, 0.02 V/deg:
/// 0.06103515625 deg/count = 4000/65536 exactly), resealed as commissioning would.
void fitted_config(c::BoardConfig& bc) {
  const std::string t = tt::test::resealed(tt::test::with_hitch_fitted(tt::test::read_text(TT_EXAMPLE_CONFIG)));
  ASSERT_TRUE(c::parse_board_config(t.data(), t.size(), bc).ok());
  ASSERT_EQ(bc.calibration.hitch_fitted, 1U);
}

struct Rig {
  tt::board::sim::SimCanBus bus;
  tt::board::sim::SimAdc adc;  // 12 bit, 5 V
  tt::board::sim::SimUart uart;
  std::uint64_t k = 0U;
  void run(tt::board::plc::PlcIo& io, tt::fw::App& app, std::uint64_t ticks) {
    for (std::uint64_t i = 0U; i < ticks; ++i, ++k) {
      const std::uint64_t now = 1000000U + 10000U * k;
      io.cycle(now, bus, adc, app);
      bus.step(now);
      bus.clear_capture();
    }
  }
};

TEST(PlcIo, FittedHitchSensorDeliversBetaAndFaultsAtTheOpenRail) {
  static c::BoardConfig bc;
  fitted_config(bc);
  if (HasFatalFailure()) {
    return;
  }
  static tt::fw::App app;
  ASSERT_EQ(app.init(tt::fw::default_config(), tt::perf::CycleClock{}), tt::fw::InitStatus::kOk);
  static Rig rig;
  rig.adc.set_voltage(tt::board::plc::kPotChannel, 2.5);
  rig.adc.set_voltage(tt::board::plc::kDrawbarChannel, 2.5);
  rig.adc.set_voltage(tt::board::plc::kHitchChannel, 2.75);  // floor(2.75 / 5 * 4096) = 2252 counts
  tt::board::plc::PlcIo io(bc, rig.uart);
  ASSERT_TRUE(io.configure());
  ASSERT_TRUE(io.hitch().calibrated());
  rig.run(io, app, 10U);  // past recovery_samples (3)
  const tt::fw::SensorInputs& in = io.inputs();
  EXPECT_TRUE(in.steer.beta_valid);
  EXPECT_EQ(in.raw.hitch_counts, 2252U);
  // (2252 - 2048) counts * 4000/65536 deg, through the driver's fixed-point path.
  const float want = s::deg_to_rad(tt::fx::Q16_16::from_raw((2252 - 2048) * 4000)).to_float();
  EXPECT_EQ(in.steer.beta_rad, want);
  EXPECT_NEAR(in.steer.beta_rad, 12.451171875 * 3.14159265358979 / 180.0, 1.0e-4);
  // A valid beta is no hitch fault for the firmware.
  const std::uint32_t faults_valid = app.telemetry().sensor_faults.hitch;
  rig.run(io, app, 20U);
  EXPECT_EQ(app.telemetry().sensor_faults.hitch, faults_valid);
  // Open circuit (signal pulled to 0 V): below the live zero, beta invalid, counted faults.
  rig.adc.set_voltage(tt::board::plc::kHitchChannel, 0.0);
  rig.run(io, app, 20U);
  EXPECT_FALSE(io.inputs().steer.beta_valid);
  EXPECT_EQ(io.inputs().steer.beta_rad, 0.0F);
  EXPECT_EQ(io.inputs().raw.hitch_counts, 0U);
  EXPECT_EQ(io.hitch().counters().out_of_range, 20U);
  EXPECT_GT(app.telemetry().sensor_faults.hitch, faults_valid);
  // Signal back: valid again after the recovery run.
  rig.adc.set_voltage(tt::board::plc::kHitchChannel, 2.75);
  rig.run(io, app, 5U);
  EXPECT_TRUE(io.inputs().steer.beta_valid);
  EXPECT_EQ(io.hitch().counters().recoveries, 2U);  // first valid output, then after the fault
}

TEST(PlcIo, WithoutHitchSensorBetaStaysInvalidAndTheChannelIsNotRead) {
  static c::BoardConfig bc;
  ASSERT_TRUE(tt::board::linux_config::load_config_file(TT_EXAMPLE_CONFIG, bc).ok());
  ASSERT_EQ(bc.calibration.hitch_fitted, 0U);
  static tt::fw::App app;
  ASSERT_EQ(app.init(tt::fw::default_config(), tt::perf::CycleClock{}), tt::fw::InitStatus::kOk);
  static Rig rig;
  rig.adc.set_voltage(tt::board::plc::kPotChannel, 2.5);
  rig.adc.set_voltage(tt::board::plc::kDrawbarChannel, 2.5);
  rig.adc.set_voltage(tt::board::plc::kHitchChannel, 2.75);  // a signal the board must ignore
  tt::board::plc::PlcIo io(bc, rig.uart);
  ASSERT_TRUE(io.configure());
  EXPECT_FALSE(io.hitch().calibrated());
  const std::uint32_t faults0 = app.telemetry().sensor_faults.hitch;
  rig.run(io, app, 20U);
  EXPECT_TRUE(io.inputs().steer.delta_t_valid);  // the other sensors do work
  EXPECT_FALSE(io.inputs().steer.beta_valid);
  EXPECT_EQ(io.inputs().raw.hitch_counts, 0U);
  EXPECT_EQ(io.hitch().counters().samples, 0U);  // never sampled
  EXPECT_GT(app.telemetry().sensor_faults.hitch, faults0);  // today's "no sensor" response
}

}  // namespace
