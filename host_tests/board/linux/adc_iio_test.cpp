// IIO sysfs ADC against files laid out like /sys/bus/iio/devices/iio:deviceN/in_voltageM_raw.
#include <stdlib.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <string>

#include "adc_iio_linux.hpp"
#include "drivers/sensors/angle_sensors.hpp"

namespace la = tt::board::linux_adc;
using tt::drivers::hal::AdcStatus;

namespace {
struct TempDir {
  char path[64] = "/tmp/tt_iio_XXXXXX";
  TempDir() { static_cast<void>(mkdtemp(path)); }
  ~TempDir() {
    const std::string cmd = std::string("rm -rf ") + path;
    static_cast<void>(std::system(cmd.c_str()));
  }
  std::string file(const char* name, const char* content) const {
    const std::string p = std::string(path) + "/" + name;
    FILE* f = std::fopen(p.c_str(), "w");
    std::fputs(content, f);
    std::fclose(f);
    return p;
  }
};
}  // namespace

TEST(IioAdc, ParseRaw) {
  std::uint32_t v = 0U;
  EXPECT_TRUE(la::parse_raw("1234\n", 5U, v));
  EXPECT_EQ(v, 1234U);
  EXPECT_TRUE(la::parse_raw("0", 1U, v));
  EXPECT_EQ(v, 0U);
  EXPECT_FALSE(la::parse_raw("", 0U, v));
  EXPECT_FALSE(la::parse_raw("-5\n", 3U, v));
  EXPECT_FALSE(la::parse_raw("12a\n", 4U, v));
  EXPECT_FALSE(la::parse_raw("99999999999\n", 12U, v));
}

TEST(IioAdc, ReadsAndRereadsTheSysfsFile) {
  TempDir d;
  const std::string p0 = d.file("in_voltage0_raw", "2048\n");
  const std::string p1 = d.file("in_voltage1_raw", "garbage\n");
  la::IioAdc adc(12U);
  ASSERT_EQ(adc.attach(0U, p0.c_str()), 0);
  ASSERT_EQ(adc.attach(1U, p1.c_str()), 0);
  EXPECT_EQ(adc.attach(2U, (std::string(d.path) + "/missing").c_str()), ENOENT);
  auto r = adc.read(0U);
  EXPECT_EQ(r.status, AdcStatus::Ok);
  EXPECT_EQ(r.counts, 2048U);
  d.file("in_voltage0_raw", "3000\n");  // the kernel updates the value in place
  r = adc.read(0U);
  EXPECT_EQ(r.counts, 3000U);
  EXPECT_EQ(adc.read(1U).status, AdcStatus::Error);
  EXPECT_EQ(adc.read(2U).status, AdcStatus::BadChannel);
  EXPECT_EQ(adc.read(9U).status, AdcStatus::BadChannel);
  EXPECT_EQ(adc.read_errors(), 1U);
  EXPECT_EQ(adc.resolution_bits(), 12U);
}

TEST(IioAdc, FeedsThePotentiometerDriver) {
  TempDir d;
  const std::string p0 = d.file("in_voltage0_raw", "2458\n");
  la::IioAdc adc(12U);
  ASSERT_EQ(adc.attach(0U, p0.c_str()), 0);
  tt::drivers::sensors::PotCalibration cal{};
  cal.offset_counts = 2048;
  cal.gain_deg_per_count = tt::fx::Q16_16::from_double(0.0244140625);
  cal.recovery_samples = 1U;
  tt::drivers::sensors::SteeringPotentiometer pot;
  ASSERT_TRUE(pot.configure(cal));
  auto a = pot.sample(adc, 0U);
  ASSERT_TRUE(a.valid);
  EXPECT_NEAR(a.angle_deg.to_double(), 10.009765625, 1e-9);  // 410 counts
  d.file("in_voltage0_raw", "12\n");  // wiper open
  a = pot.sample(adc, 0U);
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.fault, tt::drivers::sensors::SensorFault::OpenCircuit);
}
