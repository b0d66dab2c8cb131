// The pressure-scheme benchmark's analysis (analysis/pressure_analysis) on
// synthetic signals whose answers are known exactly: impact figures of a
// made-up wall record, standing-wave modes of a sampled surface, the period
// and damping ratio of a damped cosine, time-weighted window statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <functional>

#include "analysis/pressure_analysis.hpp"

using namespace mps2d::analysis;

namespace {
constexpr double kPi = 3.14159265358979323846;

Series sampled(double h, double t0, double t1, const std::function<double(double)>& f) {
  Series s;
  for (double t = t0; t <= t1 + 1e-12; t += h) s.t.push_back(t), s.y.push_back(f(t));
  return s;
}
}  // namespace

TEST(PressureAnalysis, ImpactFiguresOfAMadeUpRecord) {
  // Dry until t* = 2.5, a triangular spike to 3.0 at t* = 2.6, then 0.7
  // until t* = 5.5, then 0.01 (the wall dries) to t* = 7.
  auto p = [](double t) {
    if (t < 2.5) return 0.0;
    if (t < 2.6) return 30.0 * (t - 2.5);
    if (t < 2.7) return 3.0 - 23.0 * (t - 2.6);
    if (t < 5.5) return 0.7;
    return 0.01;
  };
  const ImpactFigures f = impactFigures(sampled(1e-3, 0.0, 7.0, p));
  EXPECT_NEAR(f.arrival, 2.5 + 0.05 / 30.0, 2e-3);
  EXPECT_NEAR(f.peak, 3.0, 0.03);
  EXPECT_NEAR(f.t_peak, 2.6, 2e-3);
  EXPECT_NEAR(f.level, 0.7, 1e-12);
  // Below 0.02 from t* = 5.5 to 6 of the wet span from 2.60 to 6: 0.5/3.4.
  EXPECT_NEAR(f.low_fraction, 0.5 / (6.0 - f.arrival - 0.1), 2e-3);
  // The best window of width w over the spike (slopes 30 up, 23 down) has
  // equal heights at its ends, 23 w / 53 before the top: its mean is
  // 3 - (30 * 23 / 53) w / 2.
  EXPECT_NEAR(f.window_peak, 3.0 - 0.5 * (30.0 * 23.0 / 53.0) * kImpactWindow, 2e-4);
  // From the arrival a over 0.5: the rise from a to 2.6, the fall to 2.7,
  // then 0.7 to a + 0.5.
  const double a = f.arrival, rise = 0.5 * (30.0 * (a - 2.5) + 3.0) * (2.6 - a);
  EXPECT_NEAR(f.impulse, rise + 0.5 * (3.0 + 0.7) * 0.1 + 0.7 * (a + kImpulseSpan - 2.7), 2e-4);
  // From a + 0.02 to a + 0.1 (about 2.522 to 2.602): the rise to 3 at 2.6, then
  // the fall at slope 23; the mean of the two linear pieces.
  const double b0 = a + kImpactWindow, b1 = a + kAfterImpactEnd;
  const double up = 0.5 * (30.0 * (b0 - 2.5) + 3.0) * (2.6 - b0), down = 0.5 * (3.0 + 3.0 - 23.0 * (b1 - 2.6)) * (b1 - 2.6);
  EXPECT_NEAR(f.after_impact, (up + down) / (b1 - b0), 2e-4);
}

TEST(PressureAnalysis, AfterImpactIsTheLevelPastTheSpikeAndNaNWithoutARecord) {
  // A spike of 20 over t* 0.01 at the arrival, then 2.2: the figure reads
  // 2.2 (the experiment's mean 3.5-17 ms after its arrival), the peak 20.
  auto p = [](double t) { return t < 2.45 ? 0.0 : t < 2.46 ? 20.0 : 2.2; };
  const ImpactFigures f = impactFigures(sampled(1e-4, 0.0, 3.0, p));
  EXPECT_NEAR(f.peak, 20.0, 1e-12);
  EXPECT_NEAR(f.after_impact, 2.2, 1e-9);
  // A record that ends before the window does not give a figure.
  EXPECT_TRUE(std::isnan(impactFigures(sampled(1e-4, 0.0, 2.5, p)).after_impact));
  // Nor does a sensor that stays dry.
  EXPECT_TRUE(std::isnan(impactFigures(sampled(1e-3, 0.0, 3.0, [](double) { return 0.0; })).after_impact));
}

