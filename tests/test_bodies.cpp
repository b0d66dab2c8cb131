// Unit tests of the floating-body models (bodies/), without a fluid solve:
// the rigid projection of the passively moving solid (eqs 18-23) and its
// signs, rigid placement, mass and inertia, the hull pressure integral of
// the equation of motion (eqs 16-17) in a hydrostatic field set by hand,
// restraints and constraints against closed-form periods, and the
// registry: every listed model builds from a scene and steps, a model
// registered from outside joins them, and its error messages. Tolerances are stated next to each check with
// the reason; measured values are printed as "[measured] ...".
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/scene.hpp"
#include "bodies/body_options.hpp"
#include "bodies/body_series.hpp"
#include "bodies/equation_of_motion.hpp"
#include "bodies/hull_pressure.hpp"
#include "bodies/passive_solid.hpp"
#include "bodies/registry.hpp"
#include "bodies/rigid_body.hpp"
#include "bodies/rigid_math.hpp"
#include "bodies/rigid_projection.hpp"
#include "bodies/wall_contact.hpp"
#include "core/operators.hpp"
#include "core/simulation.hpp"
#include "integrators/registry.hpp"

namespace mb = mps2d::bodies;
namespace po = boost::program_options;
using mps2d::Vec2;

namespace {

constexpr double kL0 = 0.01;
constexpr double kRho = 1000.0;  // water
constexpr double kG = 9.81;
constexpr double kPi = 3.14159265358979323846;
const char* const kFile = "test.ini";

void report(const std::string& what, double value) { std::cout << "[measured] " << what << " = " << value << "\n"; }

/// The barge of seed section 3.1 as a [body.b] section, plus `extra` lines.
std::string barge(const std::string& model, const std::string& extra = "") {
  return "[body.b]\nmodel = " + model + "\nx = 0.35\ny = 0.30\nwidth = 0.3\nheight = 0.1\ndensity = 500\n" + extra;
}

/// Declares, parses and validates a [body.b] section the way app/scene.cpp
/// does (declare for the model, strict parse, validate).
po::variables_map parseBody(const std::string& text) {
  const std::string key = "model = ";
  const auto at = text.find(key);
  const std::string model = text.substr(at + key.size(), text.find('\n', at) - at - key.size());
  po::options_description d;
  const mps2d::OptionSource src{kFile};
  mb::declareBodyOptions(d, "body.b", model, src);
  po::variables_map vm;
  std::istringstream in(text);
  po::store(po::parse_config_file(in, d, false), vm);
  po::notify(vm);
  mb::validateBodyOptions(vm, src, "body.b", kL0);
  return vm;
}

/// A body built by the registry on its own particle set (no fluid).
struct Built {
  mps2d::Particles p;
  po::variables_map vm;
  std::unique_ptr<mps2d::FloatingBody> body;
};

std::unique_ptr<Built> build(const std::string& text, const std::vector<mb::ContactSolid>& solids = {},
                             double dt = 0.0) {
  auto b = std::make_unique<Built>();
  b->vm = parseBody(text);
  const mps2d::OptionSource src{kFile};
  mb::BodyBuildContext ctx{b->p, b->vm, src, kL0, 2.1, kRho, 7, solids, dt};
  b->body = mb::buildBody("b", "body.b", ctx);
  return b;
}

/// What the fluid step does to a passive solid's particles when the
/// pressure is zero: predictor u += g dt, r += dt u (eq 8), no correction.
void freeFluidStep(mps2d::Particles& p, const Vec2& g, double dt) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.role[i] != mps2d::Role::Fluid) continue;
    p.vel[i] += dt * g;
    p.pos[i] += dt * p.vel[i];
  }
}

/// One step of a body with no fluid around it: begin, (passive: the free
/// fluid step), end. Pressures stay as they are (zero unless set).
void stepBody(Built& b, const Vec2& g, double t, double dt) {
  static const mps2d::NeighborList nb;
  static const mps2d::KernelConstants kc;
  b.body->beginStep(t);
  freeFluidStep(b.p, g, dt);
  mps2d::BodyStepContext ctx{b.p, nb, kc, g, t + dt, dt};
  b.body->endStep(ctx);
}

