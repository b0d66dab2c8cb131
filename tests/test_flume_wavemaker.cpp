// The piston wavemaker (waves/piston_wavemaker.hpp): its particles follow the
// analytic piston motion of waves/wave_theory.hpp, the acceleration is the
// derivative of the velocity, maxSpeed bounds the speed, and the stroke
// made from a target height is the Biesel stroke.
#include <gtest/gtest.h>

#include <cmath>

#include "waves/piston_wavemaker.hpp"
#include "core/simulation.hpp"

using namespace mps2d;

namespace {

constexpr double kG = 9.81;

waves::PistonMotion tableOneLowTide(bool second_order) {
  // Seed Table 1, low tide, 4.0 s prototype: T = 1.285 s, h = 0.82 m, H = 0.2 m.
  return waves::pistonMotionFor(0.2, 1.285, 0.82, kG, second_order, 2.0);
}

}  // namespace

TEST(FlumeWavemaker, LaysABlockOfWallAndDummyParticles) {
  Particles p;
  const double l0 = 0.02;
  auto d = addPistonWavemaker(p, "paddle", {0.1, 0.0, 0.1, 1.2, 1}, tableOneLowTide(false), l0, 1000.0, 3);
  ASSERT_EQ(p.size(), 5u * 60u);
  EXPECT_EQ(d->indices().size(), p.size());
  std::size_t walls = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.group[i], 3);
    const double x = p.pos[i].x(), y = p.pos[i].y();
    const bool face = std::abs(x - 0.19) < 1e-12;  // the wetted face at +x only
    EXPECT_EQ(p.kind[i] == Kind::Wall, face) << "particle at (" << x << ", " << y << ")";
    walls += p.kind[i] == Kind::Wall;
    if (p.role[i] == Role::Dummy) {
      ASSERT_GE(p.boundary_of[i], 0);
      const auto w = static_cast<std::size_t>(p.boundary_of[i]);
      EXPECT_EQ(p.kind[w], Kind::Wall);
      EXPECT_EQ(p.pos[w].y(), y);  // the face particle of its own row: dry only above the water
      EXPECT_NEAR(std::remainder(y, l0), 0.0, 1e-12);  // rows at y + j l0: the bottom row on the bed line
      EXPECT_GT(p.pos[w].x(), x);
    }
  }
  EXPECT_EQ(walls, 60u);
  EXPECT_THROW(addPistonWavemaker(p, "empty", {0, 0, 0.001, 1.0, 1}, tableOneLowTide(false), l0, 1000.0, 4),
               std::invalid_argument);
}

TEST(FlumeWavemaker, ParticlesFollowTheAnalyticMotion) {
  for (bool second : {false, true}) {
    Particles p;
    const auto m = tableOneLowTide(second);
    auto d = addPistonWavemaker(p, "paddle", {0.2, 0.0, 0.08, 1.0, 1}, m, 0.02, 1000.0, 0);
    const std::vector<Vec2> ref(p.pos.begin(), p.pos.end());
    for (double t : {0.0, 0.3, 1.0, 2.57, 2.6, 3.9, 7.77}) {
      d->apply(p, t);
      const double X = waves::pistonDisplacement(m, t), V = waves::pistonVelocity(m, t);
      for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_NEAR(p.pos[i].x(), ref[i].x() + X, 1e-15) << "t = " << t;
        EXPECT_EQ(p.pos[i].y(), ref[i].y());
        EXPECT_EQ(p.vel[i].x(), V);
        EXPECT_EQ(p.vel[i].y(), 0.0);
        EXPECT_EQ(p.acc[i].x(), d->acceleration(t));
        EXPECT_EQ(p.acc[i].y(), 0.0);
      }
    }
  }
}

