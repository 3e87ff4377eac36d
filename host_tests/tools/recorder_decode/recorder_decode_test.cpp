// Host decoder of the flight recorder: round trip, CSV shape, rejection of bad images.
#include "recorder_decode/recorder_decode.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <sstream>

namespace {

TEST(RecorderDecode, RoundTripsAndWritesOneCsvRowPerRecord) {
  auto rec = std::make_unique<tt::fw::FlightRecorder>();
  for (std::uint32_t i = 0U; i < 3U; ++i) {
    tt::fw::Record r{};
    r.cycle = i;
    r.t_us = 200000ULL * i;
    r.xte_tractor = 0.125F * static_cast<float>(i);
    r.mode = 2U;
    rec->push(r);
  }
  std::vector<std::uint8_t> img(rec->export_size());
  ASSERT_EQ(rec->export_to(img.data(), img.size()), img.size());
  tt::tools::DecodedLog log;
  std::string err;
  ASSERT_TRUE(tt::tools::decode_recorder(img, log, err)) << err;
  ASSERT_EQ(log.records.size(), 3U);
  EXPECT_EQ(log.records[2].t_us, 400000U);
  EXPECT_EQ(log.records[2].xte_tractor, 0.25F);
  std::ostringstream os;
  tt::tools::write_recorder_csv(log, os);
  const std::string csv = os.str();
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_EQ(csv.rfind("t_us[us],meas_t_us[us],cycle[-],mode[enum]", 0), 0U);
  EXPECT_NE(csv.find("\n400000,"), std::string::npos);
  // Columns per row = fields.
  const std::string header = tt::tools::recorder_csv_header();
  EXPECT_EQ(static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1U, tt::fw::kRecordFieldCount);
}

TEST(RecorderDecode, RejectsBadImages) {
  tt::tools::DecodedLog log;
  std::string err;
  EXPECT_FALSE(tt::tools::decode_recorder({1, 2, 3}, log, err));
  auto rec = std::make_unique<tt::fw::FlightRecorder>();
  rec->push(tt::fw::Record{});
  std::vector<std::uint8_t> img(rec->export_size());
  ASSERT_EQ(rec->export_to(img.data(), img.size()), img.size());
  auto bad = img;
  bad[0] = 'X';
  EXPECT_FALSE(tt::tools::decode_recorder(bad, log, err));
  bad = img;
  bad[4] = 99;  // version
  EXPECT_FALSE(tt::tools::decode_recorder(bad, log, err));
  EXPECT_NE(err.find("version"), std::string::npos);
  bad = img;
  bad.resize(bad.size() - 1U);  // truncated
  EXPECT_FALSE(tt::tools::decode_recorder(bad, log, err));
}

}  // namespace
