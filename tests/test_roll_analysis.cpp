// The roll-history analysis of the body-model comparison on synthetic
// signals whose period, amplitude, modulation and lag are known exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/roll_analysis.hpp"

using namespace mps2d::analysis;

namespace {
std::vector<double> sampled(double h, double T, double (*f)(double)) {
  std::vector<double> y;
  for (double t = 0; t < T - 1e-12; t += h) y.push_back(f(t));
  return y;
}
}  // namespace

TEST(RollAnalysis, DominantPeriodOfASinusoid) {
  // 10 s of a 1.03 s sine plus a weaker 0.4 s one: the peak is found to 1e-3 s.
  auto y = sampled(0.005, 10.0, [](double t) { return 0.02 * std::sin(2 * M_PI * t / 1.03) + 0.005 * std::sin(2 * M_PI * t / 0.4); });
  EXPECT_NEAR(dominantPeriod(y, 0.005, 0.3, 5.0), 1.03, 1e-3);
}

TEST(RollAnalysis, AmplitudeAndModulation) {
  // Amplitude 0.1 (1 + 0.5 cos(2 pi t/10)). Each period's half range is the
  // mean of the envelope at its crest and trough (t = k + 1/4, k + 3/4): for
  // k = 0 that is 0.1 (1 + 0.25 (cos(pi/20) + cos(3 pi/20))) = 0.1472 and for
  // k = 4 it is 0.1 (1 + 0.25 (cos(17 pi/20) + cos(19 pi/20))) = 0.0530, so
  // the index is (0.1472 - 0.0530)/(0.1472 + 0.0530) = 0.4705.
  auto y = sampled(0.001, 10.0, [](double t) { return 0.1 * (1 + 0.5 * std::cos(2 * M_PI * t / 10)) * std::sin(2 * M_PI * t); });
  const auto a = amplitudesPerPeriod(y, 0.001, 1.0);
  ASSERT_EQ(a.size(), 10u);
  EXPECT_NEAR(modulationIndex(a), 0.4705, 1e-3);
  auto steady = sampled(0.001, 5.0, [](double t) { return 0.1 * std::sin(2 * M_PI * t); });
  EXPECT_NEAR(modulationIndex(amplitudesPerPeriod(steady, 0.001, 1.0)), 0.0, 1e-4);
  EXPECT_NEAR(amplitudesPerPeriod(steady, 0.001, 1.0).front(), 0.1, 1e-4);
  // The settled amplitude is the mean of the last three periods' (k = 7, 8,
  // 9 of the modulated signal), and of all of them when there are fewer.
  EXPECT_NEAR(settledAmplitude(a), (a[7] + a[8] + a[9]) / 3.0, 1e-15);
  EXPECT_NEAR(settledAmplitude(amplitudesPerPeriod(steady, 0.001, 1.0), 10), 0.1, 1e-4);
  EXPECT_EQ(settledAmplitude(amplitudesPerPeriod(std::vector<double>(100, 1.0), 0.001, 1.0)), 0.0);
}

TEST(RollAnalysis, PhaseLagAndRmsDifference) {
  // b lags a by 0.07 s; the lag is found to the sampling step. The RMS of the
  // difference of two unit sines shifted by phi is sqrt(2) |sin(phi/2)|.
  auto a = sampled(0.005, 8.0, [](double t) { return std::sin(2 * M_PI * t); });
  auto b = sampled(0.005, 8.0, [](double t) { return std::sin(2 * M_PI * (t - 0.07)); });
  EXPECT_NEAR(phaseLag(a, b, 0.005, 0.5), 0.07, 0.005 + 1e-12);
  EXPECT_NEAR(phaseLag(b, a, 0.005, 0.5), -0.07, 0.005 + 1e-12);
  EXPECT_NEAR(rmsDifference(a, b), std::sqrt(2.0) * std::sin(M_PI * 0.07), 2e-3);
}

TEST(RollAnalysis, ResampleIsLinear) {
  Series s{{0.0, 1.0, 3.0}, {0.0, 2.0, 6.0}};
  const auto r = resample(s, 0.0, 3.0, 0.5);
  ASSERT_EQ(r.size(), 7u);
  EXPECT_NEAR(r[1], 1.0, 1e-14);
  EXPECT_NEAR(r[5], 5.0, 1e-14);
}
