// Wave-gauge analysis (analysis/wave_analysis) on synthetic records whose
// heights, periods, phases, wavelengths and reflection are known exactly:
// pure sines with and without noise, windows of non-integer numbers of
// periods, an added second harmonic, and incident + reflected waves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <optional>
#include <random>
#include <stdexcept>

#include "analysis/wave_analysis.hpp"
#include "waves/wave_theory.hpp"

using namespace mps2d::analysis;
using cplx = std::complex<double>;

namespace {

constexpr double kG = 9.81;

// Deterministic Gaussian noise on every platform: mt19937's output is fixed
// by the standard (std::normal_distribution's is not), Box-Muller on top.
class Noise {
 public:
  Noise(double sigma, std::uint32_t seed) : sigma_(sigma), gen_(seed) {}
  double operator()() {
    const double u1 = (double(gen_()) + 1.0) / 4294967296.0;
    const double u2 = double(gen_()) / 4294967296.0;
    return sigma_ * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  double sigma_;
  std::mt19937 gen_;
};

UniformSeries record(double t0, double dt, double t_end, const std::function<double(double)>& f,
                     double sigma = 0.0, std::uint32_t seed = 1) {
  UniformSeries s;
  s.t0 = t0;
  s.dt = dt;
  Noise noise(sigma, seed);
  const auto n = std::size_t(std::floor((t_end - t0) / dt + 1e-9)) + 1;
  for (std::size_t i = 0; i < n; ++i) s.y.push_back(f(s.time(i)) + (sigma > 0 ? noise() : 0.0));
  return s;
}

// The seed's 4.5 s wave at low tide (Table 1).
constexpr double kT = 1.479, kH = 0.2, kDepth = 0.82;

}  // namespace

TEST(WaveAnalysis, PureSineExactly) {
  // eta = 0.1 cos(omega t + 0.7) + 0.02 over a window of 9.37 periods.
  const double a = 0.5 * kH, w = 2 * M_PI / kT, ph = 0.7;
  const auto s = record(0.0, 0.005, 20.0, [&](double t) { return 0.02 + a * std::cos(w * t + ph); });
  const double ta = 3.1, tb = 3.1 + 9.37 * kT;
  const auto zc = zeroUpCrossing(s, ta, tb);
  EXPECT_EQ(zc.waves, 8u);  // 9.37 periods hold 8 or 9 up-crossing to up-crossing waves
  EXPECT_NEAR(zc.mean_height, kH, 1e-6 * kH);
  EXPECT_NEAR(zc.mean_period, kT, 1e-6 * kT);
  const auto fit = fitHarmonics(s, kT, ta, tb);
  EXPECT_EQ(fit.periods, 9u);
  EXPECT_NEAR(fit.t_end, ta + 9 * kT, 1e-12);
  EXPECT_NEAR(fit.amplitude(1), a, 1e-12);
  EXPECT_NEAR(fit.phase(1), ph, 1e-11);
  EXPECT_NEAR(fit.mean, 0.02, 1e-12);
  EXPECT_NEAR(fit.amplitude(2), 0.0, 1e-12);
  EXPECT_LT(fit.residual_rms, 1e-12);
  EXPECT_NEAR(dominantWavePeriod(s, ta, tb, 0.5, 5.0), kT, 1e-8 * kT);
}

TEST(WaveAnalysis, SineWithNoise) {
  // 1 % of H of white noise (sigma = 2 mm) on 0.1 m amplitude waves sampled
  // at 200 Hz, window 15.3 s. The least-squares amplitude error is
  // sigma sqrt(2/N) = 4e-5 m; zero-crossing heights take the noise's
  // extremes, so they are biased up by about 2 sigma (4 % of H at most).
  const double a = 0.5 * kH, w = 2 * M_PI / kT, ph = -2.0;
  const auto s = record(0.0, 0.005, 20.0, [&](double t) { return a * std::cos(w * t + ph); },
                        0.002, 42);
  const double ta = 4.0, tb = 19.3;
  const auto fit = fitHarmonics(s, kT, ta, tb);
  std::printf("noise: first harmonic %.5f m (0.1), phase %.5f (-2), residual %.5f m\n",
              fit.amplitude(1), fit.phase(1), fit.residual_rms);
  EXPECT_NEAR(fit.amplitude(1), a, 3e-4);
  EXPECT_NEAR(fit.phase(1), ph, 3e-3);
  EXPECT_NEAR(fit.residual_rms, 0.002, 2e-4);  // the noise is what is left
  const auto zc = zeroUpCrossing(s, ta, tb);
  std::printf("noise: zero-crossing H = %.5f m over %zu waves, T = %.5f s\n", zc.mean_height,
              zc.waves, zc.mean_period);
  EXPECT_EQ(zc.waves, 9u);  // the hysteresis keeps noise from splitting waves
  EXPECT_GT(zc.mean_height, kH);
  EXPECT_LT(zc.mean_height, kH + 4 * 0.002);
  EXPECT_NEAR(zc.mean_period, kT, 3e-3);
  EXPECT_NEAR(dominantWavePeriod(s, ta, tb, 0.5, 5.0), kT, 1e-3 * kT);
  // Without hysteresis the same record is split into spurious short waves.
  EXPECT_GT(zeroUpCrossing(s, ta, tb, 0.0).waves, zc.waves);
}

TEST(WaveAnalysis, SecondHarmonicLeavesTheFirstUnchanged) {
  // A Stokes-like record: first harmonic 0.1 m, second 0.0134 m (the seed's
  // 4.5 s wave, bound amplitude a2/a = 0.134) at another phase, third
  // 0.002 m; windows of non-integer numbers of periods.
  const double a = 0.5 * kH, w = 2 * M_PI / kT;
  const double a2 = mps2d::waves::stokesSecondHarmonicAmplitude(kH, kT, kDepth, kG);
  const auto s = record(0.0, 0.004, 25.0, [&](double t) {
    return a * std::cos(w * t + 0.3) + a2 * std::cos(2 * w * t - 1.2) + 0.002 * std::cos(3 * w * t);
  });
  for (double len : {1.0, 3.5, 7.77, 12.2}) {
    const double ta = 2.2, tb = ta + len * kT;
    const auto fit = fitHarmonics(s, kT, ta, tb);
    EXPECT_NEAR(fit.amplitude(1), a, 1e-12) << len;
    EXPECT_NEAR(fit.phase(1), 0.3, 1e-11) << len;
    EXPECT_NEAR(fit.amplitude(2), a2, 1e-12) << len;
    EXPECT_NEAR(fit.phase(2), -1.2, 1e-10) << len;
    EXPECT_NEAR(fit.amplitude(3), 0.002, 1e-12) << len;
  }
  // The zero-crossing period is still T; the height is crest to trough of
  // the whole record (not 2a).
  const auto zc = zeroUpCrossing(s, 2.0, 20.0);
  EXPECT_NEAR(zc.mean_period, kT, 1e-6);
  double hi = -1e9, lo = 1e9;
  for (double t = 0; t < kT; t += 1e-5) {
    const double y = a * std::cos(w * t + 0.3) + a2 * std::cos(2 * w * t - 1.2) + 0.002 * std::cos(3 * w * t);
    hi = std::max(hi, y), lo = std::min(lo, y);
  }
  EXPECT_NEAR(zc.mean_height, hi - lo, 1e-6);
  // The dominant period is the fundamental's.
  EXPECT_NEAR(dominantWavePeriod(s, 2.0, 20.0, 0.3, 5.0), kT, 1e-3 * kT);
}

namespace {
// Incident a cos(k x - w t + eI) plus reflected Kr a cos(k x + w t + eR),
// each with its Stokes bound second harmonic.
struct TwoWaves {
  double a, Kr, eI, eR, k, w, a2;
  double operator()(double x, double t) const {
    const double pi = k * x - w * t + eI, pr = k * x + w * t + eR;
    return a * std::cos(pi) + a2 * std::cos(2 * pi) + Kr * (a * std::cos(pr) + Kr * a2 * std::cos(2 * pr));
  }
};
}  // namespace

TEST(WaveAnalysis, IncidentReflectedSeparation) {
  const double k = mps2d::waves::wavenumber(kT, kDepth, kG), L = 2 * M_PI / k;
  const double a = 0.5 * kH, w = 2 * M_PI / kT;
  const double a2 = mps2d::waves::stokesSecondHarmonicAmplitude(kH, kT, kDepth, kG);
  // Goda-Suzuki: two gauges 0.4 m = 0.126 L apart; Mansard-Funke: x12 =
  // L/10, x13 = 0.8 m = 0.253 L (in their range L/6 .. L/3).
  const std::vector<double> x2 = {6.0, 6.4};
  const std::vector<double> x3 = {6.0, 6.0 + L / 10, 6.8};
  for (double Kr : {0.05, 0.3}) {
    const TwoWaves f{a, Kr, 0.4, -1.1, k, w, a2};
    for (double sigma : {0.0, 0.002}) {
      std::vector<UniformSeries> g2, g3;
      std::uint32_t seed = 7;
      for (double x : x2) g2.push_back(record(0, 0.005, 20, [&](double t) { return f(x, t); }, sigma, seed++));
      for (double x : x3) g3.push_back(record(0, 0.005, 20, [&](double t) { return f(x, t); }, sigma, seed++));
      const auto gs = separateIncidentReflected(g2, x2, kT, k, 4.0, 19.0);
      const auto mf = separateIncidentReflected(g3, x3, kT, k, 4.0, 19.0);
      std::printf("Kr = %.2f, noise %.3f m: Goda-Suzuki Kr = %.5f a_I = %.5f (q = %.3f); "
                  "Mansard-Funke Kr = %.5f a_I = %.5f (q = %.3f)\n",
                  Kr, sigma, gs.reflection_coefficient, gs.incident_amplitude, gs.conditioning,
                  mf.reflection_coefficient, mf.incident_amplitude, mf.conditioning);
      const double tolK = sigma > 0 ? 5e-3 : 1e-10, tolA = sigma > 0 ? 5e-4 : 1e-11;
      for (const auto* r : {&gs, &mf}) {
        EXPECT_NEAR(r->reflection_coefficient, Kr, tolK);
        EXPECT_NEAR(r->incident_amplitude, a, tolA);
        EXPECT_NEAR(r->reflected_amplitude, Kr * a, tolA);
        if (sigma == 0) {
          // Phases at x = 0: incident z = a e^{-i eI}, reflected Kr a e^{i eR}.
          EXPECT_NEAR(std::abs(r->incident - std::polar(a, -0.4)), 0.0, 1e-11);
          EXPECT_NEAR(std::abs(r->reflected - std::polar(Kr * a, -1.1)), 0.0, 1e-11);
          EXPECT_LT(r->residual, 1e-12);
        }
      }
    }
  }
}

// A steep wave longer than linear theory says: records of an incident wave
// (a = 0.1 m) and a 2 % reflection, both with the wavenumber k(H) of a
// synthetic amplitude dispersion k(H) = k0 / (1 + 1.4 H^2) at H = 0.2 m
// (5.6 % longer than the linear wave, as Stokes' third order makes the
// seed's 4 s wave at low tide). Reference: the records' own Kr = 0.02 and
// k(0.2). The separation with linear k0 is far off (asserted > 0.035, so
// the test sees the effect); with the amplitude dispersion it is exact to
// 1e-7 and finds k(0.2).
TEST(WaveAnalysis, SeparationWithAmplitudeDispersion) {
  const double k0 = mps2d::waves::wavenumber(kT, kDepth, kG);
  auto kOf = [k0](double H) { return k0 / (1.0 + 1.4 * H * H); };
  const double a = 0.1, Kr = 0.02, kt = kOf(2 * a), w = 2 * M_PI / kT;
  const TwoWaves f{a, Kr, 0.4, -1.1, kt, w, 0.0};
  const std::vector<double> x = {6.0, 6.3, 6.8};
  std::vector<UniformSeries> g;
  std::uint32_t seed = 3;
  for (double xi : x) g.push_back(record(0, 0.005, 20, [&](double t) { return f(xi, t); }, 0.0, seed++));
  const auto lin = separateIncidentReflected(g, x, kT, k0, 4.0, 19.0);
  const auto dis = separateWithAmplitudeDispersion(g, x, kT, kOf, 4.0, 19.0);
  std::printf("linear k0 = %.4f: Kr = %.4f; amplitude dispersion k = %.4f (true %.4f): Kr = %.6f\n", k0,
              lin.reflection_coefficient, dis.wavenumber, kt, dis.reflection_coefficient);
  EXPECT_GT(lin.reflection_coefficient, 0.035);
  EXPECT_NEAR(dis.reflection_coefficient, Kr, 1e-7);
  EXPECT_NEAR(dis.incident_amplitude, a, 1e-9);
  EXPECT_NEAR(dis.wavenumber, kt, 1e-8 * kt);
  // A dispersion relation that never lets k settle is refused, not iterated for ever.
  auto jumpy = [k0](double H) { return k0 * (1.0 + 0.05 * std::sin(1e4 * H)); };
  EXPECT_THROW(separateWithAmplitudeDispersion(g, x, kT, jumpy, 4.0, 19.0), std::runtime_error);
}

TEST(WaveAnalysis, SeparationRejectsSingularSpacing) {
  const double k = mps2d::waves::wavenumber(kT, kDepth, kG), L = 2 * M_PI / k;
  // Two gauges: q = |cos k d|.
  EXPECT_NEAR(separationConditioning({1.0, 1.0 + 0.2 * L}, k), std::abs(std::cos(0.4 * M_PI)), 1e-14);
  const cplx z1(0.1, 0.0), z2(0.0, 0.1);
  // The Goda-Suzuki range 0.05 < d/L < 0.45, repeated every L/2.
  for (double d : {0.06, 0.25, 0.44, 0.56, 0.94}) EXPECT_NO_THROW(godaSuzuki(0.0, z1, d * L, z2, k)) << d;
  for (double d : {0.02, 0.5, 0.47, 1.0, 1.03}) EXPECT_THROW(godaSuzuki(0.0, z1, d * L, z2, k), std::invalid_argument) << d;
  try {
    godaSuzuki(4.0, z1, 4.0 + 0.5 * L, z2, k);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("0.5"), std::string::npos) << e.what();
  }
  // The seed's gauges at 4.0 and 6.0 m for the 5 s wave (L = 3.90 m): 2 m
  // is 0.512 L, useless for separation.
  const double k5 = mps2d::waves::wavenumber(1.698, kDepth, kG);
  EXPECT_THROW(godaSuzuki(4.0, z1, 6.0, z2, k5), std::invalid_argument);
  // A layout that serves every Table 1 wave (L = 2.50 to 3.90 m): gauges 0,
  // 0.3 and 0.8 m apart (and the pair 0, 0.8 m for Goda-Suzuki).
  const double depths[2] = {0.82, 1.02};
  const double periods[2][3] = {{1.285, 1.479, 1.698}, {1.272, 1.446, 1.638}};
  for (int tide = 0; tide < 2; ++tide)
    for (double T : periods[tide]) {
      const double kk = mps2d::waves::wavenumber(T, depths[tide], kG);
      const double q3 = separationConditioning({0.0, 0.3, 0.8}, kk), q2 = separationConditioning({0.0, 0.8}, kk);
      std::printf("h = %.2f T = %.3f L = %.3f: q(0, 0.3, 0.8 m) = %.3f, q(0, 0.8 m) = %.3f, "
                  "q(4, 6 m) = %.3f (limit %.3f)\n",
                  depths[tide], T, 2 * M_PI / kk, q3, q2, separationConditioning({4.0, 6.0}, kk),
                  separationConditioningLimit());
      EXPECT_LT(q3, separationConditioningLimit());
      EXPECT_LT(q2, separationConditioningLimit());
    }
  // Three gauges: singular only when every spacing is a multiple of L/2.
  EXPECT_THROW(mansardFunke({0.0, 0.5 * L, L}, {z1, z2, z1}, k), std::invalid_argument);
  EXPECT_NO_THROW(mansardFunke({0.0, 0.5 * L, 0.75 * L}, {z1, z2, z1}, k));
  EXPECT_THROW(mansardFunke({0.0, 0.3}, {z1, z2}, k), std::invalid_argument);
}

