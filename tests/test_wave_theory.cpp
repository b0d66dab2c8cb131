// Linear wave theory and piston-wavemaker theory (waves/wave_theory) against
// the seed's Table 1, exact limits and identities.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "waves/wave_theory.hpp"

using namespace mps2d::waves;

namespace {
constexpr double kG = 9.81;
constexpr double kEps = std::numeric_limits<double>::epsilon();
}  // namespace

TEST(WaveTheory, DispersionReproducesSeedTable1) {
  // Seed Table 1 (model scale): the same three wavelengths at low tide
  // (h = 0.82 m) and high tide (h = 1.02 m) from different periods. Each
  // must come out of linear dispersion within 0.5 %.
  struct Case {
    double h, T, L;
  };
  const Case cases[] = {{0.82, 1.285, 2.498}, {0.82, 1.479, 3.162}, {0.82, 1.698, 3.903},
                        {1.02, 1.272, 2.498}, {1.02, 1.446, 3.162}, {1.02, 1.638, 3.903}};
  for (const auto& c : cases) {
    const double L = wavelength(c.T, c.h, kG);
    const double dev = (L - c.L) / c.L;
    std::printf("Table 1: h = %.2f m, T = %.3f s: L = %.4f m, table %.3f m, deviation %+.3f %%\n",
                c.h, c.T, L, c.L, 100.0 * dev);
    EXPECT_LT(std::abs(dev), 0.005) << "h = " << c.h << " T = " << c.T;
  }
}

TEST(WaveTheory, DispersionToMachinePrecisionAtAllDepths) {
  // omega^2 h / g from 1e-10 (kh ~ 1e-5) to 1e4 (kh = 1e4): the residual of
  // omega^2 = g k tanh kh is at round-off, the scale the equation is
  // computed at.
  for (double y = 1e-10; y < 2e4; y *= 3.7) {
    const double h = 1.0;
    const double omega = std::sqrt(y * kG / h);
    const double T = 2.0 * M_PI / omega;
    const double k = wavenumber(T, h, kG);
    const double res = (kG * k * std::tanh(k * h) - omega * omega) / (omega * omega);
    EXPECT_LT(std::abs(res), 8 * kEps) << "y = " << y;
    // and the inverse function gives the period back.
    EXPECT_NEAR(periodFromWavelength(2.0 * M_PI / k, h, kG) / T, 1.0, 8 * kEps) << "y = " << y;
  }
}

TEST(WaveTheory, DeepAndShallowWaterLimits) {
  // Deep water (kh ~ 1000): L = g T^2 / (2 pi), c = g T / (2 pi), cg = c / 2.
  {
    const double T = 2.0, h = 1000.0;
    EXPECT_NEAR(wavelength(T, h, kG) / (kG * T * T / (2 * M_PI)), 1.0, 1e-14);
    EXPECT_NEAR(phaseVelocity(T, h, kG) / (kG * T / (2 * M_PI)), 1.0, 1e-14);
    EXPECT_NEAR(groupVelocity(T, h, kG) / phaseVelocity(T, h, kG), 0.5, 1e-14);
  }
  // Shallow water (kh ~ 0.01): c = sqrt(g h) (1 - (kh)^2 / 6 + ...), cg -> c.
  {
    const double T = 100.0, h = 0.1;
    const double k = wavenumber(T, h, kG), x = k * h;
    ASSERT_LT(x, 0.02);
    EXPECT_NEAR(phaseVelocity(T, h, kG) / std::sqrt(kG * h), 1.0 - x * x / 6.0, 1e-9);
    EXPECT_NEAR(groupVelocity(T, h, kG) / phaseVelocity(T, h, kG), 1.0 - x * x / 3.0, 1e-8);
  }
}

TEST(WaveTheory, GroupVelocityIsDomegaDk) {
  // cg = d omega / dk at intermediate depth, by a central difference of the
  // dispersion relation omega(k) = sqrt(g k tanh kh).
  const double h = 0.82;
  for (double T : {1.285, 1.479, 1.698, 3.0}) {
    const double k = wavenumber(T, h, kG), dk = 1e-5 * k;
    auto omega = [&](double kk) { return std::sqrt(kG * kk * std::tanh(kk * h)); };
    const double fd = (omega(k + dk) - omega(k - dk)) / (2 * dk);
    EXPECT_NEAR(groupVelocity(T, h, kG) / fd, 1.0, 1e-8) << "T = " << T;
  }
}