TEST(PressureAnalysis, ImpactWindowPeakIgnoresAOneStepSpike) {
  // A level of 2 with one sample of 20 at dt* = 0.0023 (a 0.4 ms step): the
  // largest sample says 20, the window mean about 2 + 18 * 0.0023 / 0.02.
  const double dt = 0.0023;
  auto p = [dt](double t) { return t < 2.5 ? 0.0 : std::abs(t - 2.6) < 0.5 * dt ? 20.0 : 2.0; };
  const ImpactFigures f = impactFigures(sampled(dt, 0.0, 5.0, p));
  EXPECT_NEAR(f.peak, 20.0, 1e-12);
  EXPECT_NEAR(f.window_peak, 2.0 + 18.0 * dt / kImpactWindow, 0.05);
  EXPECT_LT(f.window_peak, 5.0);
}

TEST(PressureAnalysis, MedianOfTheFiniteValues) {
  // The dam-break ensemble's figures (docs/pressure.md).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(median({5.0, 1.0, 3.0}), 3.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(median({nan, 7.0, 1.0, nan, 4.0}), 4.0);  // a failed run's NaN is left out
  EXPECT_TRUE(std::isnan(median({})));
  EXPECT_TRUE(std::isnan(median({nan})));
}

TEST(PressureAnalysis, ReadsTwoColumnsSkippingComments) {
  const std::string path = testing::TempDir() + "/two_columns.dat";
  {
    std::ofstream o(path);
    o << "# t* P*\n0.0 0.1\n\n0.5 0.25\n# note\n1.0 0.5\n";
  }
  const Series s = readTwoColumns(path);
  ASSERT_EQ(s.t.size(), 3u);
  EXPECT_EQ(s.t[1], 0.5);
  EXPECT_EQ(s.y[2], 0.5);
  EXPECT_TRUE(readTwoColumns(path + ".missing").t.empty());
  std::remove(path.c_str());
}

TEST(PressureAnalysis, StandingModesOfASampledSurface) {
  // eta = 0.3 + 0.02 cos(pi x/L) - 0.006 cos(3 pi x/L) over 13 gauges of a
  // 0.7 m tank: the fit returns the amplitudes to round-off, and 0 for the
  // modes not present.
  const double L = 0.7;
  std::vector<double> x, eta;
  for (int i = 0; i < 13; ++i) {
    x.push_back(0.05 + 0.05 * i);
    eta.push_back(0.3 + 0.02 * std::cos(kPi * x.back() / L) - 0.006 * std::cos(3 * kPi * x.back() / L));
  }
  const auto a = standingModes(x, eta, L, 3);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_NEAR(a[0], 0.3, 1e-12);
  EXPECT_NEAR(a[1], 0.02, 1e-12);
  EXPECT_NEAR(a[2], 0.0, 1e-12);
  EXPECT_NEAR(a[3], -0.006, 1e-12);
  EXPECT_THROW(standingModes({0.1, 0.2}, {0.3, 0.3}, L, 3), std::invalid_argument);
}

TEST(PressureAnalysis, DecayFitOfADampedCosine) {
  // a = 0.025 exp(-zeta w t) cos(w t) with T = 1.013 s, zeta = 0.03 (the
  // damping measured before the change of scheme) and 0.004 (near the goal), sampled every
  // 1 ms for 8 s, plus a weak 0.547 s third mode that the extrema must not
  // confuse with the first.
  for (double zeta : {0.03, 0.004}) {
    const double T = 1.013, w = 2 * kPi / T;
    auto a = [&](double t) {
      return 0.025 * std::exp(-zeta * w * t) * std::cos(w * std::sqrt(1 - zeta * zeta) * t) +
             0.0005 * std::cos(2 * kPi * t / 0.547);
    };
    const DecayFit f = decayFit(sampled(1e-3, 0.0, 8.0, a), 0.0, 6.0);
    EXPECT_NEAR(f.period, T / std::sqrt(1 - zeta * zeta), 2e-3 * T) << "zeta " << zeta;
    EXPECT_NEAR(f.damping_ratio, zeta, 0.1 * zeta + 5e-4) << "zeta " << zeta;
    EXPECT_EQ(f.extrema, 12) << "zeta " << zeta;
    EXPECT_NEAR(f.ratio, std::exp(-zeta * w * 5.5 * T), 0.05) << "zeta " << zeta;
  }
  // A signal that never crosses zero has no period.
  const DecayFit none = decayFit(sampled(1e-3, 0.0, 2.0, [](double t) { return 1.0 + t; }), 0.0, 6.0);
  EXPECT_TRUE(std::isnan(none.period));
}

