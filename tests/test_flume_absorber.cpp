// The wave absorber's damping zone (waves/damping_zone.hpp): the profile of
// sigma(x), the exact per-step factor exp(-sigma dt) on free fluid in the
// zone and nothing else, the momentum it removes (the drag impulse), and in
// a small tank: a sloshing disturbance decays much faster with the zone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/scene.hpp"
#include "waves/damping_zone.hpp"
#include "waves/wave_theory.hpp"

using namespace mps2d;

TEST(FlumeAbsorber, SigmaRisesSmoothlyOverTheZone) {
  DampingZone z("a", {2.0, 4.0, 10.0, 2.0});
  EXPECT_EQ(z.sigma(1.0), 0.0);
  EXPECT_EQ(z.sigma(2.0), 0.0);
  EXPECT_NEAR(z.sigma(3.0), 10.0 * 0.25, 1e-14);
  EXPECT_NEAR(z.sigma(3.5), 10.0 * 0.5625, 1e-14);
  EXPECT_EQ(z.sigma(4.0), 10.0);
  EXPECT_EQ(z.sigma(9.0), 10.0);
  // Towards -x (an absorber at the left end): the mirror image.
  DampingZone l("b", {-2.0, -4.0, 10.0, 4.0});
  EXPECT_EQ(l.sigma(-1.0), 0.0);
  EXPECT_NEAR(l.sigma(-3.0), 10.0 * 0.0625, 1e-14);
  EXPECT_EQ(l.sigma(-5.0), 10.0);
  // Monotone and continuous (no step that would reflect).
  double prev = 0.0;
  for (double x = 1.9; x < 4.1; x += 1e-3) {
    EXPECT_GE(z.sigma(x), prev);
    EXPECT_LT(z.sigma(x) - prev, 0.011);
    prev = z.sigma(x);
  }
}

