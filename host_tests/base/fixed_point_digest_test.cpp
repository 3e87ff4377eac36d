// Bit-exactness across targets: this test runs on the host and, in the aarch64 build, under
// qemu-aarch64; the Cortex-M7 image checks the same digest under qemu-system-arm.
#include "fixed_point_digest.hpp"

#include <gtest/gtest.h>

TEST(FixedPointDigest, MatchesGoldenOnThisTarget) {
  EXPECT_EQ(tt::test::fixed_point_digest(), tt::test::kGoldenDigest);
}

TEST(FixedPointDigest, IsSensitiveToTheOperationCount) {
  EXPECT_NE(tt::test::fixed_point_digest(tt::test::kDigestOperations - 1U), tt::test::kGoldenDigest);
}