TEST(PressureAnalysis, WindowStatsAreTimeWeighted) {
  // y = 1 on steps of 0.01 s over (0, 1], then y = 3 on one step of 1 s:
  // time-weighted mean 2 over (0, 2], standard deviation 1; the largest
  // deviation from 1 is 2.
  Series s;
  for (int i = 0; i <= 100; ++i) s.t.push_back(0.01 * i), s.y.push_back(1.0);
  s.t.push_back(2.0), s.y.push_back(3.0);
  const WindowStats w = windowStats(s, 0.0, 2.0, 1.0);
  EXPECT_NEAR(w.mean, 2.0, 1e-12);
  EXPECT_NEAR(w.std, 1.0, 1e-12);
  EXPECT_EQ(w.max_dev, 2.0);
  EXPECT_EQ(w.samples, 101u);
  const WindowStats empty = windowStats(s, 5.0, 6.0, 0.0);  // no sample in the window
  EXPECT_TRUE(std::isnan(empty.mean) && std::isnan(empty.std) && std::isnan(empty.max_dev));
}

TEST(PressureAnalysis, LowPassIsAFirstOrderFilter) {
  // Reference: the first-order system dz/dt = (y - z) / tau. A unit step
  // reaches 1 - exp(-t / tau), whatever the steps; a sine of frequency f
  // settles to amplitude 1 / sqrt(1 + (2 pi f tau)^2), lagging by
  // atan(2 pi f tau).
  const double tau = 0.002;
  Series step;
  step.t = {0.0};
  step.y = {0.0};
  for (double t = 0.0007; t < 0.02; t += (step.t.size() % 2 ? 0.0003 : 0.0007)) step.t.push_back(t), step.y.push_back(1.0);
  const Series z = lowPass(step, tau);
  for (std::size_t i = 1; i < z.t.size(); ++i) EXPECT_NEAR(z.y[i], 1.0 - std::exp(-z.t[i] / tau), 1e-12);
  for (const double f : {20.0, 250.0}) {
    Series s;
    const double dt = 1e-5;
    for (int i = 0; i <= 40000; ++i) s.t.push_back(i * dt), s.y.push_back(std::sin(2 * M_PI * f * i * dt));
    const Series zs = lowPass(s, tau);
    const double w = 2 * M_PI * f * tau;
    // Over the last 0.1 s (the transient has decayed by exp(-150)): the
    // settled amplitude, as rms * sqrt(2), and the phase, from the product
    // with sin and cos.
    double ss = 0, sc = 0, sz = 0;
    int n = 0;
    for (std::size_t i = 30000; i < zs.t.size(); ++i, ++n) {
      ss += zs.y[i] * std::sin(2 * M_PI * f * zs.t[i]);
      sc += zs.y[i] * std::cos(2 * M_PI * f * zs.t[i]);
      sz += zs.y[i] * zs.y[i];
    }
    EXPECT_NEAR(std::sqrt(2 * sz / n), 1.0 / std::sqrt(1 + w * w), 2e-3) << f << " Hz";
    // Holding y_i over the step that ends at t_i leads by half a step, pi f dt.
    EXPECT_NEAR(std::atan2(-sc, ss), std::atan(w) - M_PI * f * dt, 2e-4) << f << " Hz";
  }
  EXPECT_THROW(lowPass(step, 0.0), std::invalid_argument);
}