TEST(WaveAnalysis, WavelengthFromPhase) {
  const double k = mps2d::waves::wavenumber(kT, kDepth, kG), L = 2 * M_PI / k, w = 2 * M_PI / kT;
  auto wave = [&](double x) { return [=](double t) { return 0.1 * std::cos(k * x - w * t + 0.9); }; };
  // Gauges closer than, and further apart than, one wavelength (d = 4.2 m =
  // 1.33 L: the phase alone is ambiguous); estimates 10 % off either way.
  for (double d : {0.5, 4.2}) {
    const auto s1 = record(0, 0.005, 20, wave(5.0)), s2 = record(0, 0.005, 20, wave(5.0 + d));
    const auto z1 = fitHarmonics(s1, kT, 5.0, 18.0).z[0], z2 = fitHarmonics(s2, kT, 5.0, 18.0).z[0];
    for (double est : {0.9 * L, L, 1.1 * L})
      EXPECT_NEAR(wavelengthFromPhase(z1, z2, d, est), L, 1e-9 * L) << "d = " << d << " est " << est;
  }
  EXPECT_THROW(wavelengthFromPhase(cplx(1, 0), cplx(1, 0), 0.0, L), std::invalid_argument);
}

TEST(WaveAnalysis, TransmissivityEq25) {
  EXPECT_DOUBLE_EQ(transmissivity(0.1, 0.2), 50.0);
  EXPECT_DOUBLE_EQ(transmissivity(0.0, 0.2), 0.0);
  EXPECT_DOUBLE_EQ(transmissivity(0.25, 0.2), 125.0);
  EXPECT_THROW(transmissivity(0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(transmissivity(-0.1, 0.2), std::invalid_argument);
}

TEST(WaveAnalysis, BadWindowsThrow) {
  const auto s = record(1.0, 0.01, 10.0, [](double t) { return std::sin(2 * M_PI * t); });
  EXPECT_THROW(windowSamples(s, 0.5, 5.0), std::invalid_argument);   // before the record
  EXPECT_THROW(windowSamples(s, 2.0, 10.5), std::invalid_argument);  // after it
  EXPECT_THROW(windowSamples(s, 5.0, 5.0), std::invalid_argument);
  EXPECT_THROW(fitHarmonics(s, 1.0, 2.0, 2.9), std::invalid_argument);    // < one period
  EXPECT_THROW(fitHarmonics(s, 0.05, 2.0, 5.0), std::invalid_argument);   // 5 samples per period
  EXPECT_THROW(zeroUpCrossing(s, 2.1, 2.9), std::invalid_argument);       // no complete wave
  const auto r = windowSamples(s, 2.0, 3.0);
  EXPECT_EQ(r.first, 100u);
  EXPECT_EQ(r.last, 201u);
}

// The window of a record cut short (a failed run, flume_sweep's partial
// analysis): cut to one period before the stop, and only when two periods
// of it remain. Window [10, 20] s, period 2 s: stopping at 25 s leaves the
// window whole (one period before the stop is after its end), at 18 s it
// ends at 16 s, at 16 s it ends at 14 s (exactly two periods: kept), just
// before 16 s less than two periods remain (nothing). The values are sums
// and differences of small integers, exact in binary.
TEST(WaveAnalysis, WindowEndBeforeAStop) {
  EXPECT_EQ(windowEndBefore(10.0, 20.0, 25.0, 2.0), std::optional<double>(20.0));
  EXPECT_EQ(windowEndBefore(10.0, 20.0, 22.0, 2.0), std::optional<double>(20.0));
  EXPECT_EQ(windowEndBefore(10.0, 20.0, 18.0, 2.0), std::optional<double>(16.0));
  EXPECT_EQ(windowEndBefore(10.0, 20.0, 16.0, 2.0), std::optional<double>(14.0));
  EXPECT_FALSE(windowEndBefore(10.0, 20.0, 15.96875, 2.0).has_value());
  EXPECT_FALSE(windowEndBefore(10.0, 20.0, 11.0, 2.0).has_value());  // stopped inside the window's first period
  EXPECT_FALSE(windowEndBefore(10.0, 20.0, 5.0, 2.0).has_value());   // before the window
  // A window shorter than two periods is never enough, however late the stop.
  EXPECT_FALSE(windowEndBefore(10.0, 13.0, 30.0, 2.0).has_value());
  // min_periods: one period suffices.
  EXPECT_EQ(windowEndBefore(10.0, 20.0, 14.0, 2.0, 1.0), std::optional<double>(12.0));
  EXPECT_FALSE(windowEndBefore(10.0, 20.0, 13.5, 2.0, 1.0).has_value());
  EXPECT_THROW(windowEndBefore(10.0, 20.0, 18.0, 0.0), std::invalid_argument);
  EXPECT_THROW(windowEndBefore(10.0, 20.0, 18.0, 2.0, 0.0), std::invalid_argument);
  EXPECT_THROW(windowEndBefore(20.0, 10.0, 18.0, 2.0), std::invalid_argument);
  EXPECT_THROW(windowEndBefore(10.0, 20.0, std::nan(""), 2.0), std::invalid_argument);
}

// The orbit of a point whose x and y oscillate at one frequency, against
// the ellipse sampled point by point: x = a cos(wt), y = b sin(wt) is the
// ellipse of semi-axes a and b along x; in-phase motions trace a line; any
// phase gives the axes the samples reach.
TEST(WaveAnalysis, OrbitEllipseOfKnownMotions) {
  using C = std::complex<double>;
  // x = 0.03 cos wt -> X = 0.03; y = 0.01 sin wt = Re{-0.01 i e^{iwt}} -> Y = -0.01 i.
  auto e = orbitEllipse(C(0.03, 0.0), C(0.0, -0.01));
  EXPECT_NEAR(e.major, 0.03, 1e-15);
  EXPECT_NEAR(e.minor, 0.01, 1e-15);
  EXPECT_NEAR(e.ratio, 1.0 / 3.0, 1e-14);
  EXPECT_NEAR(e.angle, 0.0, 1e-14);
  // Heave larger than surge: the major axis is vertical.
  e = orbitEllipse(C(0.0, 0.01), C(0.03, 0.0));
  EXPECT_NEAR(std::abs(e.angle), 0.5 * M_PI, 1e-14);
  EXPECT_NEAR(e.ratio, 1.0 / 3.0, 1e-14);
  // In phase: a line at 45 degrees, semi-length |X| sqrt 2.
  e = orbitEllipse(C(0.02, 0.01), C(0.02, 0.01));
  EXPECT_NEAR(e.minor, 0.0, 1e-9);
  EXPECT_NEAR(e.ratio, 0.0, 1e-7);
  EXPECT_NEAR(e.major, std::abs(C(0.02, 0.01)) * std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(e.angle, 0.25 * M_PI, 1e-12);
  // A general pair against the orbit sampled at 36000 phases (sampling error
  // at the minimum ~ major^2 / (2 minor) (pi / 36000)^2 = 2e-9 m).
  const C X(0.013, -0.021), Y(-0.008, 0.017);
  e = orbitEllipse(X, Y);
  double rmax = 0.0, rmin = 1e9;
  for (int i = 0; i < 36000; ++i) {
    const C u = std::polar(1.0, 2.0 * M_PI * i / 36000.0);
    const double r = std::hypot(std::real(X * u), std::real(Y * u));
    rmax = std::max(rmax, r);
    rmin = std::min(rmin, r);
  }
  EXPECT_NEAR(e.major, rmax, 1e-6 * rmax);
  EXPECT_NEAR(e.minor, rmin, 1e-6 * rmax);
  EXPECT_EQ(orbitEllipse(C(0, 0), C(0, 0)).ratio, 0.0);
}

// A first-order wave with its Stokes bound second harmonic and a free second
// harmonic (what a piston's first-order motion adds, Madsen 1971), sampled
// at the sweep's five gauges (4, 5, 6, 6.3, 6.8 m) as gauge records: the
// second harmonics fitted at each gauge and separated give back both
// amplitudes and phases.
TEST(WaveAnalysis, BoundAndFreeSecondHarmonicsSeparated) {
  const double T = 1.285, h = 0.82, w = 2 * M_PI / T;
  const double k = 2 * M_PI / mps2d::waves::wavelength(T, h, kG), k2 = 2 * M_PI / mps2d::waves::wavelength(T / 2, h, kG);
  const double a = 0.1, ab = 0.012, af = 0.009, pf = 0.8;
  const std::vector<double> xs = {4.0, 5.0, 6.0, 6.3, 6.8};
  std::vector<cplx> z2;
  for (double x : xs) {
    const auto s = record(0.0, 0.005, 20.0, [&](double t) {
      return a * std::cos(k * x - w * t) + ab * std::cos(2 * (k * x - w * t)) + af * std::cos(k2 * x - 2 * w * t + pf);
    });
    z2.push_back(fitHarmonics(s, T, 5.0, 18.0, 3).z[1]);
  }
  const auto bf = separateBoundFree(xs, z2, 2 * k, k2);
  EXPECT_NEAR(std::abs(bf.bound), ab, 1e-6);
  EXPECT_NEAR(std::abs(bf.free), af, 1e-6);
  // eta = Re{z e^{i 2 w t}}: af cos(k2 x - 2wt + pf) has z = af e^{-i (k2 x + pf)}, F = af e^{-i pf}.
  EXPECT_NEAR(std::arg(bf.free), -pf, 1e-4);
  EXPECT_NEAR(std::arg(bf.bound), 0.0, 1e-4);
  EXPECT_LT(bf.residual, 1e-6);
  // Two gauges a whole beat apart cannot tell them apart.
  const double beat = 2 * M_PI / std::abs(k2 - 2 * k);
  EXPECT_THROW(separateBoundFree({4.0, 4.0 + beat}, {z2[0], z2[1]}, 2 * k, k2), std::invalid_argument);
}