TEST(FlumeWavemaker, VelocityAndAccelerationAreTheDerivatives) {
  // Central differences of X and X' (error ~ eps^2 X''' / 6) inside the
  // ramp, across its end and in the steady motion.
  for (bool second : {false, true}) {
    const auto m = tableOneLowTide(second);
    const double eps = 1e-5;
    for (double t = 0.05; t < 6.0; t += 0.173) {
      const double dX = (waves::pistonDisplacement(m, t + eps) - waves::pistonDisplacement(m, t - eps)) / (2 * eps);
      const double dV = (waves::pistonVelocity(m, t + eps) - waves::pistonVelocity(m, t - eps)) / (2 * eps);
      EXPECT_NEAR(waves::pistonVelocity(m, t), dX, 1e-8) << "t = " << t;
      EXPECT_NEAR(pistonAcceleration(m, t), dV, 1e-6) << "t = " << t;
    }
    // The ramp starts from rest without an impulse: X = X' = X'' = 0 at t = 0,
    // and X'' is continuous there.
    EXPECT_EQ(pistonAcceleration(m, 0.0), 0.0);
    EXPECT_NEAR(pistonAcceleration(m, 1e-6), 0.0, 1e-4);
  }
}

TEST(FlumeWavemaker, MaxSpeedBoundsTheSpeedAndIsNearlyReached) {
  for (bool second : {false, true}) {
    Particles p;
    const auto m = tableOneLowTide(second);
    auto d = addPistonWavemaker(p, "paddle", {0.0, 0.0, 0.08, 0.2, 1}, m, 0.02, 1000.0, 0);
    double vmax = 0.0;
    for (double t = 0.0; t < 10.0; t += 1e-3) vmax = std::max(vmax, std::abs(d->velocity(t)));
    EXPECT_LE(vmax, d->maxSpeed());
    // The bound adds the ramp's rate and |X2| terms in phase; it must not be
    // so loose that the Courant step it gives is far too small.
    EXPECT_GT(vmax, 0.6 * d->maxSpeed()) << "vmax " << vmax << " bound " << d->maxSpeed();
  }
}

TEST(FlumeWavemaker, StrokeFromTargetHeightIsTheBieselStroke) {
  const auto m = tableOneLowTide(false);
  const double k = waves::wavenumber(1.285, 0.82, kG);
  EXPECT_NEAR(0.2 / m.stroke, waves::pistonHeightToStroke(k, 0.82), 1e-14);
  // After the ramp (2 periods) the piston swings by S/2 either way.
  double xmax = -1, xmin = 1;
  for (double t = 2.0 * 1.285; t < 5.0 * 1.285; t += 1e-4) {
    xmax = std::max(xmax, waves::pistonDisplacement(m, t));
    xmin = std::min(xmin, waves::pistonDisplacement(m, t));
  }
  EXPECT_NEAR(xmax, 0.5 * m.stroke, 1e-8);
  EXPECT_NEAR(xmin, -0.5 * m.stroke, 1e-8);
  // Seed Table 1, low tide, 4.0 s, by hand from L = 2.498 m: kh = 2.063,
  // H/S = 2 (cosh 4.125 - 1) / (sinh 4.125 + 4.125) = 1.709, S = 0.1170 m.
  EXPECT_NEAR(m.stroke, 0.1170, 0.0005);
}

TEST(FlumeWavemaker, SimulationMovesThePaddleToTheNewTime) {
  // The core applies the driver at t = 0 when it is added and at t + dt in
  // each step, before the predictor (Fig. 4, step 1).
  Particles p;
  const double l0 = 0.02;
  auto m = tableOneLowTide(false);
  m.ramp_time = 0.0;  // moving from the first step
  auto d = addPistonWavemaker(p, "paddle", {0.0, 0.0, 0.08, 0.2, 1}, m, l0, 1000.0, 0);
  const std::vector<Vec2> ref(p.pos.begin(), p.pos.end());
  const std::size_t n_paddle = p.size();
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) p.add(Kind::Fluid, Role::Fluid, Vec2(0.09 + i * l0, 0.01 + j * l0), Vec2::Zero(), 1000.0, -1);
  SimulationSettings s;
  s.l0 = l0;
  s.time.dt = 1e-3;
  Simulation sim(s, std::move(p));
  sim.addDriver(std::move(d));
  for (int k = 0; k < 3; ++k) sim.step();
  const double t = sim.time();
  for (std::size_t i = 0; i < n_paddle; ++i) {
    EXPECT_NEAR(sim.particles().pos[i].x(), ref[i].x() + waves::pistonDisplacement(m, t), 1e-15);
    EXPECT_EQ(sim.particles().vel[i].x(), waves::pistonVelocity(m, t));
  }
}
