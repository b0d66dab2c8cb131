// A body driven against the tank wall ("extreme cases"):
// data/body_hits_wall.ini throws a barge (0.12 x 0.06 m, 500 kg/m^3) through
// the air at vx = 1 m/s against the right wall of its tank (inner face
// x = 0.6 m), l0 = 0.02 m. The reference is what a wall is: the body must
// not pass its face, it must stop there and come back, and the contact
// must not give it energy. For each model (passive_solid; equation_of_motion
// with symplectic_euler and with cvode_bdf):
//  - the outline's corners never pass the face by more than 0.25 l0 (the
//    automatic contact stiffness gives at most v / omega = 1 m/s * 20 dt /
//    (2 pi sqrt 2) = 2.3 mm = 0.11 l0 undamped, two corners);
//  - every body particle stays more than 0.5 l0 from the innermost wall
//    particles (the contact keeps them l0 apart at zero penetration);
//  - the normal velocity reverses (vx > 0.9 m/s just before the contact,
//    < 0 just after) and the mechanical energy m |v|^2 / 2 + I omega^2 / 2
//    + m g y just after the contact does not exceed that just before;
//  - the run completes (0.4 s: the body falls into the water and floats).
// With body.barge.wall_contact = false the first two fail: the body enters
// the wall by ~0.7 l0 before the MPS pressure between its particles and the
// wall's throws it back (the last test shows it). About 1-2 s per run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "bodies/rigid_math.hpp"
#include "validation_support.hpp"

using namespace mps2d;

namespace {

constexpr double kFace = 0.6, kW = 0.12, kH = 0.06, kRhoB = 500.0, kG = 9.81, kL0 = 0.02;

struct Impact {
  double penetration = 0.0;        ///< deepest corner past the face [m]
  double particle_gap = 1e9;       ///< least x distance from a body particle to the innermost wall column [m]
  double vx_before = 0, vx_after = 0;
  double e_before = 0, e_after = 0;    ///< mechanical energy [J/m]
  double ke_before = 0, ke_after = 0;  ///< kinetic energy [J/m]
  bool touched = false, left = false;
};

double outlinePenetration(const RigidState& s) {
  double worst = -1e9;
  for (double sx : {-0.5, 0.5})
    for (double sy : {-0.5, 0.5})
      worst = std::max(worst, (s.centre + bodies::rotate(Vec2(sx * kW, sy * kH), s.angle)).x() - kFace);
  return worst;
}

double kinetic(const RigidState& s) {
  const double m = kRhoB * kW * kH, I = m * (kW * kW + kH * kH) / 12.0;
  return 0.5 * m * s.velocity.squaredNorm() + 0.5 * I * s.angular_velocity * s.angular_velocity;
}

double energy(const RigidState& s) { return kinetic(s) + kRhoB * kW * kH * kG * s.centre.y(); }

Impact run(const std::vector<std::string>& sets) {
  auto d = readScene(validation::dataPath("body_hits_wall.ini"), sets);
  auto b = buildScene(d);
  Simulation& sim = *b.sim;
  const FloatingBody& body = *sim.bodies().at(0);
  // The innermost column of the right wall: wall particles at x0 + (i + 1/2) l0, i >= nx.
  double wall_x = 1e9;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    if (sim.particles().kind[i] == Kind::Wall && sim.particles().pos[i].x() > kFace)
      wall_x = std::min(wall_x, sim.particles().pos[i].x());
  EXPECT_NEAR(wall_x, kFace + 0.5 * kL0, 1e-12);
  Impact f;
  RigidState prev = body.state();
  while (sim.time() < d.end_time - 1e-9) {
    sim.step(d.end_time);
    const RigidState s = body.state();
    const double pen = outlinePenetration(s);
    f.penetration = std::max(f.penetration, pen);
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == Kind::Body) f.particle_gap = std::min(f.particle_gap, wall_x - p.pos[i].x());
    if (!f.touched && pen > 0.0) {
      f.touched = true;
      f.vx_before = prev.velocity.x();
      f.e_before = energy(prev);
      f.ke_before = kinetic(prev);
    } else if (f.touched && !f.left && pen <= 0.0) {
      f.left = true;
      f.vx_after = s.velocity.x();
      f.e_after = energy(s);
      f.ke_after = kinetic(s);
    }
    prev = s;
  }
  return f;
}

void report(const std::string& what, const Impact& f) {
  std::cout << "[measured] " << what << ": max penetration " << f.penetration / kL0 << " l0, least body-wall particle gap "
            << f.particle_gap / kL0 << " l0, vx before " << f.vx_before << " m/s, after " << f.vx_after
            << " m/s, kinetic energy after / before " << f.ke_after / f.ke_before << ", mechanical energy change "
            << f.e_after - f.e_before << " J/m\n";
}

void expectStopsAtTheWall(const std::vector<std::string>& sets, const std::string& what) {
  const Impact f = run(sets);
  report(what, f);
  ASSERT_TRUE(f.touched) << "the body never reached the wall";
  ASSERT_TRUE(f.left) << "the body never came off the wall";
  EXPECT_LT(f.penetration, 0.25 * kL0);
  EXPECT_GT(f.particle_gap, 0.5 * kL0);
  EXPECT_GT(f.vx_before, 0.9);
  EXPECT_LT(f.vx_after, 0.0);
  EXPECT_LE(f.e_after, f.e_before);
}

TEST(WallContact, PassiveSolidStopsAtTheWall) { expectStopsAtTheWall({"body.barge.model=passive_solid"}, "passive_solid"); }

TEST(WallContact, EquationOfMotionSymplecticEulerStopsAtTheWall) {
  expectStopsAtTheWall({"body.barge.model=equation_of_motion", "body.barge.integrator.scheme=symplectic_euler"},
                       "equation_of_motion symplectic_euler");
}

TEST(WallContact, EquationOfMotionCvodeBdfStopsAtTheWall) {
  expectStopsAtTheWall({"body.barge.model=equation_of_motion", "body.barge.integrator.scheme=cvode_bdf"},
                       "equation_of_motion cvode_bdf");
}

// The test above can fail: without the contact the body enters the wall.
TEST(WallContact, WithoutContactTheBodyEntersTheWall) {
  for (const char* model : {"passive_solid", "equation_of_motion"}) {
    const Impact f = run({std::string("body.barge.model=") + model, "body.barge.wall_contact=false"});
    report(std::string(model) + " without contact", f);
    EXPECT_GT(f.penetration, 0.25 * kL0) << model;
    EXPECT_LT(f.particle_gap, 0.5 * kL0) << model;
  }
}

}  // namespace