TEST(WaveTheory, BieselTransferFunction) {
  // The stable form equals 2 (cosh 2kh - 1) / (sinh 2kh + 2kh) where the
  // direct form is accurate, and has the limits kh (shallow) and 2 (deep).
  for (double x : {0.05, 0.3, 1.0, 2.0, 5.0}) {
    const double direct = 2.0 * (std::cosh(2 * x) - 1.0) / (std::sinh(2 * x) + 2 * x);
    EXPECT_NEAR(pistonHeightToStroke(x, 1.0) / direct, 1.0, 1e-13) << "kh = " << x;
  }
  // Shallow water: H/S = 4 sinh^2 x / (sinh 2x + 2x) = x (1 - x^4/45 + O(x^6)).
  for (double x : {1e-8, 1e-5, 1e-3, 1e-2, 0.05}) {
    EXPECT_NEAR(pistonHeightToStroke(x, 1.0) / x, 1.0 - std::pow(x, 4) / 45.0,
                1e-14 + std::pow(x, 6))
        << "kh = " << x;
  }
  EXPECT_NEAR(pistonHeightToStroke(20.0, 1.0), 2.0, 1e-15);
  EXPECT_EQ(pistonHeightToStroke(1e4, 1.0), 2.0);  // no overflow to NaN
  // Stroke for the seed's H = 0.2 m wave: S = H / (H/S).
  const double T = 1.479, h = 0.82;
  const double S = pistonStroke(0.2, T, h, kG);
  EXPECT_NEAR(S * pistonHeightToStroke(wavenumber(T, h, kG), h), 0.2, 1e-15);
  std::printf("Biesel: H = 0.2 m, T = %.3f s, h = %.2f m: H/S = %.4f, S = %.4f m\n", T, h,
              0.2 / S, S);
}

// Stokes' third-order wavelength (Fenton 1985): in deep water c = c0 (1 +
// (ka)^2 / 2) at fixed k, so omega = sqrt(g k) (1 + (ka)^2 / 2), and for
// small ka the wave is longer than linear theory by (ka)^2 to leading
// order; at any depth the excess is (ka)^2 C2 / n (n = cg / c, from
// d ln omega / d ln k = n); a vanishing height gives back linear theory.
TEST(WaveTheory, StokesThirdOrderAmplitudeDispersion) {
  {
    const double T = 1.0, h = 100.0, H = 0.002;
    const double k = wavenumber(T, h, kG), ka = k * H / 2;
    EXPECT_NEAR(stokesThirdOrderWavelength(H, T, h, kG) / wavelength(T, h, kG) - 1.0, ka * ka, 1e-3 * ka * ka);
  }
  // The seed's steepest Table 1 wave, H/L = 0.08: exact solution of its own
  // dispersion relation, and the first-order estimate of its excess.
  const double H = 0.2, T = 1.285, h = 0.82;
  const double L3 = stokesThirdOrderWavelength(H, T, h, kG), k3 = 2 * M_PI / L3;
  const double S = 1 / std::cosh(2 * k3 * h), C2 = (2 + 7 * S * S) / (4 * (1 - S) * (1 - S));
  const double omega = k3 * std::sqrt(kG * std::tanh(k3 * h) / k3) * (1 + k3 * k3 * H * H / 4 * C2);
  EXPECT_NEAR(omega, 2 * M_PI / T, 1e-12);
  const double k = wavenumber(T, h, kG), n = groupVelocity(T, h, kG) / phaseVelocity(T, h, kG);
  const double est = k * k * H * H / 4 * C2 / n;
  EXPECT_NEAR(L3 / wavelength(T, h, kG) - 1.0, est, 0.15 * est);
  EXPECT_GT(L3 / wavelength(T, h, kG), 1.05);
  EXPECT_LT(L3 / wavelength(T, h, kG), 1.07);
  EXPECT_NEAR(stokesThirdOrderWavelength(1e-7, T, h, kG), wavelength(T, h, kG), 1e-12);
  EXPECT_THROW(stokesThirdOrderWavelength(0.0, T, h, kG), std::invalid_argument);
}