std::vector<std::size_t> allIndices(const mps2d::Particles& p) {
  std::vector<std::size_t> idx(p.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  return idx;
}

/// Mean period from the upward zero crossings of f (linear interpolation).
double periodFromCrossings(const std::vector<double>& t, const std::vector<double>& f, int* count = nullptr) {
  std::vector<double> up;
  for (std::size_t k = 1; k < f.size(); ++k)
    if (f[k - 1] < 0.0 && f[k] >= 0.0) up.push_back(t[k - 1] + (t[k] - t[k - 1]) * (-f[k - 1]) / (f[k] - f[k - 1]));
  if (count) *count = static_cast<int>(up.size());
  if (up.size() < 2) return NAN;
  return (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

// ------------------------------------------------ rigid projection, eqs 18-23

struct RigidCase {
  Vec2 T;
  double omega;
};
const RigidCase kRigidCases[] = {
    {{0.0, 0.0}, 0.0}, {{0.1, -0.2}, 0.0}, {{0.0, 0.0}, 1.5}, {{0.3, 0.1}, -2.0}, {{-1.0, 2.0}, 0.7}, {{0.02, 0.0}, -0.05},
};

// A particle right of the centre moving up is a counter-clockwise (positive)
// rotation: the sign of eq 19 with R = -omega k (rigid_projection.hpp).
TEST(RigidProjection, SignOfEq19) {
  mps2d::Particles p;
  p.add(mps2d::Kind::Body, mps2d::Role::Fluid, Vec2(1, 0), Vec2(0, 1), 1, 0);
  p.add(mps2d::Kind::Body, mps2d::Role::Fluid, Vec2(-1, 0), Vec2(0, -1), 1, 0);
  const auto fit = mb::fitRigidMotion(p, {0, 1});
  EXPECT_DOUBLE_EQ(fit.omega, 1.0);
  // Eq 23 rebuilds the same field: u = T + omega k x q.
  EXPECT_DOUBLE_EQ(mb::rotationVelocity(fit.omega, Vec2(1, 0)).y(), 1.0);
}

// A rigid field with any T and omega comes back unchanged from eqs 18-22,
// and eq 23 rebuilds it particle by particle. Round-off only: 1e-12.
TEST(RigidProjection, RoundTripOfRigidField) {
  mb::RectangleSpec s;
  s.centre = Vec2(0.35, 0.3);
  s.width = 0.3;
  s.height = 0.1;
  s.angle = 0.3;
  s.density = 500;
  mb::RigidBody body(s, kL0);
  for (const auto& c : kRigidCases) {
    mps2d::Particles p;
    mps2d::RigidState st = body.state();
    st.velocity = c.T;
    st.angular_velocity = c.omega;
    for (std::size_t k = 0; k < body.referenceShape().size(); ++k) {
      const Vec2 x = body.positionOf(k, st);
      p.add(mps2d::Kind::Body, mps2d::Role::Fluid, x, mb::RigidBody::velocityAt(st, x), 500, 0);
    }
    const auto fit = mb::fitRigidMotion(p, allIndices(p));
    EXPECT_NEAR((fit.centre - s.centre).norm(), 0.0, 1e-12);
    EXPECT_NEAR((fit.velocity - c.T).norm(), 0.0, 1e-12);
    EXPECT_NEAR(fit.omega, c.omega, 1e-12);
    EXPECT_NEAR(fit.spin / body.latticeSumQ2(), c.omega, 1e-12);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2 u23 = fit.velocity + mb::rotationVelocity(fit.omega, p.pos[i] - fit.centre);  // eq 23
      EXPECT_NEAR((u23 - p.vel[i]).norm(), 0.0, 1e-12);
    }
  }
}

// Rotation about a hinge h: omega = sum (r - h) x u / sum |r - h|^2.
TEST(RigidProjection, RoundTripAboutHinge) {
  const Vec2 h(0.35, 0.05);
  for (const double omega : {1.5, -0.4, 0.0}) {
    mps2d::Particles p;
    double den = 0;
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 30; ++i) {
        const Vec2 x(0.2 + (i + 0.5) * kL0, 0.25 + (j + 0.5) * kL0);
        p.add(mps2d::Kind::Body, mps2d::Role::Fluid, x, mb::rotationVelocity(omega, x - h), 500, 0);
        den += (x - h).squaredNorm();
      }
    EXPECT_NEAR(mb::spinAbout(p, allIndices(p), h) / den, omega, 1e-12);
  }
}

// The passive model's whole end of step: particles moved by r += dt u with a
// rigid u (what the fluid step does with no pressure and no gravity) come
// out with the same T and omega, the centre advanced by dt T, the angle by
// dt omega, and the rigid field of eq 23 on every particle. The straight-
// line move leaves the spin sum unchanged, so this is exact (1e-12) with I
// of eq 21 on the rigid shape (see rigid_projection.hpp).
TEST(PassiveSolid, EndStepKeepsRigidMotion) {
  const double dt = 1e-3;
  for (const auto& c : kRigidCases) {
    std::ostringstream extra;
    extra.precision(17);
    extra << "angle = 12\nvx = " << c.T.x() << "\nvy = " << c.T.y() << "\nomega = " << c.omega << "\n";
    auto b = build(barge("passive_solid", extra.str()));
    const mps2d::RigidState s0 = b->body->state();
    stepBody(*b, Vec2::Zero(), 0.0, dt);
    const auto& s1 = b->body->state();
    EXPECT_NEAR((s1.velocity - c.T).norm(), 0.0, 1e-12);
    EXPECT_NEAR(s1.angular_velocity, c.omega, 1e-12);
    EXPECT_NEAR((s1.centre - (s0.centre + dt * c.T)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(s1.angle, s0.angle + dt * c.omega, 1e-14);
    for (std::size_t i = 0; i < b->p.size(); ++i)
      EXPECT_NEAR((b->p.vel[i] - mb::RigidBody::velocityAt(s1, b->p.pos[i])).norm(), 0.0, 1e-12);
    // No fluid, no gravity: the hydrodynamic estimate m dT/dt - m g is zero.
    const auto& ps = dynamic_cast<const mb::PassiveSolidBody&>(*b->body);
    EXPECT_NEAR(ps.hydrodynamicLoad().force.norm(), 0.0, 1e-9);
    EXPECT_NEAR(ps.hydrodynamicLoad().moment, 0.0, 1e-9);
  }
}

// The energy the projection throws away (PassiveSolidBody::projectionLoss,
// per second of the step): none for a rigid field; for a rigid field plus a
// pure strain a (x', -y') about the centre (no mean, no spin on the
// symmetric lattice), exactly the strain's energy, (m/N) a^2 sum |q|^2 / 2,
// over dt (the cross terms sum to zero).
TEST(PassiveSolid, ProjectionLossIsTheDeformationsEnergy) {
  const double dt = 1e-3, a = 0.8;
  for (const double strain : {0.0, a}) {
    auto b = build(barge("passive_solid", "vx = 0.1\nvy = -0.05\nomega = 0.5\n"));
    const auto& ps = dynamic_cast<const mb::PassiveSolidBody&>(*b->body);
    const Vec2 c = ps.state().centre;
    for (std::size_t i = 0; i < b->p.size(); ++i) {
      const Vec2 q = b->p.pos[i] - c;
      b->p.vel[i] += strain * Vec2(q.x(), -q.y());
    }
    stepBody(*b, Vec2::Zero(), 0.0, dt);
    const double m = ps.body().mass(), n = static_cast<double>(ps.body().particles().size());
    const double expected = 0.5 * (m / n) * strain * strain * ps.body().latticeSumQ2() / dt;  // [W/m]
    EXPECT_NEAR(ps.projectionLoss(), expected, 1e-10 + 1e-9 * expected) << "strain " << strain;
    if (strain > 0.0) {
      EXPECT_GT(expected, 1.0);
    }
    EXPECT_NEAR(ps.state().angular_velocity, 0.5, 1e-12);  // the strain has no spin
  }
}

// Hinged passive solid: the rotation about the hinge is kept, the centre
// stays on its circle and moves with omega k x (c - h).
TEST(PassiveSolid, EndStepAboutHinge) {
  const double dt = 1e-3;
  auto b = build(barge("passive_solid", "hinge_x = 0.35\nhinge_y = 0.05\nomega = 0.8\n"));
  const Vec2 h(0.35, 0.05);
  for (int n = 0; n < 100; ++n) stepBody(*b, Vec2::Zero(), n * dt, dt);
  const auto& s = b->body->state();
  EXPECT_NEAR(s.angular_velocity, 0.8, 1e-12);
  EXPECT_NEAR(s.angle, 100 * dt * 0.8, 1e-12);
  EXPECT_NEAR((s.centre - h).norm(), 0.25, 1e-12);
  EXPECT_NEAR((s.velocity - mb::rotationVelocity(0.8, s.centre - h)).norm(), 0.0, 1e-12);
}

// ------------------------------------------------------- rigid body geometry

// 20000 steps of rotation at 3 rad/s (about 10 turns) with translation: the
// particles are rebuilt from the reference shape each step, so every
// distance keeps its reference value to round-off, and the spin is not
// damped (I of eq 21 on the rigid shape). Eq 21 on the deformed particles
// would lose (omega dt)^2 a step, 1 - exp(-0.18) = 16 % here; the bound on
// omega, 1e-9, leaves room for the round-off of 20000 updates only.
TEST(RigidBody, ShapeKeptAfterManyRotations) {
  const double dt = 1e-3, omega = 3.0;
  const int n = 20000;
  auto b = build(barge("passive_solid", "vx = 0.05\nomega = 3\n"));
  for (int k = 0; k < n; ++k) stepBody(*b, Vec2::Zero(), k * dt, dt);
  const auto& ps = dynamic_cast<const mb::PassiveSolidBody&>(*b->body);
  const auto& q = ps.body().referenceShape();
  const auto& idx = ps.body().particles();
  double worst = 0;
  for (std::size_t k = 0; k < q.size(); ++k)
    for (std::size_t j = k + 1; j < q.size(); j += 7)
      worst = std::max(worst, std::abs((b->p.pos[idx[k]] - b->p.pos[idx[j]]).norm() - (q[k] - q[j]).norm()));
  report("largest change of a particle distance after 20000 rotation steps [m]", worst);
  EXPECT_LT(worst, 1e-12);
  const auto& s = b->body->state();
  report("spin after 20000 rotation steps / initial", s.angular_velocity / omega);
  EXPECT_NEAR(s.angular_velocity, omega, 1e-9);
  EXPECT_NEAR(s.angle, n * dt * omega, 1e-7);
  EXPECT_NEAR(s.centre.x(), 0.35 + n * dt * 0.05, 1e-10);
  for (std::size_t k = 0; k < q.size(); ++k)
    EXPECT_NEAR((b->p.pos[idx[k]] - (s.centre + mb::rotate(q[k], s.angle))).norm(), 0.0, 1e-12);
}

// The rigid acceleration written for the core's wall condition: free fall
// (every particle at g, reached through the low-pass filter of time
// constant tau: f = dt/(tau + dt) of it after one step, 1 - (1 - f)^n after
// n) and steady rotation (centripetal -omega^2 q, exact: omega is constant).
TEST(RigidBody, PlaceWritesRigidAcceleration) {
  auto fall = build(barge("equation_of_motion"));
  const double dt = 1e-3, f = dt / (mb::RigidBody::kAccelerationFilter + dt);
  stepBody(*fall, Vec2(0, -kG), 0.0, dt);
  for (std::size_t i = 0; i < fall->p.size(); ++i) EXPECT_NEAR((fall->p.acc[i] - Vec2(0, -f * kG)).norm(), 0.0, 1e-9);
  for (int k = 1; k < 200; ++k) stepBody(*fall, Vec2(0, -kG), k * dt, dt);
  const double left = std::pow(1.0 - f, 200);
  for (std::size_t i = 0; i < fall->p.size(); ++i)
    EXPECT_NEAR((fall->p.acc[i] - Vec2(0, -(1.0 - left) * kG)).norm(), 0.0, 1e-9);
  auto spin = build(barge("passive_solid", "omega = 2\n"));
  stepBody(*spin, Vec2::Zero(), 0.0, 1e-3);
  const Vec2 c = spin->body->state().centre;
  for (std::size_t i = 0; i < spin->p.size(); ++i)
    EXPECT_NEAR((spin->p.acc[i] + 4.0 * (spin->p.pos[i] - c)).norm(), 0.0, 1e-9);
}

// The low-pass on the rigid acceleration (RigidBody::place) lags a heave
// v = A sin(w t) of the barge's natural period, T = 0.7 s, by
// phaseLagDegrees: measured by least squares of the written a_y on
// cos(w t) and sin(w t) over the last two of ten periods (transient
// exp(-t/tau) long gone; 700 steps a period, so the two are orthogonal);
// tolerance 0.01 deg (the fit is exact up to round-off; a wrong factor in
// the filter moves the lag by degrees). The default time constant must lag
// by less than 6 deg at T = 0.7 s: the earlier 0.02 s lagged 10.4 deg.
TEST(RigidBody, AccelerationFilterPhaseLag) {
  const double T = 0.7, w = 2 * kPi / T, dt = 1e-3, A = 0.01;
  for (const double tau : {0.0, 0.005, 0.01, 0.02}) {
    mb::RectangleSpec spec;
    spec.centre = Vec2(0.35, 0.3);
    spec.width = 0.3;
    spec.height = 0.1;
    spec.density = 500;
    mb::RigidBody rb(spec, kL0);
    rb.setAccelerationFilter(tau);
    mps2d::Particles p;
    std::vector<std::size_t> idx;
    for (std::size_t k = 0; k < rb.referenceShape().size(); ++k)
      idx.push_back(p.add(mps2d::Kind::Body, mps2d::Role::Dummy, rb.positionOf(k, rb.state()), Vec2::Zero(), kRho, 0));
    rb.setParticles(idx);
    const int per = 700, n = 10 * per;
    double cc = 0, cs = 0;
    for (int s = 1; s <= n; ++s) {
      rb.newStep();
      const double t = s * dt;
      rb.state().velocity = Vec2(0, A * std::sin(w * t));
      rb.place(p, dt);
      if (s > n - 2 * per) {
        cc += p.acc[idx[0]].y() * std::cos(w * t);
        cs += p.acc[idx[0]].y() * std::sin(w * t);
      }
    }
    const double lag = std::atan2(cs, cc) * 180 / kPi;
    report("acceleration filter tau = " + std::to_string(tau) + " s: phase lag at T = 0.7 s [deg]", lag);
    EXPECT_NEAR(lag, mb::RigidBody::phaseLagDegrees(tau, T, dt), 0.01) << "tau = " << tau;
  }
  EXPECT_LT(mb::RigidBody::phaseLagDegrees(mb::RigidBody::kAccelerationFilter, 0.7, 1e-3), 6.0);
  EXPECT_THROW(mb::RigidBody(mb::RectangleSpec{Vec2(0, 0), 0.1, 0.1, 0, 500}, kL0).setAccelerationFilter(-1),
               std::invalid_argument);
}

// Mass and moment of inertia measured on the body as the registry builds it
// (its particles in the scene, at their world positions), against the
// analytic rectangle: m = rho_b W H and I_zz = m (W^2 + H^2)/12 about the
// centroid. The particle set is a lattice of (W/l0) x (H/l0) points at
// (i + 1/2) l0 - W/2, so its second moment is short of the continuum's by
// l0^2/12 per direction: sum_{i<n} ((i + 1/2) l0 - W/2)^2 = n (n^2 - 1) l0^2/12,
// i.e. I_particles = m (W^2 + H^2 - 2 l0^2)/12 exactly. The passive solid
// uses the particle sum (latticeInertia, eq 21), the equation of motion the
// continuum value (inertia); both are checked against what the particles say.
// Two bodies (the seed's barge, and a 0.2 m x 0.06 m one of density 700
// heeled 30 deg: placement must not change the moments). Tolerance: 1e-12
// relative (sums of 300 terms).
TEST(RigidBody, MassAndInertiaFromTheBuiltParticles) {
  struct Case {
    std::string model;
    double W, H, rho_b, angle_deg;
  };
  const Case cases[] = {{"passive_solid", 0.3, 0.1, 500, 0},
                        {"equation_of_motion", 0.3, 0.1, 500, 0},
                        {"passive_solid", 0.2, 0.06, 700, 30},
                        {"equation_of_motion", 0.2, 0.06, 700, 30}};
  for (const auto& c : cases) {
    std::ostringstream text;
    text << "[body.b]\nmodel = " << c.model << "\nx = 0.35\ny = 0.30\nwidth = " << c.W << "\nheight = " << c.H
         << "\ndensity = " << c.rho_b << "\nangle = " << c.angle_deg << "\n";
    auto b = build(text.str());
    const mb::RigidBody* rb = nullptr;
    if (auto ps = dynamic_cast<const mb::PassiveSolidBody*>(b->body.get())) rb = &ps->body();
    if (auto eo = dynamic_cast<const mb::EquationOfMotionBody*>(b->body.get())) rb = &eo->body();
    ASSERT_NE(rb, nullptr) << c.model;
    const std::string tag = c.model + " " + std::to_string(c.W) + " x " + std::to_string(c.H);
    // Each particle stands for an l0 x l0 cell of the body's material (the
    // equation-of-motion particles carry the fluid's density for the
    // pressure equation; the body's density is the spec's).
    const double mp = c.rho_b * kL0 * kL0;
    const auto& idx = rb->particles();
    ASSERT_EQ(static_cast<double>(idx.size()), std::round(c.W * c.H / (kL0 * kL0))) << tag;
    double m_particles = 0.0;
    Vec2 first = Vec2::Zero();
    for (auto i : idx) {
      m_particles += mp;
      first += mp * b->p.pos[i];
    }
    const Vec2 centroid = first / m_particles;
    double I_particles = 0.0;
    for (auto i : idx) I_particles += mp * (b->p.pos[i] - centroid).squaredNorm();
    const double m = c.rho_b * c.W * c.H;
    const double I = m * (c.W * c.W + c.H * c.H) / 12.0;
    const double I_lattice = m * (c.W * c.W + c.H * c.H - 2.0 * kL0 * kL0) / 12.0;
    report(tag + ": I_particles / I_continuum", I_particles / I);
    EXPECT_NEAR((centroid - Vec2(0.35, 0.30)).norm(), 0.0, 1e-12) << tag;
    EXPECT_NEAR(m_particles, m, 1e-12 * m) << tag;
    EXPECT_NEAR(rb->mass(), m_particles, 1e-12 * m) << tag;
    EXPECT_NEAR(I_particles, I_lattice, 1e-12 * I) << tag;
    EXPECT_NEAR(rb->latticeInertia(), I_particles, 1e-12 * I) << tag;
    EXPECT_NEAR(rb->inertia(), I, 1e-12 * I) << tag;
    // The body frame's state is the geometric centroid of the particles.
    EXPECT_NEAR((rb->state().centre - centroid).norm(), 0.0, 1e-12) << tag;
  }
}

// Particles on the scene lattice x0 + (i + 1/2) l0, roles per model.
TEST(Registry, ParticleRolesAndPlacement) {
  auto ps = build(barge("passive_solid"));
  ASSERT_EQ(ps->p.size(), 300u);
  for (std::size_t i = 0; i < ps->p.size(); ++i) {
    EXPECT_EQ(ps->p.kind[i], mps2d::Kind::Body);
    EXPECT_EQ(ps->p.role[i], mps2d::Role::Fluid);
    EXPECT_EQ(ps->p.density[i], 500.0);
    EXPECT_EQ(ps->p.group[i], 7);
    for (const double c : {ps->p.pos[i].x(), ps->p.pos[i].y()}) {
      const double k = c / kL0 - 0.5;
      EXPECT_NEAR(k, std::round(k), 1e-9);
    }
  }
  auto eom = build(barge("equation_of_motion"));
  ASSERT_EQ(eom->p.size(), 300u);
  std::size_t boundary = 0, dummy = 0;
  for (std::size_t i = 0; i < eom->p.size(); ++i) {
    EXPECT_EQ(eom->p.kind[i], mps2d::Kind::Body);
    EXPECT_EQ(eom->p.density[i], kRho);
    boundary += eom->p.role[i] == mps2d::Role::Boundary;
    dummy += eom->p.role[i] == mps2d::Role::Dummy;
  }
  EXPECT_EQ(boundary, 2u * (30 + 10) - 4);  // the outer ring
  EXPECT_EQ(dummy, 300u - boundary);
  // Series: columns and values agree in number.
  for (Built* b : {ps.get(), eom.get()}) {
    std::vector<double> row;
    b->body->appendSeries(row);
    EXPECT_EQ(row.size(), b->body->seriesColumns().size());
    EXPECT_EQ(b->body->seriesColumns().size(), b == ps.get() ? 10u : 9u);  // the passive solid's projection_loss
  }
  auto moored = build(barge("equation_of_motion", "springs = 0.35 0 0 0 100 0.25\n"));
  std::vector<double> row;
  moored->body->appendSeries(row);
  EXPECT_EQ(row.size(), 12u);
  EXPECT_EQ(moored->body->seriesColumns().back(), "Rz");
}

// Every dummy of an equation-of-motion hull stands behind its nearest ring
// particle (Particles::boundary_of), so the core's dry rule applies to it as
// to a tank's dummies: with the ring particles above y = 0.30 on the free
// surface (as eq 13 marks them above the water line), every dummy paired
// with one of them carries P = 0, every other dummy the wall-condition
// extrapolation. Checks: ring particles and the passive solid's particles
// pair with nothing; a dummy of layer L pairs with a ring particle of the
// same body at exactly L l0 (the nearest: a lattice point of layer L is L l0
// from the ring and no closer), tolerance 1e-9 l0.
TEST(Registry, HullDummiesStandBehindTheirNearestRingParticle) {
  auto eom = build(barge("equation_of_motion"));
  const auto& e = dynamic_cast<const mb::EquationOfMotionBody&>(*eom->body);
  const auto& rb = e.body();
  auto& p = eom->p;
  std::size_t paired = 0;
  for (std::size_t k = 0; k < rb.referenceShape().size(); ++k) {
    const std::size_t i = rb.particles()[k];
    if (rb.layer(k) == 0) {
      EXPECT_EQ(p.boundary_of[i], -1) << "ring particle " << k;
      continue;
    }
    ASSERT_GE(p.boundary_of[i], 0) << "dummy " << k << " has no ring particle";
    const auto b = static_cast<std::size_t>(p.boundary_of[i]);
    EXPECT_EQ(p.role[b], mps2d::Role::Boundary) << "dummy " << k;
    EXPECT_EQ(p.group[b], p.group[i]) << "dummy " << k;
    EXPECT_NEAR((p.pos[b] - p.pos[i]).norm(), static_cast<double>(rb.layer(k)) * kL0, 1e-9 * kL0) << "dummy " << k;
    ++paired;
  }
  EXPECT_EQ(paired, 300u - (2u * (30 + 10) - 4));
  auto ps = build(barge("passive_solid"));
  for (std::size_t i = 0; i < ps->p.size(); ++i) EXPECT_EQ(ps->p.boundary_of[i], -1);

  // The dry rule through the core's DummyPressure, seen from a fluid particle
  // far below (P_i = 1000 Pa; the extrapolation is then positive everywhere).
  for (std::size_t i = 0; i < p.size(); ++i) p.free_surface[i] = p.role[i] == mps2d::Role::Boundary && p.pos[i].y() > 0.30;
  const std::size_t f = p.add(mps2d::Kind::Fluid, mps2d::Role::Fluid, Vec2(0.35, 0.0), Vec2::Zero(), kRho, -1);
  p.pressure[f] = 1000.0;
  const mps2d::DummyPressure dp{true, Vec2(0, -kG)};
  std::size_t dry = 0, wet = 0;
  for (std::size_t i = 0; i < f; ++i) {
    if (p.role[i] != mps2d::Role::Dummy) continue;
    const bool above = p.pos[static_cast<std::size_t>(p.boundary_of[i])].y() > 0.30;
    EXPECT_EQ(dp.dry(p, i), above) << "dummy " << i;
    if (above) {
      EXPECT_EQ(dp.pressureOf(p, f, i), 0.0) << "dummy " << i;
      ++dry;
    } else {
      EXPECT_NEAR(dp.pressureOf(p, f, i), 1000.0 - kRho * kG * p.pos[i].y(), 1e-9) << "dummy " << i;
      ++wet;
    }
  }
  report("hull dummies dry / wet with the ring above y = 0.30 on the surface", double(dry) / double(wet));
  EXPECT_GT(dry, 0u);
  EXPECT_GT(wet, 0u);
}

// ------------------------------------------- hull pressure integral, eqs 16-17

/// P = rho g (h - y) below the level h, 0 above, on every body particle.
/// Still water to level h in the 0.7 m tank around a W x H body centred at c
/// and heeled by `deg`: free fluid particles on the l0 lattice below h,
/// outside the body's rectangle (what hull_pressure = band reads).
void addWater(mps2d::Particles& p, double h, const Vec2& c, double deg, double W = 0.3, double H = 0.1) {
  for (int i = 0; i < 70; ++i)
    for (int j = 0; (j + 0.5) * kL0 < h; ++j) {
      const Vec2 x((i + 0.5) * kL0, (j + 0.5) * kL0);
      const Vec2 u = mb::rotate(x - c, -mb::degToRad(deg));
      if (std::abs(u.x()) < 0.5 * W && std::abs(u.y()) < 0.5 * H) continue;
      p.add(mps2d::Kind::Fluid, mps2d::Role::Fluid, x, Vec2::Zero(), kRho, -1);
    }
}

void hydrostatic(mps2d::Particles& p, double h) {
  for (std::size_t i = 0; i < p.size(); ++i) p.pressure[i] = kRho * kG * std::max(0.0, h - p.pos[i].y());
}

// Upright barge, bottom at y_b = 0.25, still level h, d = h - y_b. The
// bottom row sits at y_b + l0/2 and each bottom particle stands for l0 of
// the bottom face (corners included), so
//  - hull_pressure = particle (eq 16 as written) gives exactly
//    rho g W (d - l0/2): short of the continuous buoyancy rho g W d by
//    rho g W l0/2 (10 % at d = 0.05 m, l0 = 0.01 m), the bound checked;
//  - hull_pressure = face carries P to the face by dP/dn = rho g.n and gives
//    rho g W d to round-off;
//  - hull_pressure = band fits a linear field to the fluid's pressures within
//    3 l0 of each face centre: exact for the hydrostatic field wherever that
//    support is under water, as it is along the bottom face, so it also gives
//    rho g W d to round-off (1e-9).
// The side faces cancel; the moment of an upright body is zero.
TEST(EquationOfMotion, HydrostaticForceOnUprightBody) {
  const Vec2 g(0, -kG);
  for (const std::string where : {"particle", "face", "band"}) {
    auto b = build(barge("equation_of_motion", "hull_pressure = " + where + "\n"));
    const auto& eom = dynamic_cast<const mb::EquationOfMotionBody&>(*b->body);
    for (const double h : {0.30, 0.3037, 0.33}) {
      auto water = b->p;
      addWater(water, h, Vec2(0.35, 0.30), 0.0);
      hydrostatic(water, h);
      hydrostatic(b->p, h);
      const auto load = eom.hullLoad(where == "band" ? water : b->p, g);
      const double d = h - 0.25, W = 0.3;
      const double continuous = kRho * kG * W * d;
      const double expected = where != "particle" ? continuous : kRho * kG * W * (d - 0.5 * kL0);
      report(where + ": hull Fy / continuous buoyancy at draft " + std::to_string(d), load.force.y() / continuous);
      EXPECT_NEAR(load.force.y(), expected, 1e-9 * continuous);
      EXPECT_LE(std::abs(load.force.y() - continuous), kRho * kG * W * 0.5 * kL0 * (1 + 1e-9));
      EXPECT_NEAR(load.force.x(), 0.0, 1e-9 * continuous);
      EXPECT_NEAR(load.moment, 0.0, 1e-9 * continuous * W);
    }
  }
}

/// Area and centroid of the part of a polygon below y = h (one-plane
/// Sutherland-Hodgman clip, then the shoelace formulas).
std::pair<double, Vec2> submerged(const std::vector<Vec2>& poly, double h) {
  std::vector<Vec2> out;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec2 a = poly[k], b = poly[(k + 1) % poly.size()];
    const bool ia = a.y() <= h, ib = b.y() <= h;
    if (ia) out.push_back(a);
    if (ia != ib) out.push_back(a + (b - a) * ((h - a.y()) / (b.y() - a.y())));
  }
  double A = 0;
  Vec2 c = Vec2::Zero();
  for (std::size_t k = 0; k < out.size(); ++k) {
    const Vec2 a = out[k], b = out[(k + 1) % out.size()];
    const double w = mb::cross(a, b);
    A += 0.5 * w;
    c += (a + b) * w / 6.0;
  }
  return {A, c / A};
}

// Heeled barge (centre on the still level h = 0.30, so half of it is under
// water at any heel): a counter-clockwise heel gives a clockwise (negative)
// moment about the centre, and the other way round: the hydrostatic moment
// rights the body. Continuous reference: buoyancy rho g A_sub at the centroid
// B of the submerged polygon, M = (x_B - x_G) rho g A_sub.
//  - particle: P and lever arms l0/2 inside the hull; heads and arms are
//    off by O(l0/2) against d ~ H/2 and B ~ W/2: bound 10 % (moment) and
//    l0/(2 d) = 10 % (+ 1 %) on the force;
//  - face: exact on the straight faces; what is left is the waterline, where
//    a face is wet over part of its l0 and the pressure steps from 0 at a
//    dry particle to rho g (depth) at a wet one: bound 3 % on both;
//  - band: exact where a face's 3 l0 support is under water; near the
//    waterline the fit sees the kink of max(0, rho g (h - y)) and reads up
//    to about rho g l0 off over the few faces there: bound 3 % as for face.
TEST(EquationOfMotion, HydrostaticMomentRightsHeeledBody) {
  const Vec2 g(0, -kG);
  for (const std::string where : {"particle", "face", "band"})
    for (const double deg : {10.0, -10.0, 4.0}) {
      auto b = build(barge("equation_of_motion", "angle = " + std::to_string(deg) + "\nhull_pressure = " + where + "\n"));
      const auto& eom = dynamic_cast<const mb::EquationOfMotionBody&>(*b->body);
      const double h = 0.30;
      addWater(b->p, h, Vec2(0.35, 0.30), deg);
      hydrostatic(b->p, h);
      const auto load = eom.hullLoad(b->p, g);
      const Vec2 c(0.35, 0.30);
      std::vector<Vec2> poly;
      for (const Vec2& q : {Vec2(-0.15, -0.05), Vec2(0.15, -0.05), Vec2(0.15, 0.05), Vec2(-0.15, 0.05)})
        poly.push_back(c + mb::rotate(q, mb::degToRad(deg)));
      const auto [A, B] = submerged(poly, h);
      const double M = (B.x() - c.x()) * kRho * kG * A, F = kRho * kG * A;
      const std::string tag = where + ", heel " + std::to_string(deg) + " deg: ";
      report(tag + "hull moment / continuous", load.moment / M);
      report(tag + "hull Fy / rho g A_sub", load.force.y() / F);
      EXPECT_LT(load.moment * deg, 0.0) << "the moment must oppose the heel";
      const double tol = where != "particle" ? 0.03 : 0.10;
      EXPECT_NEAR(load.moment, M, tol * std::abs(M));
      EXPECT_NEAR(load.force.y(), F, (where != "particle" ? 0.03 : 0.11) * F);
    }
}

// body.NAME.force_filter = tau: the load eqs 14-15 use follows the hull
// load of eqs 16-17 through L += f (L_step - L), f = dt/(tau + dt), from the
// first step's load. A held barge (all three coordinates locked) in still
// water to h1 for one step, then to h2: after n more steps the filtered
// force is F2 + (F1 - F2) (1 - f)^n (to round-off); tau = 0 follows the
// step's own load at once. A checkpoint taken mid-way and restored into a
// fresh body continues with the same loads, bit for bit.
TEST(EquationOfMotion, ForceFilterIsAFirstOrderLowPass) {
  const Vec2 g(0, -kG);
  const double dt = 1e-3, tau = 0.01, f = dt / (tau + dt);
  const std::string held = "lock_x = true\nlock_y = true\nlock_rotation = true\n";
  auto b = build(barge("equation_of_motion", held + "force_filter = 0.01\n"));
  auto raw = build(barge("equation_of_motion", held));
  auto& eom = dynamic_cast<mb::EquationOfMotionBody&>(*b->body);
  const auto& plain = dynamic_cast<const mb::EquationOfMotionBody&>(*raw->body);
  EXPECT_EQ(eom.forceFilter(), tau);
  EXPECT_EQ(plain.forceFilter(), 0.0);
  hydrostatic(b->p, 0.30);
  hydrostatic(raw->p, 0.30);
  stepBody(*b, g, 0.0, dt);
  stepBody(*raw, g, 0.0, dt);
  const double F1 = eom.hullLoad(b->p, g).force.y();
  EXPECT_EQ(eom.hydrodynamicLoad().force.y(), F1);  // the first load is taken whole
  hydrostatic(b->p, 0.32);
  hydrostatic(raw->p, 0.32);
  const double F2 = eom.hullLoad(b->p, g).force.y();
  ASSERT_GT(F2, 1.2 * F1);
  mps2d::NamedState saved;
  for (int n = 1; n <= 30; ++n) {
    stepBody(*b, g, n * dt, dt);
    stepBody(*raw, g, n * dt, dt);
    EXPECT_NEAR(eom.hydrodynamicLoad().force.y(), F2 + (F1 - F2) * std::pow(1.0 - f, n), 1e-9 * F2) << "step " << n;
    EXPECT_EQ(plain.hydrodynamicLoad().force.y(), F2);
    if (n == 10) eom.saveState(saved);
  }
  auto c = build(barge("equation_of_motion", held + "force_filter = 0.01\n"));
  auto& again = dynamic_cast<mb::EquationOfMotionBody&>(*c->body);
  again.restoreState(saved);
  hydrostatic(c->p, 0.32);
  EXPECT_NEAR(again.hydrodynamicLoad().force.y(), F2 + (F1 - F2) * std::pow(1.0 - f, 10), 1e-9 * F2);
  stepBody(*c, g, 11 * dt, dt);
  EXPECT_NEAR(again.hydrodynamicLoad().force.y(), F2 + (F1 - F2) * std::pow(1.0 - f, 11), 1e-9 * F2);
  EXPECT_THROW(again.setForceFilter(-1.0), std::invalid_argument);
}

// -------------------------------------------- restraints and constraints

/// A vertical spring k from an anchor below to the centre, no gravity, rest
/// length 0.29 m, released from 0.30 m: y - 0.29 = 0.01 cos(sqrt(k/m) t).
std::string springScene(const std::string& model, const std::string& extra) {
  return barge(model, "springs = 0.35 0.0 0 0 1000 0.29\n" + extra);
}

class EveryScheme : public ::testing::TestWithParam<std::string> {};
std::string schemeName(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

// m = 15 kg/m, k = 1000 N/m/m: T = 2 pi sqrt(m/k) = 0.7695 s. Every scheme
// is at worst second order in h = 1e-3 s with omega h = 0.008, so the period
// is right to ~1e-5; the crossing interpolation adds O(dt^2). Bound 1e-3.
// Energy: symplectic Euler's amplitude wobbles by ~omega h / 2 = 0.4 %,
// bound 1 %.
TEST_P(EveryScheme, SpringPeriodWithoutFluid) {
  auto b = build(springScene("equation_of_motion", "integrator.scheme = " + GetParam() + "\n"));
  const double dt = 1e-3, m = 15.0, k = 1000.0, T = 2 * kPi * std::sqrt(m / k);
  std::vector<double> t, y;
  for (int n = 0; n < 3200; ++n) {
    stepBody(*b, Vec2::Zero(), n * dt, dt);
    t.push_back((n + 1) * dt);
    y.push_back(b->body->state().centre.y() - 0.29);
  }
  int crossings = 0;
  const double Tm = periodFromCrossings(t, y, &crossings);
  report(GetParam() + " spring period / analytic", Tm / T);
  ASSERT_GE(crossings, 3);
  EXPECT_NEAR(Tm, T, 1e-3 * T);
  double amp = 0;
  for (std::size_t n = y.size() - 800; n < y.size(); ++n) amp = std::max(amp, std::abs(y[n]));
  EXPECT_NEAR(amp, 0.01, 1e-4);
  const auto& eom = dynamic_cast<const mb::EquationOfMotionBody&>(*b->body);
  std::cout << "[measured] " << eom.integratorSummary() << "\n";
}

INSTANTIATE_TEST_SUITE_P(Integrators, EveryScheme, ::testing::ValuesIn(mps2d::integrators::integratorNames()),
                         schemeName);

// The passive solid's restraint impulse dt F/m per step is symplectic Euler
// with h = dt: same period bound.
TEST(PassiveSolid, SpringPeriodWithoutFluid) {
  auto b = build(springScene("passive_solid", ""));
  const double dt = 1e-3, T = 2 * kPi * std::sqrt(15.0 / 1000.0);
  std::vector<double> t, y;
  for (int n = 0; n < 3200; ++n) {
    stepBody(*b, Vec2::Zero(), n * dt, dt);
    t.push_back((n + 1) * dt);
    y.push_back(b->body->state().centre.y() - 0.29);
  }
  const double Tm = periodFromCrossings(t, y);
  report("passive_solid spring period / analytic", Tm / T);
  EXPECT_NEAR(Tm, T, 1e-3 * T);
}

// A stiff mooring, k = 1e6 N/m/m (omega = 258 rad/s, omega dt = 0.26), half
// critically damped, with gravity: cvode_bdf settles on y = 0.30 - m g/k
// (spring from the anchor below, rest length 0.30 m); after 0.1 s the
// transient exp(-zeta omega t) = 2.5e-6 of the 1.5e-4 m sag is gone: bound
// 1e-8 m. Also the damper's sign: the wrong sign would blow up.
TEST(Restraints, StiffMooringSettlesWithBdf) {
  const double m = 15.0, k = 1e6, c = 2 * 0.5 * std::sqrt(k * m);
  auto b = build(barge("equation_of_motion", "springs = 0.35 0.0 0 0 1e6 0.30\nlinear_damping = " +
                                                 std::to_string(c) + "\nintegrator.scheme = cvode_bdf\n"));
  const Vec2 g(0, -kG);
  for (int n = 0; n < 100; ++n) stepBody(*b, g, n * 1e-3, 1e-3);
  const double y_eq = 0.30 - m * kG / k;
  report("stiff mooring: y - y_eq [m]", b->body->state().centre.y() - y_eq);
  EXPECT_NEAR(b->body->state().centre.y(), y_eq, 1e-8);
  EXPECT_NEAR(b->body->state().centre.x(), 0.35, 1e-12);
  std::cout << "[measured] " << dynamic_cast<const mb::EquationOfMotionBody&>(*b->body).integratorSummary() << "\n";
}

// Spring sign and moment: a horizontal spring attached off-centre pulls the
// attachment towards the anchor and turns the body about its centre.
TEST(Restraints, SpringLoadDirectionAndMoment) {
  mb::LinearSpring s({Vec2(1.0, 0.0), Vec2(0.0, 0.1), 10.0, 0.5});
  mps2d::RigidState st;  // centre at the origin, upright
  const auto l = s.load(st);
  // attachment at (0, 0.1), anchor at (1, 0): stretched by |(1,-0.1)| - 0.5.
  const Vec2 d(-1.0, 0.1);
  const double L = d.norm();
  EXPECT_NEAR((l.force - (-10.0 * (L - 0.5) / L * d)).norm(), 0.0, 1e-14);
  EXPECT_GT(l.force.x(), 0.0);  // pulled towards the anchor
  EXPECT_NEAR(l.moment, mb::cross(Vec2(0, 0.1), l.force), 1e-14);
  EXPECT_LT(l.moment, 0.0);  // a pull to the right above the centre turns clockwise
  EXPECT_LT(mb::LinearDamper(3.0).load(mps2d::RigidState{Vec2(0, 0), 0, Vec2(1, 0), 0}).force.x(), 0.0);
  EXPECT_LT(mb::AngularDamper(3.0).load(mps2d::RigidState{Vec2(0, 0), 0, Vec2(0, 0), 2.0}).moment, 0.0);
}

// Hinge pendulum: the barge hangs with its centre d = 0.2 m below the hinge.
// Small swings, T = 2 pi sqrt(I_h/(m g d)), I_h = I + m d^2 (I of the
// continuum for the equation of motion, of the particle set for the passive
// solid). Amplitude 0.01 rad changes T by theta^2/16 = 6e-6; the schemes are
// first or fourth order in 1e-3 s against T = 3.1 s. Bound 1e-3.
class EveryModel : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryModel, PendulumPeriod) {
  auto b = build(barge(GetParam(), "hinge_x = 0.35\nhinge_y = 0.50\nomega = 0.02\n"));
  const Vec2 g(0, -kG), h(0.35, 0.5);
  const double dt = 1e-3, m = 15.0, d = 0.2;
  const double I = GetParam() == "passive_solid" ? m * (0.1 - 2 * kL0 * kL0) / 12.0 : m * 0.1 / 12.0;
  const double T = 2 * kPi * std::sqrt((I + m * d * d) / (m * kG * d));
  std::vector<double> t, th;
  double worst_arm = 0;
  for (int n = 0; n < 7000; ++n) {
    stepBody(*b, g, n * dt, dt);
    t.push_back((n + 1) * dt);
    th.push_back(b->body->state().angle);
    worst_arm = std::max(worst_arm, std::abs((b->body->state().centre - h).norm() - d));
  }
  const double Tm = periodFromCrossings(t, th);
  report(GetParam() + " hinge pendulum period / analytic", Tm / T);
  EXPECT_NEAR(Tm, T, 1e-3 * T);
  EXPECT_LT(worst_arm, 1e-12);  // the centre stays on its circle
}

INSTANTIATE_TEST_SUITE_P(Models, EveryModel, ::testing::ValuesIn(mb::bodyModelNames()), schemeName);

// Locks zero their component and keep the coordinate: a diagonal spring pulls
// a y-locked, rotation-locked body along x only.
TEST_P(EveryModel, LocksZeroTheirComponent) {
  auto b = build(barge(GetParam(), "lock_y = true\nlock_rotation = true\nsprings = 0.6 0.6 0.1 0.05 500 0\n"));
  for (int n = 0; n < 200; ++n) stepBody(*b, Vec2(0, -kG), n * 1e-3, 1e-3);
  const auto& s = b->body->state();
  EXPECT_DOUBLE_EQ(s.centre.y(), 0.30);
  EXPECT_DOUBLE_EQ(s.angle, 0.0);
  EXPECT_DOUBLE_EQ(s.velocity.y(), 0.0);
  EXPECT_DOUBLE_EQ(s.angular_velocity, 0.0);
  EXPECT_GT(s.centre.x(), 0.36);  // pulled towards the anchor at x = 0.6
}

// ------------------------------------------ mooring lines and hinge reaction

// A tension-only line: taut, the same load as the linear spring
// -k (L - L0) e with its moment about the centre; slack, exactly nothing.
TEST(Restraints, TensionLineTautSlackAndMoment) {
  const mb::SpringSpec spec{Vec2(1.0, -0.5), Vec2(0.15, -0.05), 200.0, 0.6};
  const mb::TensionLine line(spec, "mooring1_T");
  const mb::LinearSpring spring(spec);
  mps2d::RigidState st;
  st.centre = Vec2(0.2, 0.3);
  st.angle = 0.3;
  const Vec2 arm = mb::rotate(spec.attachment, st.angle);
  const Vec2 d = st.centre + arm - spec.anchor;
  ASSERT_GT(d.norm(), spec.rest_length);  // taut
  const auto l = line.load(st);
  const Vec2 expected = -spec.stiffness * (d.norm() - spec.rest_length) * d / d.norm();
  EXPECT_NEAR((l.force - expected).norm(), 0.0, 1e-13);
  EXPECT_NEAR((l.force - spring.load(st).force).norm(), 0.0, 1e-13);
  EXPECT_NEAR(l.moment, mb::cross(arm, l.force), 1e-13);
  EXPECT_GT(l.force.dot(spec.anchor - (st.centre + arm)), 0.0);  // pulls the attachment towards the anchor
  EXPECT_NEAR(line.tension(st), spec.stiffness * (d.norm() - spec.rest_length), 1e-13);
  EXPECT_NEAR(line.tension(st), l.force.norm(), 1e-12);
  // About another point p the moment is M + (c - p) x F.
  const Vec2 p(0.0, -1.0);
  EXPECT_NEAR(l.momentAbout(st.centre, p), mb::cross(st.centre + arm - p, l.force), 1e-12);
  // Slack: the attachment moved within L0 of the anchor.
  mps2d::RigidState near = st;
  near.centre = spec.anchor - arm + 0.5 * spec.rest_length * Vec2(0.6, 0.8);
  const auto s = line.load(near);
  EXPECT_EQ(s.force.x(), 0.0);
  EXPECT_EQ(s.force.y(), 0.0);
  EXPECT_EQ(s.moment, 0.0);
  EXPECT_EQ(line.tension(near), 0.0);
  EXPECT_LT(spring.load(near).force.dot(spec.anchor - (near.centre + arm)), 0.0);  // the spring would push
  // Exactly at the rest length: slack.
  mps2d::RigidState at = st;
  at.centre = spec.anchor - arm + spec.rest_length * Vec2(0.0, 1.0);
  EXPECT_EQ(line.tension(at), 0.0);
  EXPECT_EQ(line.seriesColumns(), std::vector<std::string>{"mooring1_T"});
}

// A body that drops onto a tension-only line hanging from an anchor above
// it, no fluid, no damping. While the line is slack the body falls freely
// (exactly as without the line); the line catches it at its maximum stretch
// delta, m g (h0 + delta) = k delta^2 / 2, and throws it back up to where it
// started (energy conserved), the tension column zero while slack.
// m = 15 kg/m, k = 15000 N/m/m, h0 = 0.02 m: delta = 0.0319 m,
// omega = 31.6 rad/s, dt = 1e-4 s: omega dt = 3e-3, so symplectic Euler
// (the passive solid's restraint impulse, the default scheme) keeps the
// energy to ~omega dt / 2 of the swing: bounds 1 % of delta and 1e-4 m on
// the return height.
TEST_P(EveryModel, MooringLineCatchesAFallingBodyAndGoesSlack) {
  const double m = 15.0, k = 15000.0, h0 = 0.02, L0 = 0.2, dt = 1e-4;
  // Anchor at (0.35, 0.35 + 0.05 + L0 - h0): the line's attachment is the top centre (0, 0.05), slack by h0.
  const double ay = 0.35 + 0.05 + L0 - h0;
  std::ostringstream line;
  line << "moorings = 0.35 " << ay << " 0 0.05 " << k << " " << L0 << "\n";
  const std::string base = "[body.b]\nmodel = " + GetParam() + "\nx = 0.35\ny = 0.35\nwidth = 0.3\nheight = 0.1\n"
                           "density = 500\n";
  auto b = build(base + line.str());
  auto free = build(base);
  const auto cols = b->body->seriesColumns();
  const bool passive = GetParam() == "passive_solid";  // its last column is projection_loss
  ASSERT_EQ(cols[cols.size() - (passive ? 2 : 1)], "mooring1_T");
  const Vec2 g(0, -kG);
  double lowest = 1e9, highest_after = -1e9, worst_free = 0, worst_slack_T = 0;
  bool caught = false;
  for (int n = 0; n < 4000; ++n) {
    stepBody(*b, g, n * dt, dt);
    stepBody(*free, g, n * dt, dt);
    const auto& s = b->body->state();
    const double L = ay - (s.centre.y() + 0.05);
    std::vector<double> row;
    b->body->appendSeries(row);
    const double T = row[row.size() - (passive ? 2 : 1)];
    if (L <= L0) {
      worst_slack_T = std::max(worst_slack_T, std::abs(T));
      if (!caught) worst_free = std::max(worst_free, std::abs(s.centre.y() - free->body->state().centre.y()));
      if (caught) highest_after = std::max(highest_after, s.centre.y());
    } else {
      caught = true;
      EXPECT_NEAR(T, k * (L - L0), 1e-9 * k);
    }
    lowest = std::min(lowest, s.centre.y());
    EXPECT_NEAR(s.centre.x(), 0.35, 1e-12);
  }
  const double mg = m * kG, delta = (mg + std::sqrt(mg * mg + 2.0 * k * mg * h0)) / k;
  const double stretch = (ay - 0.05 - L0) - lowest;
  report(GetParam() + " mooring max stretch / analytic", stretch / delta);
  report(GetParam() + " mooring return height - start [m]", highest_after - 0.35);
  EXPECT_EQ(worst_free, 0.0);  // a slack line changes nothing
  EXPECT_EQ(worst_slack_T, 0.0);
  EXPECT_NEAR(stretch, delta, 0.01 * delta);
  EXPECT_NEAR(highest_after, 0.35, 1e-4);
}

// The hinge carries the weight of a body at rest in no fluid: R = -m g,
// hinge below the centre (inverted, on the arm) or above it (hanging).
TEST_P(EveryModel, HingeReactionAtRestIsMinusWeight) {
  for (const char* hinge : {"hinge_x = 0.35\nhinge_y = 0.10\n", "hinge_x = 0.35\nhinge_y = 0.60\n"}) {
    auto b = build(barge(GetParam(), hinge));
    const auto cols = b->body->seriesColumns();
    ASSERT_EQ(cols.size(), GetParam() == "passive_solid" ? 12u : 11u);  // + projection_loss
    EXPECT_EQ(cols[9], "hinge_Fx");
    EXPECT_EQ(cols[10], "hinge_Fy");
    const double mg = 15.0 * kG;
    for (int n = 0; n < 20; ++n) stepBody(*b, Vec2(0, -kG), n * 1e-3, 1e-3);
    std::vector<double> row;
    b->body->appendSeries(row);
    report(GetParam() + " hinge at rest: R_y / (m g)", row[10] / mg);
    EXPECT_NEAR(row[9], 0.0, 1e-9 * mg);
    EXPECT_NEAR(row[10], mg, 1e-9 * mg);
    EXPECT_NEAR(b->body->state().angle, 0.0, 1e-12);
  }
}

// A pendulum released from rest with its arm horizontal: hinge h = (0.15,
// 0.30), centre 0.2 m to the right. At arm angle phi (from +x), with
// r = L (cos phi, sin phi), I_h = I + m L^2:
//   alpha = -m g L cos phi / I_h,  omega^2 = 2 m g L (sin phi0 - sin phi) / I_h,
//   R = m (alpha k x r - omega^2 r) - m g.
// At the release R = (0, m g I / I_h). The equation of motion gives R at
// the end of the step from its own state; the passive solid the step's
// mean, m (v^{n+1} - v^n)/dt, compared at the mid-step angle. With the
// first-order schemes (symplectic Euler, the passive solid's projection)
// omega^2 is off by about omega dt / 2 = 0.4 % at omega = 8 rad/s, dt = 1e-3 s,
// i.e. 0.8 N of a 190 N centripetal term (0.005 m g): bound 1e-2 m g. With
// RK4 the state is right to ~1e-10: bound 1e-6 m g.
TEST_P(EveryModel, HingeReactionOfAPendulum) {
  const bool passive = GetParam() == "passive_solid";
  const Vec2 g(0, -kG), h(0.15, 0.30);
  const double dt = 1e-3, m = 15.0, L = 0.2;
  const double I = passive ? m * (0.1 - 2 * kL0 * kL0) / 12.0 : m * 0.1 / 12.0, I_h = I + m * L * L;
  auto exact = [&](double phi) {
    const Vec2 r = L * Vec2(std::cos(phi), std::sin(phi));
    const double alpha = -m * kG * L * std::cos(phi) / I_h, w2 = 2 * m * kG * L * (0.0 - std::sin(phi)) / I_h;
    return Vec2(m * (mb::rotationVelocity(alpha, r) - w2 * r) - m * g);
  };
  auto swing = [&](const std::string& extra, const std::string& label, double bound) {
    auto b = build(barge(GetParam(), "hinge_x = 0.15\nhinge_y = 0.30\n" + extra));
    double worst = 0, phi_end = 0;
    for (int n = 0; n < 250; ++n) {
      const Vec2 r0 = b->body->state().centre - h;
      stepBody(*b, g, n * dt, dt);
      const Vec2 r1 = b->body->state().centre - h;
      const double phi1 = std::atan2(r1.y(), r1.x()), phi0 = std::atan2(r0.y(), r0.x());
      std::vector<double> row;
      b->body->appendSeries(row);
      const Vec2 R(row[9], row[10]);  // the series columns hinge_Fx, hinge_Fy
      if (n == 0) report(label + " pendulum: R_y at release / (m g I/I_h)", R.y() / (m * kG * I / I_h));
      worst = std::max(worst, (R - exact(passive ? 0.5 * (phi0 + phi1) : phi1)).norm());
      phi_end = phi1;
    }
    report(label + " pendulum: worst |R - exact| / (m g)", worst / (m * kG));
    EXPECT_LT(phi_end, -1.0) << label;  // it swung well down (more than 57 degrees in 0.25 s)
    EXPECT_LT(worst, bound * m * kG) << label;
  };
  swing("", GetParam(), 1e-2);
  if (!passive) swing("integrator.scheme = rk4\n", "equation_of_motion rk4", 1e-6);
}

// `hold` picks which declared holds act; the columns follow.
TEST_P(EveryModel, HoldPicksHingeOrMoorings) {
  const std::string both =
      "hinge_x = 0.35\nhinge_y = 0.0\nmoorings = 0.1 0.0 -0.15 -0.05 1000 0.2; 0.6 0.0 0.15 -0.05 1000 0.2\n";
  auto cols = [&](const std::string& hold) { return build(barge(GetParam(), both + hold))->body->seriesColumns(); };
  const bool passive = GetParam() == "passive_solid";  // its last column: the projection's loss
  std::vector<std::string> rigid{"x", "y", "theta", "vx", "vy", "omega", "Fx", "Fy", "Mz"};
  if (passive) rigid.emplace_back("projection_loss");
  auto with = [&](std::vector<std::string> extra) {
    auto c = rigid;
    c.insert(passive ? c.end() - 1 : c.end(), extra.begin(), extra.end());
    return c;
  };
  EXPECT_EQ(cols(""), with({"Rx", "Ry", "Rz", "hinge_Fx", "hinge_Fy", "mooring1_T", "mooring2_T"}));
  EXPECT_EQ(cols("hold = declared\n"), cols(""));
  EXPECT_EQ(cols("hold = hinge\n"), with({"hinge_Fx", "hinge_Fy"}));
  EXPECT_EQ(cols("hold = moorings\n"), with({"Rx", "Ry", "Rz", "mooring1_T", "mooring2_T"}));
  EXPECT_EQ(cols("hold = free\n"), rigid);
}

// --------------------------------------------------------------- registry

/// Still water (data/still_water.ini: the 0.7 m tank, 0.3 m deep, l0 =
/// 0.01 m) with the barge of seed section 3.1 as a body of model `model`.
std::string stillWaterWithBarge(const std::string& model) {
  std::ifstream in(std::string(MPS2D_SOURCE_DIR) + "/data/still_water.ini");
  std::stringstream text;
  text << in.rdbuf() << "\n[body.barge]\nmodel = " << model
       << "\nx = 0.35\ny = 0.30\nwidth = 0.3\nheight = 0.1\ndensity = 500\n";
  return text.str();
}

/// Builds `scene` as the program does and makes one fluid step; returns the
/// model of its only body.
std::string buildAndStepOnce(const std::string& scene) {
  auto d = mps2d::parseScene(scene, "still_water.ini + barge");
  auto b = mps2d::buildScene(d);
  mps2d::Simulation& sim = *b.sim;
  EXPECT_EQ(sim.bodies().size(), 1u);
  if (sim.bodies().size() != 1) return "";
  const auto& body = *sim.bodies().front();
  EXPECT_GT(sim.particles().count(mps2d::Kind::Body), 0u);
  sim.step();
  EXPECT_EQ(sim.stepCount(), 1);
  EXPECT_GT(sim.time(), 0.0);
  // Still water, a body at its equilibrium draft, one step: it has barely moved.
  const auto& st = body.state();
  EXPECT_TRUE(std::isfinite(st.centre.x()) && std::isfinite(st.centre.y()) && std::isfinite(st.angle));
  EXPECT_LT((st.centre - Vec2(0.35, 0.30)).norm(), 0.1 * kL0) << body.model();
  std::vector<double> row;
  body.appendSeries(row);
  EXPECT_EQ(row.size(), body.seriesColumns().size()) << body.model();
  return body.model();
}

// Every name the registry lists is a value of body.NAME.model that a scene
// accepts, builds and steps, and the body built is of that model; the names
// are unique and not empty (the parser picks the model by name).
TEST(Registry, EveryListedModelBuildsFromASceneAndSteps) {
  const auto names = mb::bodyModelNames();
  ASSERT_FALSE(names.empty());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_FALSE(names[i].empty());
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(names[i], names[j]) << "listed twice";
  }
  for (const auto& m : names) {
    SCOPED_TRACE(m);
    EXPECT_EQ(buildAndStepOnce(stillWaterWithBarge(m)), m);
  }
}

// A scene naming a model the registry does not have is refused with an
// InputError that names the key and value and lists every registered name.
TEST(Registry, UnknownModelInASceneListsEveryRegisteredName) {
  try {
    mps2d::parseScene(stillWaterWithBarge("floaty"), "scene.ini");
    FAIL() << "no error for model = floaty";
  } catch (const mps2d::InputError& e) {
    const std::string m = e.what();
    std::cout << "[message] " << m << "\n";
    EXPECT_NE(m.find("scene.ini"), std::string::npos) << m;
    EXPECT_NE(m.find("body.barge.model"), std::string::npos) << m;
    EXPECT_NE(m.find("floaty"), std::string::npos) << m;
    for (const auto& name : mb::bodyModelNames()) EXPECT_NE(m.find(name), std::string::npos) << name << ": " << m;
  }
}

// registerBodyModel refuses an entry it could not use, and a refused entry
// leaves the list as it was (README "Adding a body model": a name taken
// twice throws std::invalid_argument).
TEST(Registry, RegisterRefusesEmptyDuplicateOrUnbuildableModels) {
  const auto before = mb::bodyModelNames();
  auto build = [](const std::string&, const std::string&, const mb::BodySpec&, mb::RigidBody,
                  mb::BodyBuildContext&) -> std::unique_ptr<mps2d::FloatingBody> { return nullptr; };
  EXPECT_THROW(mb::registerBodyModel({"", {}, {}, build}), std::invalid_argument);
  EXPECT_THROW(mb::registerBodyModel({"no_factory", {}, {}, {}}), std::invalid_argument);
  for (const auto& m : before) EXPECT_THROW(mb::registerBodyModel({m, {}, {}, build}), std::invalid_argument) << m;
  EXPECT_EQ(mb::bodyModelNames(), before);
}

TEST(Registry, UnknownModelListsValidNames) {
  po::options_description d;
  try {
    mb::declareBodyOptions(d, "body.b", "floaty", mps2d::OptionSource{kFile});
    FAIL() << "no error";
  } catch (const mps2d::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "test.ini: key 'body.b.model' = 'floaty': unknown name; valid names are: passive_solid, "
              "equation_of_motion");
  }
}

