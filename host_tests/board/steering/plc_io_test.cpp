// tt_steering's 100 Hz I/O cycle on the simulated board (SimCanBus, SimAdc, SimUart) with the
// shipped configuration: without a steering valve on the bus and without GNSS the firmware never
// becomes ready, never engages and never enables an actuator, but the cycle runs and keeps the
// actuators' periodic (disabled, neutral) commands going; release() sends neutral frames. With
// the hitch sensor fitted (calibration.hitch_fitted = 1) beta is sampled on kHitchChannel.
#include "plc_io.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

#include "config_file_linux.hpp"
#include "config_text.hpp"
#include "sim_adc.hpp"
#include "sim_can.hpp"
#include "sim_valve.hpp"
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

namespace {

namespace sim = tt::board::sim;

/// The shipped configuration with the second receiver and the pedal channel configured (the
/// commented keys of steering.conf enabled; outside the calibration record: no reseal).
/// Both receivers and the pedal channel (its calibration in the CRC-protected record, v3:
/// resealed as commissioning would).
std::string two_receivers_and_pedal(const std::string& shipped) {
  std::string t = tt::test::replace_line(shipped, "# gnss2.device", "gnss2.device = /dev/ttyS2");
  t = tt::test::replace_line(t, "# gnss2.baud", "gnss2.baud = 115200");
  return tt::test::resealed(tt::test::with_pedal_fitted(t));
}

void full_config(c::BoardConfig& bc) {
  const std::string t = two_receivers_and_pedal(tt::test::read_text(TT_EXAMPLE_CONFIG));
  const c::ConfigResult r = c::parse_board_config(t.data(), t.size(), bc);
  ASSERT_TRUE(r.ok()) << (r.error_count > 0U ? r.errors[0].key : "dropped");
  ASSERT_EQ(bc.calibration.pedal_fitted, 1U);
  ASSERT_EQ(bc.calibration.pedal.open_below, 205U);
  ASSERT_EQ(bc.calibration.pedal.short_above, 3890U);
  ASSERT_STREQ(bc.gnss2_device, "/dev/ttyS2");
}

/// Both receivers driving along the firmware's path at 1 m/s (the estimator takes its first
/// heading from motion; tractor antenna 3.0 m, trailer antenna 0.6 m along the path at t = 0,
/// as the PIL loop starts; local frame about the configured origin), 10 Hz NMEA on their own
/// UARTs, the steering valve on the bus.
struct FullRig {
  FullRig(const c::BoardConfig& bc, const tt::fw::App& app)
      : valve(sim::SimValveParams{bc.can.guidance.valve_address, bc.can.guidance.own_address, 100000U, 250000U}),
        path(&app),
        tractor(cfg(bc, 1U), [this](double t) { return on_path(*path, 3.0 + kSpeed * t); }),
        trailer(cfg(bc, 2U), [this](double t) { return on_path(*path, 0.6 + kSpeed * t); }) {
    EXPECT_TRUE(bus.attach(valve));
    adc.set_voltage(tt::board::plc::kPotChannel, 2.5);
    adc.set_voltage(tt::board::plc::kDrawbarChannel, 2.5);
    adc.set_voltage(tt::board::plc::kPedalChannel, 0.5);  // released: floor(0.5 / 5 * 4096) = 409 counts
  }
  static constexpr double kSpeed = 1.0;  // m/s
  static sim::EnuPoint on_path(const tt::fw::App& app, double s_m) {
    const auto p = app.path().at(static_cast<float>(s_m));
    return sim::EnuPoint{static_cast<double>(p.x_m), static_cast<double>(p.y_m), 0.0};
  }
  static sim::GnssSimConfig cfg(const c::BoardConfig& bc, std::uint32_t seed) {
    sim::GnssSimConfig g{};
    g.origin = {bc.origin.lat_deg, bc.origin.lon_deg, bc.origin.height_m};
    g.noise_m = 0.005;
    g.seed = seed;
    return g;
  }
  sim::SimCanBus bus;
  sim::SimSteeringValve valve;
  sim::SimAdc adc;
  sim::SimUart uart1;
  sim::SimUart uart2;
  const tt::fw::App* path;
  sim::GnssStreamGenerator tractor;
  sim::GnssStreamGenerator trailer;
  bool trailer_silent = false;
  std::uint64_t k = 0U;
  void run(tt::board::plc::PlcIo& io, tt::fw::App& app, std::uint64_t ticks) {
    for (std::uint64_t i = 0U; i < ticks; ++i, ++k) {
      if (k % 10U == 0U) {  // a 10 Hz epoch from each receiver
        const double t = 0.01 * static_cast<double>(k);
        uart1.push(tractor.epoch(t));
        const sim::Bytes b = trailer.epoch(t);
        if (!trailer_silent) {
          uart2.push(b);
        }
      }
      const std::uint64_t now = 1000000U + 10000U * k;
      io.cycle(now, bus, adc, app);
      bus.step(now);
      bus.clear_capture();
    }
  }
};

/// The board as tt_steering runs it with both receivers and the pedal channel configured
/// (no hitch sensor: beta_sensor_fitted = false), on the simulated devices.
struct FullBoard {
  c::BoardConfig bc{};
  tt::fw::App app{};
  std::unique_ptr<FullRig> rig;
  std::unique_ptr<tt::board::plc::PlcIo> io;
  void run(std::uint64_t ticks) { rig->run(*io, app, ticks); }
};

void make_full_board(std::unique_ptr<FullBoard>& fb);

/// Tests on FullBoard: SetUp() builds it (a failed step fails the test before its body).
class PlcIoFull : public ::testing::Test {
 protected:
  void SetUp() override { make_full_board(fb_); }
  void run(std::uint64_t ticks) { fb_->run(ticks); }
  tt::fw::App& app() { return fb_->app; }
  FullRig& rig() { return *fb_->rig; }
  tt::board::plc::PlcIo& io() { return *fb_->io; }
  std::unique_ptr<FullBoard> fb_;
};

void make_full_board(std::unique_ptr<FullBoard>& fb) {
  fb = std::make_unique<FullBoard>();
  full_config(fb->bc);
  if (::testing::Test::HasFatalFailure()) {
    return;
  }
  tt::fw::AppConfig cfg = tt::fw::default_config();
  cfg.sensors.beta_sensor_fitted = false;  // as tt_steering does for this configuration
  ASSERT_EQ(fb->app.init(cfg, tt::perf::CycleClock{}), tt::fw::InitStatus::kOk);
  fb->rig = std::make_unique<FullRig>(fb->bc, fb->app);
  fb->io = std::make_unique<tt::board::plc::PlcIo>(fb->bc, fb->rig->uart1, fb->rig->uart2);
  ASSERT_TRUE(fb->io->configure());
}

}  // namespace