TEST(WaveTheory, StokesSecondHarmonicLimits) {
  // Deep water a2 = k a^2 / 2; shallow water a2 = 3 k a^2 / (4 (kh)^3).
  {
    const double H = 0.1, T = 1.0, h = 100.0, a = H / 2;
    const double k = wavenumber(T, h, kG);
    EXPECT_NEAR(stokesSecondHarmonicAmplitude(H, T, h, kG) / (0.5 * k * a * a), 1.0, 1e-14);
  }
  {
    const double H = 0.001, T = 60.0, h = 0.5, a = H / 2;
    const double k = wavenumber(T, h, kG), x = k * h;
    ASSERT_LT(x, 0.03);
    // (3 - s^2)/(4 s^3) with s = tanh x = 3/(4 x^3) (1 + (2/3) x^2 + O(x^4)).
    EXPECT_NEAR(stokesSecondHarmonicAmplitude(H, T, h, kG) / (3 * k * a * a / (4 * x * x * x)),
                1.0 + 2.0 * x * x / 3.0, 1e-6);
  }
  // The coth form of Dean & Dalrymple at intermediate depth.
  const double H = 0.2, T = 1.479, h = 0.82;
  const double k = wavenumber(T, h, kG), x = k * h;
  const double dd = k * H * H / 16.0 * std::cosh(x) * (2 + std::cosh(2 * x)) / std::pow(std::sinh(x), 3);
  EXPECT_NEAR(stokesSecondHarmonicAmplitude(H, T, h, kG) / dd, 1.0, 1e-13);
}

TEST(WaveTheory, MadsenCorrectionCarriesTheBoundHarmonicInShallowWater) {
  // In shallow water the piston's second-order displacement must supply the
  // bound harmonic's flux: u2 = c a2 / h uniform over the depth, so
  // X2 = u2 / (2 omega) = a2 / (2 k h). Madsen's X2 tends to it with a
  // relative error -(4/3)(kh)^2 + O((kh)^4) (the -2/m1 term and the
  // dispersion of the bound harmonic).
  for (double T : {20.0, 50.0, 200.0}) {
    const double H = 1e-3, h = 0.5;
    const double k = wavenumber(T, h, kG), x = k * h;
    const double expected = stokesSecondHarmonicAmplitude(H, T, h, kG) / (2 * x);
    const double ratio = madsenSecondOrderAmplitude(H, T, h, kG) / expected;
    EXPECT_NEAR(ratio, 1.0 - 4.0 * x * x / 3.0, 2.0 * x * x * x * x) << "T = " << T << " kh = " << x;
    // The spurious free harmonic of the uncorrected motion is as large as the
    // bound one there (they cancel at the paddle).
    EXPECT_NEAR(freeSecondHarmonicEstimate(H, T, h, kG) / stokesSecondHarmonicAmplitude(H, T, h, kG),
                1.0, 3.0 * x * x)
        << "T = " << T;
  }
  // The seed's waves (kh = 1.3 to 2.1, intermediate depth): printed for the
  // flume's choice. Madsen's long-wave theory gives there a small correction
  // of the opposite sign (about -2 % of S/2), and it neglects the evanescent
  // modes, which matter at kh > 1: the flume must measure the free
  // harmonic. Every case is inside Madsen's Ursell limit.
  const double depths[2] = {0.82, 1.02};
  const double periods[2][3] = {{1.285, 1.479, 1.698}, {1.272, 1.446, 1.638}};
  for (int tide = 0; tide < 2; ++tide) {
    const double h = depths[tide];
    for (double T : periods[tide]) {
      const double H = 0.2, L = wavelength(T, h, kG);
      const double S = pistonStroke(H, T, h, kG);
      const double X2 = madsenSecondOrderAmplitude(H, T, h, kG);
      const double a2 = stokesSecondHarmonicAmplitude(H, T, h, kG);
      const double af = freeSecondHarmonicEstimate(H, T, h, kG);
      const double U = ursellNumber(H, L, h);
      std::printf("h = %.2f T = %.3f: kh = %.3f H/L = %.3f S = %.4f m X2 = %+.5f m "
                  "(X2/(S/2) = %+.3f) a2/a = %.3f free/a = %+.3f Ursell %.2f (limit %.2f)\n",
                  h, T, 2 * M_PI / L * h, H / L, S, X2, X2 / (0.5 * S), a2 / (0.5 * H),
                  af / (0.5 * H), U, madsenUrsellLimit());
      EXPECT_LT(U, madsenUrsellLimit());
    }
  }
}