/// Expects parsing `text` to fail with an InputError that names the file,
/// the key and the value.
void expectBadValue(const std::string& text, const std::string& key, const std::string& value) {
  try {
    parseBody(text);
    ADD_FAILURE() << "no error for " << key << " = " << value;
  } catch (const mps2d::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(std::string(kFile) + ": key '" + key + "' = '" + value + "'"), std::string::npos) << m;
    std::cout << "[message] " << m << "\n";
  }
}

TEST(Registry, BadValuesNameKeyAndValue) {
  const std::string shape = "x = 0.35\ny = 0.30\n";
  auto body = [&](const std::string& model, const std::string& w, const std::string& h, const std::string& rho,
                  const std::string& extra) {
    return "[body.b]\nmodel = " + model + "\n" + shape + "width = " + w + "\nheight = " + h + "\ndensity = " + rho +
           "\n" + extra;
  };
  expectBadValue(body("passive_solid", "0.305", "0.1", "500", ""), "body.b.width", "0.305");
  expectBadValue(body("passive_solid", "0.3", "-0.1", "500", ""), "body.b.height", "-0.1");
  expectBadValue(body("passive_solid", "0.3", "0.1", "0", ""), "body.b.density", "0");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "springs = 0 0 0 0 100\n"), "body.b.springs",
                 "0 0 0 0 100");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "springs = 0 0 0 0 -1 0.1\n"), "body.b.springs",
                 "0 0 0 0 -1 0.1");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "springs = 0 0 0 0 1 0.1;; 1 1 1 1 1 1\n"),
                 "body.b.springs", "0 0 0 0 1 0.1;; 1 1 1 1 1 1");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "hinge_x = 0.35\n"), "body.b.hinge_x", "0.35");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "hinge_x = 0.35\nhinge_y = 0\nlock_x = true\n"),
                 "body.b.lock_x", "true");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "hinge_x = 0.35\nhinge_y = 0\nvx = 1\n"), "body.b.vx",
                 "1");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "lock_rotation = true\nomega = 2\n"), "body.b.omega",
                 "2");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "linear_damping = -1\n"), "body.b.linear_damping", "-1");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "moorings = 0 0 0 0 100\n"), "body.b.moorings",
                 "0 0 0 0 100");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "moorings = 0 0 0 0 -5 0.1\n"), "body.b.moorings",
                 "0 0 0 0 -5 0.1");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "moorings = 0 0 0 0 5 0.1; x 0 0 0 5 0.1\n"),
                 "body.b.moorings", "0 0 0 0 5 0.1; x 0 0 0 5 0.1");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "moorings = 0 0 0 0 5 -0.1\n"), "body.b.moorings",
                 "0 0 0 0 5 -0.1");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "hold = tied\n"), "body.b.hold", "tied");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "hold = hinge\n"), "body.b.hold", "hinge");
  expectBadValue(body("passive_solid", "0.3", "0.1", "500", "hold = moorings\nhinge_x = 0.35\nhinge_y = 0\n"),
                 "body.b.hold", "moorings");
  expectBadValue(body("equation_of_motion", "0.01", "0.1", "500", ""), "body.b.width", "0.01");
  expectBadValue(body("equation_of_motion", "0.3", "0.1", "500", "integrator.scheme = euler\n"),
                 "body.b.integrator.scheme", "euler");
  expectBadValue(body("equation_of_motion", "0.3", "0.1", "500", "integrator.rtol = 0\n"), "body.b.integrator.rtol",
                 "0");
  expectBadValue(body("equation_of_motion", "0.3", "0.1", "500", "acceleration_filter = -0.01\n"),
                 "body.b.acceleration_filter", "-0.01");
}

