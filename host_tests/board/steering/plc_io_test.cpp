// tt_steering's 100 Hz I/O cycle on the simulated board (SimCanBus, SimAdc, SimUart) with the
// shipped configuration: without a steering valve on the bus and without GNSS the firmware never
// becomes ready, never engages and never enables an actuator, but the cycle runs and keeps the
// actuators' periodic (disabled, neutral) commands going; release() sends neutral frames.
#include "plc_io.hpp"

#include <gtest/gtest.h>

#include "config_file_linux.hpp"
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

}  // namespace
