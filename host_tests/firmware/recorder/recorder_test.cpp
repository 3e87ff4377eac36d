// Flight recorder: ring-buffer semantics, versioned binary export, field-exact round trip.
#include "firmware/recorder.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace {

using tt::fw::FlightRecorder;
using tt::fw::Record;

Record make(std::uint32_t i) {
  Record r{};
  r.t_us = 1000000000ULL + i;
  r.cycle = i;
  r.mode = static_cast<std::uint8_t>(i % 5U);
  r.faults_active = 0xA5A50000U | i;
  r.est_x_t = static_cast<float>(i) * 0.25F;
  r.xte_trailer = -static_cast<float>(i) * 1.0e-3F;
  r.seg_tractor = static_cast<std::uint16_t>(i % 7U);
  r.delay_us = i * 3U;
  return r;
}

FlightRecorder g_rec;  // large: static, as on the target

TEST(Recorder, RingKeepsTheNewestRecordsInOrder) {
  g_rec.clear();
  const std::size_t cap = FlightRecorder::capacity();
  for (std::uint32_t i = 0U; i < cap + 10U; ++i) {
    g_rec.push(make(i));
  }
  EXPECT_EQ(g_rec.size(), cap);
  EXPECT_EQ(g_rec.dropped(), 10U);
  EXPECT_EQ(g_rec.at(0).cycle, 10U);
  EXPECT_EQ(g_rec.at(cap - 1U).cycle, cap + 9U);
}

TEST(Recorder, ExportHasVersionedHeaderAndRoundTrips) {
  g_rec.clear();
  for (std::uint32_t i = 0U; i < 5U; ++i) {
    g_rec.push(make(i));
  }
  std::vector<std::uint8_t> buf(g_rec.export_size());
  EXPECT_EQ(g_rec.export_to(buf.data(), buf.size() - 1U), 0U);  // too small: nothing written
  ASSERT_EQ(g_rec.export_to(buf.data(), buf.size()), buf.size());
  EXPECT_EQ(std::memcmp(buf.data(), "TTFR", 4U), 0);
  EXPECT_EQ(buf[4] | (buf[5] << 8), tt::fw::kRecordVersion);
  EXPECT_EQ(static_cast<std::size_t>(buf[6] | (buf[7] << 8)), tt::fw::kRecordFieldCount);
  EXPECT_EQ(static_cast<std::size_t>(buf[8] | (buf[9] << 8)), tt::fw::kPackedRecordSize);
  EXPECT_EQ(buf[12], 5U);
  for (std::uint32_t i = 0U; i < 5U; ++i) {
    Record r{};
    const std::size_t n = tt::fw::decode_record(buf.data() + tt::fw::kRecorderHeaderSize + i * tt::fw::kPackedRecordSize, r);
    EXPECT_EQ(n, tt::fw::kPackedRecordSize);
    const Record e = make(i);
    EXPECT_EQ(r.t_us, e.t_us);
    EXPECT_EQ(r.cycle, e.cycle);
    EXPECT_EQ(r.mode, e.mode);
    EXPECT_EQ(r.faults_active, e.faults_active);
    EXPECT_EQ(r.est_x_t, e.est_x_t);
    EXPECT_EQ(r.xte_trailer, e.xte_trailer);
    EXPECT_EQ(r.seg_tractor, e.seg_tractor);
    EXPECT_EQ(r.delay_us, e.delay_us);
  }
  // Little-endian layout: the first field (t_us) starts right after the header.
  EXPECT_EQ(buf[tt::fw::kRecorderHeaderSize], 0x00U);  // 1e9 = 0x3B9ACA00
  EXPECT_EQ(buf[tt::fw::kRecorderHeaderSize + 1U], 0xCAU);
}

}  // namespace
