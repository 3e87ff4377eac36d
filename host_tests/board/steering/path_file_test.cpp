#include "path_file.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace {

using tt::board::path_file::parse_path;
using tt::board::path_file::PathFileStatus;

tt::board::path_file::PathFileResult parse(const char* text, tt::fw::PathSpec& p) {
  return parse_path(text, std::strlen(text), p);
}

TEST(PathFile, ShippedFileIsThePapersFigure8) {
  tt::fw::PathSpec p{};
  const auto r = tt::board::path_file::load_path_file(TT_SHIPPED_PATH, p);
  ASSERT_EQ(r.status, PathFileStatus::kOk);
  const tt::fw::PathSpec want = tt::fw::make_figure8(25.0F, 10.0F);
  ASSERT_EQ(p.count, want.count);
  EXPECT_EQ(p.heading0_rad, want.heading0_rad);
  for (std::uint32_t i = 0U; i < p.count; ++i) {
    EXPECT_EQ(p.seg[i].length_m, want.seg[i].length_m);
    EXPECT_EQ(p.seg[i].curvature_1pm, want.seg[i].curvature_1pm);
  }
}

TEST(PathFile, SegmentsWithStartPoseCommentsAndClosed) {
  tt::fw::PathSpec p{};
  const auto r = parse("# field 7\n\nstart 1.5, -2 90\nline 20   # headland\narc 15.7 -5\nline 3\nclosed\n", p);
  ASSERT_EQ(r.status, PathFileStatus::kOk);
  EXPECT_FLOAT_EQ(p.x0_m, 1.5F);
  EXPECT_FLOAT_EQ(p.y0_m, -2.0F);
  EXPECT_NEAR(p.heading0_rad, 1.5707963F, 1e-6F);
  ASSERT_EQ(p.count, 3U);
  EXPECT_FLOAT_EQ(p.seg[0].length_m, 20.0F);
  EXPECT_FLOAT_EQ(p.seg[0].curvature_1pm, 0.0F);
  EXPECT_FLOAT_EQ(p.seg[1].curvature_1pm, -0.2F);
  EXPECT_TRUE(p.closed);
}

TEST(PathFile, ErrorsNameTheLine) {
  tt::fw::PathSpec p{};
  EXPECT_EQ(parse("line 10\nline -1\n", p).line, 2U);
  EXPECT_EQ(parse("line 10\nline -1\n", p).status, PathFileStatus::kSyntax);
  EXPECT_EQ(parse("line 10 extra\n", p).status, PathFileStatus::kSyntax);
  EXPECT_EQ(parse("arc 10 0.01\n", p).status, PathFileStatus::kSyntax);       // radius too small
  EXPECT_EQ(parse("line 10\nstart 0 0 0\n", p).status, PathFileStatus::kSyntax);  // start after a segment
  EXPECT_EQ(parse("figure8 25 10\nline 5\n", p).status, PathFileStatus::kSyntax);  // figure8 stands alone
  EXPECT_EQ(parse("line nan\n", p).status, PathFileStatus::kSyntax);
  EXPECT_EQ(parse("# nothing\n", p).status, PathFileStatus::kEmpty);
  EXPECT_EQ(tt::board::path_file::load_path_file("/nonexistent/path.csv", p).status, PathFileStatus::kIoError);
}

TEST(PathFile, TooManySegmentsIsRefused) {
  static char text[4096];
  std::size_t n = 0U;
  for (std::size_t i = 0U; i <= tt::fw::kMaxSegments; ++i) {
    std::memcpy(&text[n], "line 1\n", 7U);
    n += 7U;
  }
  tt::fw::PathSpec p{};
  EXPECT_EQ(parse_path(text, n, p).status, PathFileStatus::kTooManySegments);
}

}  // namespace