// ------------------------------------------------------- body-wall contact

/// A tank's inner box [0, 0.7] x [0, 1.0], walls 0.04 m thick.
mb::ContactSolid tankSolid(bool open_top = true) {
  mb::ContactSolid t;
  t.side = mb::ContactSolid::Side::Inside;
  t.lo = Vec2(0.0, 0.0);
  t.hi = Vec2(0.7, 1.0);
  t.thickness = 0.04;
  t.open_top = open_top;
  return t;
}

/// The contact of the barge (0.3 x 0.1 m) with k = 1000, c = 10 per point.
mb::WallContact bargeContact(std::vector<mb::ContactSolid> solids, double c = 10.0) {
  mb::WallContactSpec spec;
  spec.solids = std::move(solids);
  spec.half_size = Vec2(0.15, 0.05);
  spec.stiffness = 1000.0;
  spec.damping = c;
  return mb::WallContact(spec);
}

mps2d::RigidState at(const Vec2& c, double angle = 0.0, const Vec2& v = Vec2(0, 0), double omega = 0.0) {
  return mps2d::RigidState{c, angle, v, omega};
}

// Upright body against the right wall (x = 0.7): both right corners are
// d deep, each pushed with k d along -x; their moments about the centre
// cancel. Clear of the wall, or just touching it, nothing.
TEST(WallContact, UprightBodyAgainstTheSideWall) {
  const auto wc = bargeContact({tankSolid()});
  const double d = 0.003;
  const auto l = wc.load(at(Vec2(0.7 - 0.15 + d, 0.5)));
  EXPECT_NEAR(l.force.x(), -2 * 1000.0 * d, 1e-12);
  EXPECT_EQ(l.force.y(), 0.0);
  EXPECT_NEAR(l.moment, 0.0, 1e-12);
  EXPECT_NEAR(wc.penetration(at(Vec2(0.7 - 0.15 + d, 0.5))), d, 1e-15);
  for (double x : {0.35, 0.7 - 0.15 - 1e-9, 0.7 - 0.15}) {
    const auto clear = wc.load(at(Vec2(x, 0.5)));
    EXPECT_EQ(clear.force.norm(), 0.0) << x;
    EXPECT_EQ(clear.moment, 0.0) << x;
    EXPECT_EQ(wc.penetration(at(Vec2(x, 0.5))), 0.0) << x;
  }
  // Left wall and floor: pushed along +x and +y.
  EXPECT_NEAR(wc.load(at(Vec2(0.15 - d, 0.5))).force.x(), 2 * 1000.0 * d, 1e-12);
  EXPECT_NEAR(wc.load(at(Vec2(0.35, 0.05 - d))).force.y(), 2 * 1000.0 * d, 1e-12);
}

