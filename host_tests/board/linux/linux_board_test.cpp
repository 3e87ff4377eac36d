// The Linux board object end to end on this machine: pseudo-terminal for the GNSS UART,
// files for the IIO channels, and the SocketCAN failure path (no AF_CAN here).
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "linux_board.hpp"

namespace {

std::string example() {
  std::ifstream f(TT_EXAMPLE_CONFIG);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string replace_line(std::string text, const std::string& key, const std::string& line) {
  const std::size_t at = text.find("\n" + key);
  const std::size_t end = text.find('\n', at + 1U);
  return text.replace(at + 1U, end - at - 1U, line);
}

std::string write_temp(const std::string& content, const char* tmpl) {
  std::string p = tmpl;
  const int fd = mkstemp(p.data());
  static_cast<void>(write(fd, content.data(), content.size()));
  close(fd);
  return p;
}

tt::board::LinuxBoard g_board;

}  // namespace

TEST(LinuxBoard, InvalidConfigurationOpensNothing) {
  const std::string cfg = write_temp(replace_line(example(), "can.own_address", "can.own_address = 0x1FF"),
                                     "/tmp/tt_board_XXXXXX");
  const tt::board::LinuxBoard::InitReport r = g_board.init(cfg.c_str());
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.config.ok());
  EXPECT_FALSE(r.can.ok);
  EXPECT_FALSE(r.uart.ok);
  EXPECT_STREQ(r.can.step, "none");  // never attempted
  unlink(cfg.c_str());
}

TEST(LinuxBoard, OpensDevicesAndReportsEachFailure) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  char pts[128] = {};
  ASSERT_EQ(ptsname_r(master, pts, sizeof pts), 0);
  const std::string pot = write_temp("2048\n", "/tmp/tt_pot_XXXXXX");
  std::string text = example();
  text = replace_line(text, "gnss.device", std::string("gnss.device = ") + pts);
  text = replace_line(text, "adc.pot_path", "adc.pot_path = " + pot);
  text = replace_line(text, "adc.drawbar_path", "adc.drawbar_path = /nonexistent/in_voltage1_raw");
  text = replace_line(text, "can.interface", "can.interface = ttnone0");
  text = replace_line(text, "rt.priority", "rt.priority = 0");  // keep the test process ordinary
  text = replace_line(text, "rt.lock_memory", "rt.lock_memory = false");
  const std::string cfg = write_temp(text, "/tmp/tt_board_XXXXXX");
  const tt::board::LinuxBoard::InitReport r = g_board.init(cfg.c_str());
  ASSERT_TRUE(r.config.ok());
  EXPECT_TRUE(r.uart.ok) << r.uart.step;
  EXPECT_EQ(r.adc_pot_errno, 0);
  EXPECT_EQ(r.adc_drawbar_errno, ENOENT);
  EXPECT_FALSE(r.can.ok);  // no AF_CAN / no such interface
  EXPECT_FALSE(r.ok());
  // The devices that opened work through their HAL interfaces.
  EXPECT_EQ(g_board.adc().read(tt::board::LinuxBoard::kPotChannel).counts, 2048U);
  const char nmea[] = "$GPGGA,1*00\r\n";
  ASSERT_EQ(write(master, nmea, sizeof nmea - 1U), static_cast<ssize_t>(sizeof nmea - 1U));
  std::uint8_t buf[32];
  std::size_t got = 0U;
  for (int i = 0; i < 2000 && got < sizeof nmea - 1U; ++i) {
    got += g_board.gnss_uart().read(buf + got, sizeof buf - got);
    usleep(1000);
  }
  EXPECT_EQ(got, sizeof nmea - 1U);
  EXPECT_EQ(g_board.can().send(tt::drivers::hal::CanFrame{}), tt::drivers::hal::CanTxResult::Error);
  const auto t = g_board.tick().wait_next();
  EXPECT_TRUE(t.ok);
  EXPECT_EQ(g_board.tick().period_us(), 10000U);
  // The report names every device.
  char rep_path[] = "/tmp/tt_rep_XXXXXX";
  const int out = mkstemp(rep_path);
  tt::board::LinuxBoard::print(r, cfg.c_str(), out);
  lseek(out, 0, SEEK_SET);
  char rep[2048] = {};
  static_cast<void>(read(out, rep, sizeof rep - 1U));
  const std::string s(rep);
  EXPECT_NE(s.find("can: FAILED"), std::string::npos) << s;
  EXPECT_NE(s.find("gnss uart: open"), std::string::npos) << s;
  EXPECT_NE(s.find("drawbar: No such file"), std::string::npos) << s;
  close(out);
  unlink(rep_path);
  unlink(cfg.c_str());
  unlink(pot.c_str());
  close(master);
}