TEST_F(PlcIoFull, TwoReceiversAndPedalMakeTheFirmwareReadyAndItEngages) {
  bool was_ready = false;
  int ticks = 0;
  for (; ticks < 600 && app().mode() != tt::fw::Mode::kEngaged; ++ticks) {  // at most 6 s
    run(1U);
    was_ready = was_ready || app().telemetry().ready;
  }
  std::printf("engaged after %d ticks\n", ticks);  // docs/plcmap.md
  const tt::fw::SensorInputs& in = io().inputs();
  EXPECT_TRUE(in.gnss.tractor_valid);
  EXPECT_TRUE(in.gnss.trailer_valid);
  // Both antennas in the one local frame (same origin), within the simulated noise, at the
  // truth of the last epoch sent.
  ASSERT_FALSE(rig().tractor.epochs().empty());
  const sim::EnuPoint& tt_ = rig().tractor.epochs().back().truth;
  const sim::EnuPoint& ti = rig().trailer.epochs().back().truth;
  EXPECT_NEAR(in.gnss.x_t_m, tt_.east_m, 0.05);
  EXPECT_NEAR(in.gnss.y_t_m, tt_.north_m, 0.05);
  EXPECT_NEAR(in.gnss.x_i_m, ti.east_m, 0.05);
  EXPECT_NEAR(in.gnss.y_i_m, ti.north_m, 0.05);
  EXPECT_NEAR(in.speed.v_mps, FullRig::kSpeed, 0.1);
  EXPECT_TRUE(in.speed.pedal_valid);
  EXPECT_NEAR(in.speed.pedal_pos, -1.0F / 3276.0F, 1.0e-4F);  // (409 - 410) / (3686 - 410)
  EXPECT_TRUE(in.speed.speed_valid);
  EXPECT_TRUE(was_ready);
  EXPECT_EQ(app().mode(), tt::fw::Mode::kEngaged);
  EXPECT_TRUE(io().node().guidance().engaged());
  // Engaged: the guidance commands go out "intended to steer" and the valve steers.
  run(20U);
  EXPECT_EQ(app().mode(), tt::fw::Mode::kEngaged);
  EXPECT_TRUE(io().outputs().autonomous);
  EXPECT_GT(rig().valve.counters().intended, 0U);
  EXPECT_TRUE(rig().valve.steering());
  EXPECT_EQ(io().pedal_counters().open_circuit, 0U);
}