// A body turned by 30 deg resting on one corner below the floor: that corner
// alone is pushed up, k d, and the force's moment about the centre is
// r_x k d (r from the centre to the corner).
TEST(WallContact, RotatedBodyOnOneCorner) {
  const auto wc = bargeContact({tankSolid()});
  const double th = 30.0 * kPi / 180.0, d = 0.002;
  // The lowest corner of a body turned counter-clockwise is its bottom-left one, q = (-W/2, -H/2).
  const Vec2 r = mb::rotate(Vec2(-0.15, -0.05), th);
  const Vec2 c(0.35, -r.y() - d);
  const auto l = wc.load(at(c, th));
  EXPECT_NEAR(l.force.y(), 1000.0 * d, 1e-12);
  EXPECT_EQ(l.force.x(), 0.0);
  EXPECT_NEAR(l.moment, r.x() * 1000.0 * d, 1e-12);
  EXPECT_LT(l.moment, 0.0);  // pushed up left of the centre: turned back clockwise
  EXPECT_NEAR(wc.penetration(at(c, th)), d, 1e-12);
}

// The dashpot: a corner moving into the wall at speed u is pushed with
// k d + c u; moving out, the force drops by c u and never pulls (zero when
// c u > k d).
TEST(WallContact, DampingOnlyPushes) {
  const auto wc = bargeContact({tankSolid()}, 10.0);
  const double d = 0.003, u = 0.2;
  const Vec2 c(0.7 - 0.15 + d, 0.5);
  EXPECT_NEAR(wc.load(at(c, 0.0, Vec2(u, 0))).force.x(), -2 * (1000.0 * d + 10.0 * u), 1e-12);
  EXPECT_NEAR(wc.load(at(c, 0.0, Vec2(-u, 0))).force.x(), -2 * (1000.0 * d - 10.0 * u), 1e-12);
  EXPECT_EQ(wc.load(at(c, 0.0, Vec2(-1.0, 0))).force.x(), 0.0);  // c u = 10 > k d = 3
  // Sliding along the wall adds nothing: no friction, no damping along the face.
  EXPECT_NEAR(wc.load(at(c, 0.0, Vec2(0, 3.0))).force.x(), -2 * 1000.0 * d, 1e-12);
  EXPECT_EQ(wc.load(at(c, 0.0, Vec2(0, 3.0))).force.y(), 0.0);
}

