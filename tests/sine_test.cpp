// sinInPlace (noise/sine.h): within 1 ulp of libm's std::sin everywhere, equal to it on tiny,
// huge and non-finite arguments, and the same bits on every SIMD target.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include "noise/sine.h"

namespace vdbake::noise {
namespace {

int64_t orderedBits(double x) {
  int64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b < 0 ? std::numeric_limits<int64_t>::min() - b : b;
}

std::vector<double> arguments() {
  std::vector<double> v;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-262144.0, 262144.0), narrow(-20.0, 20.0);
  for (int i = 0; i < 200000; ++i) v.push_back(wide(rng));
  for (int i = 0; i < 200000; ++i) v.push_back(narrow(rng));
  // Near multiples of pi/2, where the reduction cancels, and around the kernels' thresholds.
  for (int k = -4000; k <= 4000; ++k) {
    const double m = k * 1.5707963267948966;
    for (double e : {0.0, 1e-300, 1e-12, -1e-9, 0.3, -0.3, 0.78125, 0.785})
      v.push_back(m + e), v.push_back(std::nextafter(m + e, 1e9)), v.push_back(std::nextafter(m + e, -1e9));
  }
  for (double x : {0.0, -0.0, 1e-310, 1e-20, 1.4901161193847656e-08, 262143.99, 262144.0, 1e7, 1e22, -3e300,
                   std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()})
    v.push_back(x);
  v.push_back(1.0);  // an odd count: the tail
  return v;
}

TEST(Sine, WithinOneUlpOfLibmOnEveryTargetAndTheSameBitsOnAll) {
  const std::vector<double> in = arguments();
  std::vector<double> first;
  int targets = 0;
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    ++targets;
    std::vector<double> out = in;
    sinInPlace(out.data(), out.size());
    size_t exact = 0, beyond = 0;
    for (size_t i = 0; i < in.size(); ++i) {
      const double want = std::sin(in[i]);
      if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(out[i])) << in[i];
        continue;
      }
      const int64_t ulps = orderedBits(out[i]) - orderedBits(want);
      exact += ulps == 0;
      if ((ulps > 1 || ulps < -1) && beyond++ < 5)
        ADD_FAILURE() << hwy::TargetName(target) << ": sin(" << in[i] << ") = " << out[i] << ", libm " << want;
      const double a = std::fabs(in[i]);
      if (!(a >= 1.4901161193847656e-08 && a < 262144.0)) {
        EXPECT_EQ(orderedBits(out[i]), orderedBits(want)) << in[i];
      }
    }
    EXPECT_EQ(beyond, 0u) << hwy::TargetName(target);
    // glibc's sin is correctly rounded nearly everywhere, fdlibm's kernels within 0.8 ulp: they
    // agree on about 7 arguments in 8 (measured: 87.5% here).
    EXPECT_GT(static_cast<double>(exact), 0.8 * static_cast<double>(in.size())) << hwy::TargetName(target);
    if (first.empty()) {
      first = out;
    } else {
      for (size_t i = 0; i < in.size(); ++i)
        if (!(std::isnan(first[i]) && std::isnan(out[i]))) {
          ASSERT_EQ(orderedBits(out[i]), orderedBits(first[i])) << hwy::TargetName(target) << " at sin(" << in[i] << ")";
        }
    }
  }
  hwy::SetSupportedTargetsForTest(0);
  EXPECT_GE(targets, 1);
}

}  // namespace
}  // namespace vdbake::noise
