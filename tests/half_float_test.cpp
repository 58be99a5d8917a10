// floatToHalf (noise/half_float.h) gives the bits of OpenVDB's half (Imath's imath_float_to_half),
// which io::HalfWriter writes, on every SIMD target: every half boundary and tie, subnormals,
// overflow, infinities, NaNs, and a random sweep of all bit patterns.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <hwy/targets.h>
#include <openvdb/openvdb.h>

#include "noise/half_float.h"

namespace vdbake {
namespace {

float fromBits(uint32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

std::vector<float> inputs() {
  std::vector<float> v;
  // Every high 16 bits with low bits at and around the rounding points of normal halves (bit 12
  // is the half-ulp, bit 13 the kept parity); the high bits cover the subnormal and overflow
  // boundaries and every exponent, both signs, infinities and NaNs.
  const uint32_t lows[] = {0x0000, 0x0001, 0x0fff, 0x1000, 0x1001, 0x1fff, 0x2000, 0x2001,
                           0x2fff, 0x3000, 0x3001, 0x7fff, 0x8000, 0x8001, 0xefff, 0xffff};
  for (uint32_t hi = 0; hi < 0x10000; ++hi)
    for (uint32_t lo : lows) v.push_back(fromBits((hi << 16) | lo));
  std::mt19937 rng(12345);
  for (int i = 0; i < (1 << 22); ++i) v.push_back(fromBits(rng()));
  // An odd count, so the tail path runs too.
  v.push_back(65520.0f);
  return v;
}

TEST(HalfFloat, GivesImathsBitsOnEveryTarget) {
  const std::vector<float> in = inputs();
  std::vector<uint16_t> expected(in.size());
  for (size_t i = 0; i < in.size(); ++i) expected[i] = openvdb::math::half(in[i]).bits();
  int targets = 0;
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    ++targets;
    std::vector<uint16_t> out(in.size(), 0xdead);
    noise::floatToHalf(in.data(), out.data(), out.size());
    size_t wrong = 0, first = 0;
    for (size_t i = 0; i < in.size(); ++i)
      if (out[i] != expected[i] && wrong++ == 0) first = i;
    EXPECT_EQ(wrong, 0u) << hwy::TargetName(target) << ": first at " << in[first] << " gives " << out[first]
                         << ", Imath " << expected[first];
  }
  hwy::SetSupportedTargetsForTest(0);
  EXPECT_GE(targets, 1);
}

TEST(HalfFloat, ShortRunsUseOnlyTheirOwnElements) {
  const float in[3] = {1.0f, -2.0f, 0.5f};
  uint16_t out[4] = {1, 2, 3, 0x7777};
  noise::floatToHalf(in, out, 3);
  EXPECT_EQ(out[0], 0x3c00);
  EXPECT_EQ(out[1], 0xc000);
  EXPECT_EQ(out[2], 0x3800);
  EXPECT_EQ(out[3], 0x7777);
  noise::floatToHalf(in, out, 0);
  EXPECT_EQ(out[0], 0x3c00);
}

}  // namespace
}  // namespace vdbake