// Open tank: a corner above the top of the side wall meets nothing; with a
// lid it is pushed down. A corner beyond the back of the wall has left the
// tank and meets nothing either.
TEST(WallContact, LidAndTopOfTheWalls) {
  const double d = 0.002;
  const Vec2 c(0.5, 1.0 - 0.05 + d);  // top face d above y = 1.0
  EXPECT_EQ(bargeContact({tankSolid(true)}).load(at(c)).force.norm(), 0.0);
  EXPECT_NEAR(bargeContact({tankSolid(false)}).load(at(c)).force.y(), -2 * 1000.0 * d, 1e-12);
  // Right edge at x = 0.7 + 0.05: beyond the 0.04 m wall.
  EXPECT_EQ(bargeContact({tankSolid()}).load(at(Vec2(0.7 - 0.15 + 0.05, 0.5))).force.norm(), 0.0);
  // Above the open wall's top, x past the face: nothing (no wall there).
  EXPECT_EQ(bargeContact({tankSolid()}).load(at(Vec2(0.7 - 0.15 + d, 1.2))).force.norm(), 0.0);
}

// A block [0.5, 0.6] x [0, 0.2]: a body corner in it is pushed out through
// the nearest face; a block corner in the body pushes the body off along
// the body's own face normal, at that corner.
TEST(WallContact, BlockFacesAndCorners) {
  mb::ContactSolid blk;
  blk.side = mb::ContactSolid::Side::Outside;
  blk.lo = Vec2(0.5, 0.0);
  blk.hi = Vec2(0.6, 0.2);
  const auto wc = bargeContact({blk});
  const double d = 0.004;
  // Upright body left of the block, right edge d into it, its bottom 0.01 m
  // below the block's top (deeper than d): the bottom-right corner
  // (0.5 + d, 0.19) goes out through the left face. The block's corner
  // (0.5, 0.2), in the body, is the same overlap and is not counted again.
  const auto l = wc.load(at(Vec2(0.5 - 0.15 + d, 0.24)));
  EXPECT_NEAR(l.force.x(), -1000.0 * d, 1e-12);
  EXPECT_EQ(l.force.y(), 0.0);
  EXPECT_NEAR(l.moment, mb::cross(Vec2(0.15, -0.05), Vec2(-1000.0 * d, 0)), 1e-12);
  // The body above the block, wider than it: no body corner in the block,
  // but the block's top corners are d inside the body's bottom face.
  const auto top = wc.load(at(Vec2(0.55, 0.2 + 0.05 - d)));
  EXPECT_NEAR(top.force.y(), 2 * 1000.0 * d, 1e-12);
  EXPECT_NEAR(top.force.x(), 0.0, 1e-12);
  EXPECT_NEAR(top.moment, 0.0, 1e-12);  // the corners at x = 0.5 and 0.6 are symmetric about 0.55
  EXPECT_NEAR(wc.penetration(at(Vec2(0.55, 0.2 + 0.05 - d))), d, 1e-12);
  EXPECT_EQ(wc.load(at(Vec2(0.55, 0.2 + 0.05 + 1e-9))).force.norm(), 0.0);
}