TEST_F(PlcIoFull, PedalAtTheOpenRailIsInvalidAndASpeedSensorFault) {
  run(20U);
  ASSERT_TRUE(io().inputs().speed.pedal_valid);
  ASSERT_TRUE(io().inputs().speed.speed_valid);
  const std::uint32_t faults0 = app().telemetry().sensor_faults.speed;
  run(20U);
  EXPECT_EQ(app().telemetry().sensor_faults.speed, faults0);  // healthy: no new speed faults
  // Open circuit: 0.2 V = 163 counts < pedal.open_below (205).
  rig().adc.set_voltage(tt::board::plc::kPedalChannel, 0.2);
  run(10U);
  EXPECT_FALSE(io().inputs().speed.pedal_valid);
  EXPECT_EQ(io().inputs().speed.pedal_pos, 0.0F);
  EXPECT_EQ(io().pedal_counters().open_circuit, 10U);
  EXPECT_EQ(app().telemetry().sensor_faults.speed, faults0 + 10U);
  // Short to the supply: 4.9 V = 4014 counts > pedal.short_above (3890).
  rig().adc.set_voltage(tt::board::plc::kPedalChannel, 4.9);
  run(5U);
  EXPECT_FALSE(io().inputs().speed.pedal_valid);
  EXPECT_EQ(io().pedal_counters().short_circuit, 5U);
  // Back in range: valid again, at the scaled position (2.5 V = 2048 counts).
  rig().adc.set_voltage(tt::board::plc::kPedalChannel, 2.5);
  run(1U);
  EXPECT_TRUE(io().inputs().speed.pedal_valid);
  EXPECT_NEAR(io().inputs().speed.pedal_pos, (2048.0F - 410.0F) / 3276.0F, 1.0e-4F);
}

TEST_F(PlcIoFull, SilentTrailerReceiverGivesTrailerInvalid) {
  run(30U);
  ASSERT_TRUE(io().inputs().gnss.trailer_valid);
  const std::uint32_t unpaired0 = io().unpaired_epochs();
  // The trailer receiver stops; its last fix is one epoch behind after the next tractor epoch.
  rig().trailer_silent = true;
  run(1U);  // tick 30: a new tractor epoch, no trailer epoch
  EXPECT_TRUE(io().inputs().gnss.tractor_valid);
  EXPECT_FALSE(io().inputs().gnss.trailer_valid);
  run(49U);
  EXPECT_TRUE(io().inputs().gnss.tractor_valid);
  EXPECT_FALSE(io().inputs().gnss.trailer_valid);
  EXPECT_EQ(io().unpaired_epochs(), unpaired0 + 50U);  // every tick since
  // The receiver comes back: paired again at its next epoch.
  rig().trailer_silent = false;
  run(10U);
  EXPECT_TRUE(io().inputs().gnss.trailer_valid);
}

TEST(PlcIo, EpochPairingRule) {
  tt::drivers::gnss::GnssSample a{};
  tt::drivers::gnss::GnssSample b{};
  EXPECT_FALSE(tt::board::plc::same_epoch(a, b));  // no fix yet
  a.valid = b.valid = true;
  a.sample_time_us = 1000000U;
  b.sample_time_us = 1050000U;
  EXPECT_TRUE(tt::board::plc::same_epoch(a, b));  // no fix times: board arrival within 50 ms
  b.sample_time_us = 1050001U;
  EXPECT_FALSE(tt::board::plc::same_epoch(a, b));
  a.fix.time.utc_valid = b.fix.time.utc_valid = true;  // fix times take precedence
  a.fix.time.utc_ms_of_day = 86399990U;  // across midnight: 40 ms apart
  b.fix.time.utc_ms_of_day = 30U;
  EXPECT_TRUE(tt::board::plc::same_epoch(a, b));
  b.fix.time.utc_ms_of_day = 100U;  // one 10 Hz epoch later
  EXPECT_FALSE(tt::board::plc::same_epoch(a, b));
  b.fix.time.utc_valid = false;  // only one has UTC: GPS time of week
  a.fix.time.gps_tow_valid = b.fix.time.gps_tow_valid = true;
  a.fix.time.gps_tow_ms = 212400000U;
  b.fix.time.gps_tow_ms = 212400050U;
  EXPECT_TRUE(tt::board::plc::same_epoch(a, b));
  b.fix.time.gps_tow_ms = 212400051U;
  EXPECT_FALSE(tt::board::plc::same_epoch(a, b));
}
