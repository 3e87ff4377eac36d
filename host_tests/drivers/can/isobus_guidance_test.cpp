#include "drivers/can/isobus_guidance.hpp"

#include <gtest/gtest.h>

#include "drivers/can/j1939.hpp"

namespace iso = tt::drivers::isobus;
using tt::fx::Q16_16;

TEST(IsobusCurvature, ScalingAndOffset) {
  EXPECT_EQ(iso::encode_curvature(Q16_16::zero()), 32128U);
  EXPECT_EQ(iso::encode_curvature(Q16_16::from_double(0.25)), 32129U);
  EXPECT_EQ(iso::encode_curvature(Q16_16::from_double(-0.25)), 32127U);
  EXPECT_EQ(iso::encode_curvature(Q16_16::from_int(-8032)), 0U);
  EXPECT_EQ(iso::encode_curvature(Q16_16::from_double(8031.75)), 64255U);
  EXPECT_EQ(iso::encode_curvature(Q16_16::from_double(100.0)), 32128U + 400U);  // R = 10 m
  // Rounding to the nearest 0.25, ties away from zero.
  EXPECT_EQ(iso::encode_curvature(Q16_16::from_double(0.125)), 32129U);
  EXPECT_EQ(iso::encode_curvature(Q16_16::from_double(-0.125)), 32127U);
  EXPECT_EQ(iso::encode_curvature(Q16_16::from_double(0.12)), 32128U);
}

TEST(IsobusCurvature, ClampsAndReportsIt) {
  bool clamped = false;
  EXPECT_EQ(iso::encode_curvature(Q16_16::from_int(9000), &clamped), 64255U);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(iso::encode_curvature(Q16_16::from_int(-9000), &clamped), 0U);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(iso::encode_curvature(Q16_16::from_int(5), &clamped), 32148U);
  EXPECT_FALSE(clamped);
}

TEST(IsobusCurvature, DecodeRejectsNotAvailable) {
  Q16_16 k{};
  EXPECT_TRUE(iso::decode_curvature(32128U + 4U, k));
  EXPECT_EQ(k, Q16_16::from_int(1));
  EXPECT_TRUE(iso::decode_curvature(0U, k));
  EXPECT_EQ(k, Q16_16::from_int(-8032));
  EXPECT_FALSE(iso::decode_curvature(0xFB00U, k));
  EXPECT_FALSE(iso::decode_curvature(0xFFFFU, k));
}

TEST(IsobusGuidance, SystemCommandLayout) {
  const auto f = iso::encode_system_command(Q16_16::from_double(-12.5), true, 0x2CU, 0x13U);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x0CAD132CU);
  EXPECT_EQ(f.dlc, 8U);
  const std::uint16_t raw = 32128U - 50U;  // -12.5 / 0.25
  EXPECT_EQ(f.data[0], raw & 0xFFU);
  EXPECT_EQ(f.data[1], raw >> 8U);
  EXPECT_EQ(f.data[2], 0xFDU);
  for (std::size_t i = 3U; i < 8U; ++i) {
    EXPECT_EQ(f.data[i], 0xFFU);
  }
  const auto g = iso::encode_system_command(Q16_16::zero(), false, 0x2CU, tt::drivers::j1939::kGlobalAddress);
  EXPECT_EQ(g.data[2], 0xFCU);
  EXPECT_EQ(g.id, 0x0CADFF2CU);
}

TEST(IsobusGuidance, MachineInfoDecodesHandBuiltBytes) {
  // curvature +2 km^-1 (32136 = 0x7D88), lockout off, readiness on, input position off,
  // reset required; limit status 2; exit reason 5 (remote command timeout), engage switch n/a.
  const std::uint8_t d[8] = {0x88, 0x7D, 0x44, 0x5F, 0xC5, 0xFF, 0xFF, 0xFF};
  const iso::MachineInfo m = iso::decode_machine_info(d);
  EXPECT_TRUE(m.curvature_valid);
  EXPECT_EQ(m.estimated_curvature, Q16_16::from_int(2));
  EXPECT_EQ(m.lockout, iso::TwoBit::Off);
  EXPECT_EQ(m.readiness, iso::TwoBit::On);
  EXPECT_EQ(m.input_position, iso::TwoBit::Off);
  EXPECT_EQ(m.reset_request, iso::TwoBit::On);
  EXPECT_EQ(m.limit_status, 2U);
  EXPECT_EQ(m.exit_reason, static_cast<std::uint8_t>(iso::ExitReason::RemoteCommandTimeout));
  EXPECT_EQ(m.remote_engage, iso::TwoBit::NotAvailable);
}

TEST(IsobusGuidance, MachineInfoRoundTrip) {
  iso::MachineInfo m{};
  m.curvature_valid = true;
  m.estimated_curvature = Q16_16::from_double(-33.75);
  m.lockout = iso::TwoBit::On;
  m.readiness = iso::TwoBit::Error;
  m.input_position = iso::TwoBit::On;
  m.reset_request = iso::TwoBit::Off;
  m.limit_status = 6U;
  m.exit_reason = 26U;
  m.remote_engage = iso::TwoBit::On;
  const auto f = iso::encode_machine_info(m, 0x13U, 0xFFU);
  EXPECT_EQ(f.id, 0x0CACFF13U);
  const iso::MachineInfo back = iso::decode_machine_info(f);
  EXPECT_EQ(back.estimated_curvature, m.estimated_curvature);
  EXPECT_EQ(back.lockout, m.lockout);
  EXPECT_EQ(back.readiness, m.readiness);
  EXPECT_EQ(back.input_position, m.input_position);
  EXPECT_EQ(back.reset_request, m.reset_request);
  EXPECT_EQ(back.limit_status, m.limit_status);
  EXPECT_EQ(back.exit_reason, m.exit_reason);
  EXPECT_EQ(back.remote_engage, m.remote_engage);
  m.curvature_valid = false;
  EXPECT_FALSE(iso::decode_machine_info(iso::encode_machine_info(m, 0x13U, 0xFFU)).curvature_valid);
}