TEST(WallContact, AutomaticStiffnessAndDamping) {
  // k = m (2 pi / (20 dt))^2: a mass m on k oscillates with period 20 dt.
  const double m = 15.0, dt = 1e-3, k = mb::automaticContactStiffness(m, dt);
  EXPECT_NEAR(2 * kPi * std::sqrt(m / k), mb::kContactSteps * dt, 1e-15);
  EXPECT_NEAR(mb::contactDamping(1.0, k, m), 2 * std::sqrt(k * m), 1e-9);
}

// The registry makes the contact when the scene gives solids (series
// columns contact_Fx, contact_Fy) and not with wall_contact = false or no
// solids; the automatic stiffness needs the fluid step.
TEST(WallContact, MadeFromTheBodysKeys) {
  auto cols = [](const Built& b) { return b.body->seriesColumns(); };
  auto with = build(barge("passive_solid"), {tankSolid()}, 1e-3);
  EXPECT_EQ(cols(*with).size(), 12u);
  EXPECT_EQ(cols(*with)[9], "contact_Fx");
  EXPECT_EQ(cols(*with)[10], "contact_Fy");
  EXPECT_EQ(cols(*with)[11], "projection_loss");
  std::vector<double> row;
  with->body->appendSeries(row);
  EXPECT_EQ(row.size(), 12u);
  const auto units = with->body->seriesUnits();
  ASSERT_EQ(units.size(), 12u);
  EXPECT_EQ(units[9], "N/m");
  EXPECT_EQ(units[10], "N/m");
  EXPECT_EQ(units[11], "W/m");
  // The stiffness and damping used are among the body's properties (/bodies in the output file).
  const double m = 15.0, k = mb::automaticContactStiffness(m, 1e-3);
  double k_prop = -1, c_prop = -1;
  for (const auto& q : with->body->properties()) {
    if (q.name == "contact_stiffness") k_prop = q.value;
    if (q.name == "contact_damping") c_prop = q.value;
  }
  EXPECT_NEAR(k_prop, k, 1e-9 * k);
  EXPECT_NEAR(c_prop, mb::contactDamping(0.5, k, m), 1e-9 * c_prop);
  // 10: the rigid columns and the passive solid's projection_loss.
  EXPECT_EQ(cols(*build(barge("passive_solid", "wall_contact = false\n"), {tankSolid()}, 1e-3)).size(), 10u);
  EXPECT_EQ(cols(*build(barge("passive_solid"))).size(), 10u);
  EXPECT_THROW(build(barge("passive_solid"), {tankSolid()}, 0.0), std::logic_error);
  EXPECT_NO_THROW(build(barge("passive_solid", "contact_stiffness = 100\n"), {tankSolid()}, 0.0));
  // With springs: Rx Ry Rz are the spring's load, the contact columns come
  // last but for the passive solid's own.
  const auto sc = cols(*build(barge("passive_solid", "springs = 0.35 0 0 0 100 0.25\n"), {tankSolid()}, 1e-3));
  ASSERT_EQ(sc.size(), 15u);
  EXPECT_EQ(sc[9], "Rx");
  EXPECT_EQ(sc[13], "contact_Fy");
}