TEST(FlumeAbsorber, BadSettingsAreRejected) {
  EXPECT_THROW(DampingZone("a", {1.0, 1.0, 10.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(DampingZone("a", {0.0, 1.0, -1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(DampingZone("a", {0.0, 1.0, 10.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(DampingZone("a", {0.0, NAN, 10.0, 2.0}), std::invalid_argument);
}

TEST(FlumeAbsorber, DampsFreeFluidInTheZoneOnlyAndRemovesTheDragImpulse) {
  Particles p;
  const double l0 = 0.02, rho = 1000.0;
  // A wall and a dummy in the zone, then fluid on both sides of x_start.
  p.add(Kind::Wall, Role::Boundary, Vec2(3.5, 0.0), Vec2(0.3, 0.1), rho, 0);
  p.add(Kind::Dummy, Role::Dummy, Vec2(3.5, -0.02), Vec2(0.3, 0.1), rho, 0);
  p.add(Kind::Body, Role::Fluid, Vec2(3.6, 0.5), Vec2(0.2, -0.1), 500.0, 1);  // a passive solid's particle
  for (int i = 0; i < 200; ++i) {
    const double x = 1.0 + 0.0173 * i;
    p.add(Kind::Fluid, Role::Fluid, Vec2(x, 0.3), Vec2(std::sin(7.0 * i), std::cos(3.0 * i)), rho, -1);
  }
  const Particles before = p;
  DampingZone z("a", {2.0, 4.0, 10.0, 2.0});
  const double dt = 1e-3;
  z.apply(p, 1.0, dt);
  Vec2 dmom = Vec2::Zero(), impulse = Vec2::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.pos[i], before.pos[i]);  // positions are not touched
    if (p.kind[i] != Kind::Fluid || before.pos[i].x() <= 2.0) {
      EXPECT_EQ(p.vel[i], before.vel[i]) << "particle " << i << " outside the zone or not fluid";
      continue;
    }
    const double f = std::exp(-z.sigma(p.pos[i].x()) * dt);
    EXPECT_LT(f, 1.0);
    EXPECT_NEAR(p.vel[i].x(), f * before.vel[i].x(), 1e-16);
    EXPECT_NEAR(p.vel[i].y(), f * before.vel[i].y(), 1e-16);
    const double m = rho * l0 * l0;
    dmom += m * (p.vel[i] - before.vel[i]);
    // Drag impulse over the step of du/dt = -sigma u: m u0 (e^{-sigma dt} - 1).
    impulse += m * before.vel[i] * (f - 1.0);
  }
  EXPECT_NEAR((dmom - impulse).norm(), 0.0, 1e-15);
  EXPECT_GT(dmom.norm(), 0.0);
  // However long the step, the factor stays in (0, 1]: no reversal.
  Particles q = before;
  z.apply(q, 1.0, 100.0);
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_GE(q.vel[i].x() * before.vel[i].x(), 0.0);
    EXPECT_LE(q.vel[i].norm(), before.vel[i].norm());
  }
}

namespace {

/// Linear (Airy) wavelength of period T in depth h, solved here on its own
/// from the dispersion relation omega^2 = g k tanh(k h) by bisection on k
/// (g k tanh(k h) grows with k): an independent computation, not the
/// library's waves::wavenumber.
double dispersionWavelength(double T, double h, double g) {
  const double omega = 2.0 * M_PI / T;
  auto lhs = [&](double k) { return g * k * std::tanh(k * h); };
  // tanh(x) <= 1 and tanh(x) <= x put k above both the deep-water root
  // omega^2/g and the shallow-water one omega/sqrt(g h); double from there
  // until the left side passes omega^2.
  double lo = std::max(omega * omega / g, omega / std::sqrt(g * h)), hi = 2.0 * lo;
  while (lhs(hi) < omega * omega) lo = hi, hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double k = 0.5 * (lo + hi);
    (lhs(k) < omega * omega ? lo : hi) = k;
  }
  return 2.0 * M_PI / (0.5 * (lo + hi));
}

}  // namespace

// The default absorber is one linear wavelength of the design wave
// (waves/damping_zone.hpp: the usual minimum for a damping zone).
TEST(FlumeAbsorber, DefaultLengthIsOneWavelength) {
  const double g = 9.81;
  // Seed Table 1 (the flume's published wave): T = 1.285 s at h = 0.82 m has
  // L = 2.498 m, given to 4 figures; 0.5 % allows their rounding and g.
  EXPECT_NEAR(defaultAbsorberLength(1.285, 0.82, g), 2.498, 0.005 * 2.498);
  // From deep to shallow water, against the dispersion relation solved
  // here: both solve the same equation to round-off, so 1e-9 relative
  // leaves only the two iterations' stopping points; a wrong relation
  // (the deep- or shallow-water formula, g or h off) is off by 0.1 % or more.
  struct Case {
    double T, h;
  };
  for (const Case c : {Case{1.285, 0.82}, Case{1.6, 1.02}, Case{0.5, 1.0}, Case{10.0, 10.0}, Case{20.0, 2.0},
                       Case{2.0, 0.3}, Case{0.8, 0.05}}) {
    const double L = defaultAbsorberLength(c.T, c.h, g), ref = dispersionWavelength(c.T, c.h, g);
    std::printf("T = %g s, h = %g m: default length %.9g m, dispersion relation %.9g m\n", c.T, c.h, L, ref);
    EXPECT_NEAR(L / ref, 1.0, 1e-9) << "T = " << c.T << " s, h = " << c.h << " m";
  }
  // The two limits of the relation in closed form. Deep water (T = 0.5 s,
  // h = 1 m: k h = 16, tanh = 1 - 3e-14): L = g T^2 / (2 pi).
  EXPECT_NEAR(defaultAbsorberLength(0.5, 1.0, g) / (g * 0.25 / (2.0 * M_PI)), 1.0, 1e-12);
  // Shallow water (T = 20 s, h = 2 m: k h = 0.14): L = T sqrt(g h) (1 - (k h)^2/6 + O((k h)^4)),
  // 0.34 % short of the long-wave length; the series to that order within 1e-3.
  const double Ls = defaultAbsorberLength(20.0, 2.0, g), kh = 2.0 * M_PI * 2.0 / Ls;
  EXPECT_NEAR(Ls / (20.0 * std::sqrt(g * 2.0)), 1.0 - kh * kh / 6.0, 1e-3);
  EXPECT_LT(Ls, 20.0 * std::sqrt(g * 2.0));
}

namespace {

// A sloshing tank, 0.6 m x 0.3 m, l0 = 0.02 m: the left half 0.16 m deep, the
// right half 0.10 m, released at rest (a bore runs right and sloshes).
std::string sloshScene() {
  return "[domain]\nl0 = 0.02\n[fluid]\nviscosity = 0\n[time]\nend_time = 1.2\ndt = 2e-3\n"
         "[tank.main]\nwidth = 0.6\nheight = 0.3\n"
         "[water.a]\nx = 0\ny = 0\nwidth = 0.3\nheight = 0.16\n"
         "[water.b]\nx = 0.3\ny = 0\nwidth = 0.3\nheight = 0.1\n";
}

// Mean fluid kinetic energy [J/m] over t in [0.8, 1.2] s, with or without a
// zone over the right two thirds, through the core's post-correction hook.
double lateKineticEnergy(const DampingZone* zone) {
  auto d = parseScene(sloshScene(), "slosh.ini");
  auto b = buildScene(d);
  Simulation& sim = *b.sim;
  if (zone) sim.addForcing(std::make_unique<DampingZone>(*zone));
  double sum = 0.0;
  int n = 0;
  while (sim.time() < d.end_time - 1e-9) {
    const auto r = sim.step(d.end_time);
    if (r.time >= 0.8) {
      sum += fluidEnergies(sim.particles(), 0.02, sim.settings().gravity).kinetic;
      ++n;
    }
  }
  return sum / n;
}

}  // namespace

TEST(FlumeAbsorber, SloshingDecaysInATankWithTheZone) {
  const DampingZone zone("right", {0.2, 0.6, 20.0, 2.0});
  const double free_ke = lateKineticEnergy(nullptr), damped_ke = lateKineticEnergy(&zone);
  std::printf("late kinetic energy: without zone %.4g J/m, with zone %.4g J/m (ratio %.3g)\n", free_ke, damped_ke,
              damped_ke / free_ke);
  // The potential energy released by levelling is rho g (0.06 m)^2 0.3 m / 8 ~ 1.3 J/m.
  EXPECT_GT(free_ke, 0.02);
  EXPECT_LT(damped_ke, 0.25 * free_ke);
}