TEST(WaveTheory, RampAndPistonMotion) {
  const double D = 3.0;
  EXPECT_EQ(rampFactor(-1.0, D), 0.0);
  EXPECT_EQ(rampFactor(0.0, D), 0.0);
  EXPECT_NEAR(rampFactor(1.5, D), 0.5, 1e-15);
  EXPECT_EQ(rampFactor(3.0, D), 1.0);
  EXPECT_EQ(rampFactor(7.0, D), 1.0);
  EXPECT_EQ(rampRate(0.0, D), 0.0);
  EXPECT_EQ(rampRate(D, D), 0.0);
  EXPECT_EQ(rampFactor(0.1, 0.0), 1.0);  // no ramp: a step at t = 0
  double prev = 0.0;
  for (double t = 0.01; t < D; t += 0.01) {
    const double r = rampFactor(t, D);
    EXPECT_GT(r, prev);
    prev = r;
    const double fd = (rampFactor(t + 1e-6, D) - rampFactor(t - 1e-6, D)) / 2e-6;
    // (the ramp is C1, not C2: the difference errs by ~1e-7 next to t = D)
    EXPECT_NEAR(rampRate(t, D), fd, 1e-6);
  }

  const double H = 0.2, T = 1.479, h = 0.82;
  const auto m = pistonMotionFor(H, T, h, kG, true, 2.0);
  EXPECT_DOUBLE_EQ(m.ramp_time, 2.0 * T);
  EXPECT_DOUBLE_EQ(m.stroke, pistonStroke(H, T, h, kG));
  EXPECT_DOUBLE_EQ(m.second_order, madsenSecondOrderAmplitude(H, T, h, kG));
  EXPECT_EQ(pistonMotionFor(H, T, h, kG, false, 2.0).second_order, 0.0);
  // Velocity is the derivative of displacement, ramp included; bounded by
  // pistonMaxSpeed.
  double vmax = 0.0;
  for (double t = 0.0; t < 6 * T; t += 0.013) {
    const double fd = (pistonDisplacement(m, t + 1e-6) - pistonDisplacement(m, t - 1e-6)) / 2e-6;
    EXPECT_NEAR(pistonVelocity(m, t), fd, 1e-7) << "t = " << t;
    vmax = std::max(vmax, std::abs(pistonVelocity(m, t)));
  }
  EXPECT_LE(vmax, pistonMaxSpeed(m));
  // After the ramp: eq 24 with A0 = S/2 plus X2 sin(2 omega t).
  const double t = 2.7 * T, w = 2 * M_PI / T;
  EXPECT_NEAR(pistonDisplacement(m, t),
              0.5 * m.stroke * std::sin(w * t) + m.second_order * std::sin(2 * w * t), 1e-15);
}

TEST(WaveTheory, BadInputThrowsNamingTheArgument) {
  EXPECT_THROW(wavenumber(0.0, 1.0, kG), std::invalid_argument);
  EXPECT_THROW(wavenumber(1.0, -1.0, kG), std::invalid_argument);
  EXPECT_THROW(wavenumber(1.0, 1.0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(pistonStroke(0.0, 1.0, 1.0, kG), std::invalid_argument);
  EXPECT_THROW(rampFactor(1.0, -1.0), std::invalid_argument);
  try {
    wavelength(1.0, -2.0, kG);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos) << e.what();
  }
}