TEST(WallContact, BadValuesNameKeyAndValue) {
  expectBadValue(barge("passive_solid", "contact_stiffness = -1\n"), "body.b.contact_stiffness", "-1");
  expectBadValue(barge("passive_solid", "contact_damping_ratio = -0.1\n"), "body.b.contact_damping_ratio", "-0.1");
  expectBadValue(barge("passive_solid", "contact_damping_ratio = 11\n"), "body.b.contact_damping_ratio", "11");
}

// Without fluid, each model thrown at 1 m/s against the right wall of an
// open tank (the barge's right edge 0.02 m from it, no gravity, dt = 1e-3 s):
// the outline's penetration stays below the undamped bound v / omega with
// omega = sqrt(2 k / m) (two corners) = 2 pi sqrt 2 / (20 dt), 2.25 mm or
// 0.225 l0 at l0 = 0.01 m: bound 0.25 l0. The normal velocity reverses, the
// body leaves the wall, and the kinetic energy after is below that before.
// Elastic (contact_damping_ratio = 0) the energy is kept to the
// integrator's error over a contact of ~7 steps (bound 5 %; measured
// +0.24 %: the force starts and stops between steps); half-critical,
// the restitution of the spring-dashpot exp(-pi zeta'/sqrt(1 - zeta'^2)),
// zeta' = zeta sqrt 2 for the two corners, is 0.04 before the clamp (a
// contact never pulls) lets some energy back: kinetic energy ratio bound 0.5.
TEST_P(EveryModel, ThrownAgainstTheWallBouncesWithoutGainingEnergy) {
  for (const char* zeta : {"0.5", "0"}) {
    const std::string eom = GetParam() == "equation_of_motion" ? "integrator.scheme = symplectic_euler\n" : "";
    auto b = build("[body.b]\nmodel = " + GetParam() + "\nx = 0.53\ny = 0.30\nwidth = 0.3\nheight = 0.1\n"
                   "density = 500\nvx = 1.0\ncontact_damping_ratio = " + zeta + "\n" + eom,
                   {tankSolid()}, 1e-3);
    const double m = 15.0;
    double worst = 0.0;
    for (int n = 0; n < 100; ++n) {
      stepBody(*b, Vec2::Zero(), n * 1e-3, 1e-3);
      worst = std::max(worst, b->body->state().centre.x() + 0.15 - 0.7);
    }
    const auto& s = b->body->state();
    const double ke0 = 0.5 * m * 1.0, ke1 = 0.5 * m * s.velocity.squaredNorm();
    report(GetParam() + " zeta " + zeta + ": penetration / l0", worst / kL0);
    report(GetParam() + " zeta " + zeta + ": vx after", s.velocity.x());
    report(GetParam() + " zeta " + zeta + ": kinetic energy after / before", ke1 / ke0);
    EXPECT_LT(worst, 0.25 * kL0);
    EXPECT_LT(s.velocity.x(), 0.0);
    EXPECT_LT(s.centre.x() + 0.15, 0.7);  // off the wall again
    EXPECT_NEAR(s.angular_velocity, 0.0, 1e-12);  // the two corners' pushes cancel
    if (std::string(zeta) == "0")
      EXPECT_NEAR(ke1 / ke0, 1.0, 0.05);
    else
      EXPECT_LT(ke1 / ke0, 0.5);
  }
}

// An integrator key is only valid where the model has an integrator.
TEST(Registry, PassiveSolidHasNoIntegratorKeys) {
  EXPECT_THROW(parseBody(barge("passive_solid", "integrator.scheme = rk4\n")), po::unknown_option);
}

/// A body that stays where it was put (the example model of
/// docs/extending.md, reduced): its particles rebuilt from the reference
/// shape at its initial state each step.
class HeldBody final : public mps2d::FloatingBody {
 public:
  HeldBody(std::string name, mb::RigidBody body) : name_(std::move(name)), body_(std::move(body)) {}
  const std::string& name() const override { return name_; }
  std::string model() const override { return "held_in_test"; }
  void beginStep(double) override { body_.newStep(); }
  void endStep(mps2d::BodyStepContext& ctx) override { body_.place(ctx.particles, ctx.dt); }
  const mps2d::RigidState& state() const override { return body_.state(); }
  std::vector<std::string> seriesColumns() const override { return mb::rigidSeriesColumns(mb::Restraints{}, false); }
  void appendSeries(std::vector<double>& row) const override {
    mb::appendRigidSeries(row, body_.state(), mb::Load{}, mb::Restraints{}, std::nullopt);
  }
  void saveState(mps2d::NamedState& out) const override { body_.saveState(out); }
  void restoreState(const mps2d::NamedState& in) override { body_.restoreState(in); }

 private:
  std::string name_;
  mb::RigidBody body_;
};

// A model registered with registerBodyModel is listed after the built-in
// ones, its own key is declared and validated for its bodies only, a scene
// naming it builds and steps it, an unknown model's message names it, and
// it cannot be registered twice. This changes the registry for the rest of
// the process, so it is the file's last test (ctest runs each test in a
// process of its own).
TEST(Registry, RegisteredModelIsListedParsedBuiltAndStepped) {
  const auto before = mb::bodyModelNames();
  int validated = 0, built = 0;
  mb::BodyModel m;
  m.name = "held_in_test";
  m.declare = [](po::options_description& d, const std::string& prefix) {
    mps2d::addOption<double>(d, prefix, "hold_strength", 1.0, "", "a key of this model only");
  };
  m.validate = [&validated](const po::variables_map& vm, const mps2d::OptionSource& src, const std::string& prefix,
                            double) {
    ++validated;
    mps2d::getInRange<double>(vm, src, prefix, "hold_strength", 0.0, 10.0);
  };
  m.build = [&built](const std::string& name, const std::string&, const mb::BodySpec&, mb::RigidBody body,
                     mb::BodyBuildContext& ctx) -> std::unique_ptr<mps2d::FloatingBody> {
    ++built;
    const double rho = ctx.fluid_density;
    mb::addBodyParticles(body, ctx, [&body, rho](std::size_t k) {
      return std::pair{body.layer(k) == 0 ? mps2d::Role::Boundary : mps2d::Role::Dummy, rho};
    });
    mb::pairDummiesWithRing(body, ctx.particles);
    return std::make_unique<HeldBody>(name, std::move(body));
  };
  mb::registerBodyModel(m);

  auto expected = before;
  expected.push_back("held_in_test");
  EXPECT_EQ(mb::bodyModelNames(), expected);
  EXPECT_THROW(mb::registerBodyModel(m), std::invalid_argument);
  EXPECT_EQ(mb::bodyModelNames(), expected);

  EXPECT_EQ(buildAndStepOnce(stillWaterWithBarge("held_in_test") + "hold_strength = 2\n"), "held_in_test");
  EXPECT_GE(validated, 1);
  EXPECT_EQ(built, 1);
  // Its own key is checked by its validate, and belongs to it alone.
  EXPECT_THROW(mps2d::parseScene(stillWaterWithBarge("held_in_test") + "hold_strength = 20\n", "s.ini"),
               mps2d::InputError);
  try {
    mps2d::parseScene(stillWaterWithBarge("passive_solid") + "hold_strength = 2\n", "s.ini");
    ADD_FAILURE() << "a passive_solid body accepted held_in_test's key";
  } catch (const mps2d::InputError& e) {
    const std::string msg = e.what();
    std::cout << "[message] " << msg << "\n";
    EXPECT_NE(msg.find("body.barge.hold_strength"), std::string::npos) << msg;
    EXPECT_NE(msg.find("held_in_test"), std::string::npos) << msg;  // the model that has the key
  }
  // The unknown-model message now lists it too.
  try {
    mps2d::parseScene(stillWaterWithBarge("floaty"), "s.ini");
    ADD_FAILURE() << "no error for model = floaty";
  } catch (const mps2d::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("held_in_test"), std::string::npos) << e.what();
  }
}

}  // namespace
