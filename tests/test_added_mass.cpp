// The added-mass correction of the equation-of-motion body
// (bodies/equation_of_motion.hpp): (M + M_a) a = F + m g + F_r + M_a a^n.
//
// The toy: a body on a spring in a "fluid" whose force is the staggered
// coupling's, F^n = -m_a a^n (the fluid's answer to the previous step's
// acceleration, a^n the mean acceleration over that step). The exact motion
// is that of (m + m_a) x'' + k x = 0. Without the correction the step error
// grows by -m_a/m and the run diverges for m_a > m; with it the factor is
// (M_a - m_a)/(m + M_a): stable for M_a > (m_a - m)/2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "bodies/equation_of_motion.hpp"
#include "bodies/restraints.hpp"
#include "bodies/rigid_body.hpp"
#include "integrators/registry.hpp"

namespace mb = mps2d::bodies;
namespace fs = std::filesystem;
using mps2d::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kL0 = 0.02;

const std::vector<std::string> kSchemes = {"symplectic_euler", "rk4", "cvode_adams", "cvode_bdf"};

struct Toy {
  mps2d::Particles p;
  std::unique_ptr<mb::EquationOfMotionBody> body;
};

/// A 0.2 x 0.1 m body of mass `m` [kg/m] at (0.5, 0.5), on a vertical spring
/// of stiffness k whose rest length holds it at y = 0.5 (no gravity), sway
/// and roll locked; released at rest at y = 0.5 + x0. Or (hinged) a
/// pendulum: the same body hinged 0.3 m above its centre.
Toy makeToy(double m, double k, double x0, const std::string& scheme, bool hinged = false) {
  mb::RectangleSpec spec;
  spec.centre = Vec2(0.5, hinged ? 0.5 : 0.5 + x0);
  spec.width = 0.2;
  spec.height = 0.1;
  spec.density = m / (spec.width * spec.height);
  spec.angle = hinged ? x0 : 0.0;
  mb::RigidBody rb(spec, kL0);
  Toy t;
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < rb.referenceShape().size(); ++i)
    idx.push_back(t.p.add(mps2d::Kind::Body, mps2d::Role::Dummy, rb.positionOf(i, rb.state()), Vec2::Zero(), 1000, 0));
  rb.setParticles(idx);
  mb::ConstraintSpec cs;
  mb::Restraints r;
  if (hinged) {
    cs.hinge = Vec2(0.5, 0.8);
    // The centre of a hinged body starts on its arm: angle x0 about the hinge.
    rb.state().centre = Vec2(0.5 + 0.3 * std::sin(x0), 0.8 - 0.3 * std::cos(x0));
    rb.newStep();
  } else {
    cs.lock_x = cs.lock_rotation = true;
    r.add(std::make_unique<mb::LinearSpring>(mb::SpringSpec{Vec2(0.5, 0.0), Vec2(0.0, 0.0), k, 0.5}));
  }
  mps2d::integrators::IntegratorOptions io;
  io.scheme = scheme;
  io.rtol = 1e-9;
  io.atol = 1e-12;
  t.body = std::make_unique<mb::EquationOfMotionBody>("toy", std::move(rb), cs, std::move(r),
                                                      mps2d::integrators::makeIntegrator(io),
                                                      mb::HullPressureSettings{});
  return t;
}

struct ToyRun {
  double max_error = 0.0;  ///< max |q - q_exact| / |q0| over the run
  double max_amp = 0.0;    ///< max |q| / |q0|
};

/// Steps the toy with the staggered fluid force -m_a a^n (heave) or the
/// fluid moment -I_a alpha^n (hinged), against the exact solution
/// q0 cos(w t), w^2 = k / (m + m_a) (or m g d / (I_h + I_a)).
/// With `sigma` the exact solution is q0 exp(sigma t) cos(w t).
ToyRun runToy(Toy& toy, double fluid_added, double q0, double w, double dt, double duration, bool hinged,
              const Vec2& g = Vec2::Zero(), double sigma = 0.0) {
  ToyRun out;
  double a_prev = 0.0;
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int s = 0; s < n; ++s) {
    const double t0 = s * dt, t1 = (s + 1) * dt;
    toy.body->beginStep(t0);
    mb::Load hydro;
    if (hinged)
      hydro.moment = -fluid_added * a_prev;
    else
      hydro.force = Vec2(0.0, -fluid_added * a_prev);
    toy.body->advance(hydro, g, t0, t1);
    const auto& st = toy.body->body().state();
    const auto& s0 = toy.body->body().state0();
    a_prev = hinged ? (st.angular_velocity - s0.angular_velocity) / dt : (st.velocity.y() - s0.velocity.y()) / dt;
    const double q = hinged ? st.angle : st.centre.y() - 0.5;
    if (!std::isfinite(q)) {
      out.max_amp = out.max_error = INFINITY;
      return out;
    }
    out.max_amp = std::max(out.max_amp, std::abs(q / q0));
    out.max_error =
        std::max(out.max_error, std::abs(q - q0 * std::exp(sigma * t1) * std::cos(w * t1)) / std::abs(q0));
    if (out.max_amp > 1e6) return out;  // diverged; no need to overflow
  }
  return out;
}

// m = 1 kg/m, m_a = 4 kg/m (m_a/m = 4: well past the staggered limit),
// k such that the true period is 1 s.
constexpr double kM = 1.0, kMa = 4.0, kX0 = 0.01, kDt = 1e-3;
const double kW = 2 * kPi / 1.0, kK = (kM + kMa) * kW * kW;

TEST(AddedMassToy, StaggeredSchemeDivergesForALightBody) {
  for (const auto& s : kSchemes) {
    Toy toy = makeToy(kM, kK, kX0, s);
    const ToyRun r = runToy(toy, kMa, kX0, kW, kDt, 1.0, false);
    EXPECT_GT(r.max_amp, 1e3) << s << ": m_a/m = 4 without the correction must blow up";
  }
  // And a heavy body (m_a/m = 0.8) does not: the limit is m_a = m.
  Toy heavy = makeToy(5.0, (5.0 + kMa) * kW * kW, kX0, "rk4");
  EXPECT_LT(runToy(heavy, kMa, kX0, kW, kDt, 3.0, false).max_amp, 1.05);
}

TEST(AddedMassToy, CorrectionFollowsTheAnalyticSolution) {
  // M_a exact, half, double: all above (m_a - m)/2 = 1.5 kg/m. An exact M_a
  // cancels the lag: only the integrator's error is left. An inexact one
  // leaves (M_a - m_a)(a^{n+1} - a^n) ~ (M_a - m_a) dt x''' = -(M_a - m_a) dt
  // w^2 x' on the left: a damping of rate
  //   sigma = (M_a - m_a) dt w^2 / (2 (m + m_a)),
  // negative damping (growth) when M_a over-estimates m_a, decay when it
  // under-estimates it. The exact solution is then x0 exp(sigma t) cos(w t).
  for (const double Ma : {kMa, 0.5 * kMa, 2.0 * kMa})
    for (const auto& s : kSchemes) {
      Toy toy = makeToy(kM, kK, kX0, s);
      toy.body->setAddedMass({0.0, Ma, 0.0});
      const double sigma = (Ma - kMa) * kDt * kW * kW / (2 * (kM + kMa));
      const ToyRun r = runToy(toy, kMa, kX0, kW, kDt, 3.0, false, Vec2::Zero(), sigma);
      EXPECT_LT(r.max_error, 0.005) << s << " M_a = " << Ma;
      // And the damping is really there (not within the tolerance of zero):
      // over 3 s, exp(3 sigma) = 1.048 for M_a = 8, 0.976 for M_a = 2.
      if (Ma > kMa) {
        EXPECT_GT(r.max_amp, 1.04) << s;
      }
      if (Ma < kMa) {
        EXPECT_LT(r.max_amp, 1.0 + 1e-3) << s;
      }
    }
}

TEST(AddedMassToy, TooSmallAnEstimateStillDiverges) {
  // M_a = 1 < (m_a - m)/2 = 1.5: |(M_a - m_a)/(m + M_a)| = 1.5 > 1.
  Toy toy = makeToy(kM, kK, kX0, "rk4");
  toy.body->setAddedMass({0.0, 1.0, 0.0});
  EXPECT_GT(runToy(toy, kMa, kX0, kW, kDt, 1.0, false).max_amp, 1e3);
  // M_a = 2 > 1.5: factor 2/3, stable.
  Toy ok = makeToy(kM, kK, kX0, "rk4");
  ok.body->setAddedMass({0.0, 2.0, 0.0});
  EXPECT_LT(runToy(ok, kMa, kX0, kW, kDt, 3.0, false).max_amp, 1.05);
}

TEST(AddedMassToy, HingedBodyInRoll) {
  // A pendulum: the body (m = 1 kg/m) hinged d = 0.3 m above its centre,
  // fluid moment -I_a alpha^n with I_a = 4 I_h. Exact small-angle motion:
  // (I_h + I_a) theta'' + m g d theta = 0.
  const double d = 0.3, g = 9.81, theta0 = 0.01;
  for (const auto& s : kSchemes) {
    Toy toy = makeToy(kM, 0.0, theta0, s, true);
    const double I_h = toy.body->body().inertia() + kM * d * d, I_a = 4.0 * I_h;
    const double w = std::sqrt(kM * g * d / (I_h + I_a));
    const ToyRun off = runToy(toy, I_a, theta0, w, kDt, 1.0, true, Vec2(0, -g));
    EXPECT_GT(off.max_amp, 1e3) << s;
    Toy on = makeToy(kM, 0.0, theta0, s, true);
    on.body->setAddedMass({0.0, 0.0, I_a});
    const ToyRun r = runToy(on, I_a, theta0, w, kDt, 2 * kPi / w, true, Vec2(0, -g));
    EXPECT_LT(r.max_error, 0.01) << s;  // small-angle error (theta0^2/16) and the integrator's
  }
}

TEST(AddedMassToy, SteadyStateIsUnchangedBitForBit) {
  // A body whose fluid force balances its weight stays exactly where it is,
  // with and without the correction, under every integrator: M_a a^n = 0
  // there and F + m g = 0 is the same equilibrium.
  const Vec2 g(0, -9.81);
  for (const auto& s : kSchemes)
    for (const bool on : {false, true}) {
      Toy toy = makeToy(kM, 0.0, 0.0, s);
      // k = 0: the spring exerts nothing.
      if (on) toy.body->setAddedMass(mb::addedMassEstimate(toy.body->body().spec(), 1000.0));
      const auto start = toy.body->body().state();
      for (int k = 0; k < 200; ++k) {
        toy.body->beginStep(k * kDt);
        mb::Load hydro;
        hydro.force = -toy.body->body().mass() * g;
        toy.body->advance(hydro, g, k * kDt, (k + 1) * kDt);
      }
      const auto& st = toy.body->body().state();
      EXPECT_EQ(st.centre.x(), start.centre.x()) << s << " " << on;
      EXPECT_EQ(st.centre.y(), start.centre.y()) << s << " " << on;
      EXPECT_EQ(st.velocity.y(), 0.0) << s << " " << on;
      EXPECT_EQ(st.angle, start.angle) << s << " " << on;
      EXPECT_EQ(toy.body->lastAcceleration().norm(), 0.0) << s << " " << on;
    }
}

TEST(AddedMassToy, LocksHoldWithTheCorrection) {
  // A rotated body (off-diagonal world M_a) with x locked: the lateral
  // force and the heave-sway coupling of M_a must not move x.
  for (const auto& s : kSchemes) {
    Toy toy = makeToy(kM, kK, kX0, s);
    toy.body->setAddedMass({3.0, 4.0, 0.5});
    for (int k = 0; k < 100; ++k) {
      toy.body->beginStep(k * kDt);
      mb::Load hydro;
      hydro.force = Vec2(5.0, -1.0);
      hydro.moment = 0.3;
      toy.body->advance(hydro, Vec2::Zero(), k * kDt, (k + 1) * kDt);
    }
    EXPECT_EQ(toy.body->body().state().centre.x(), 0.5) << s;
    EXPECT_EQ(toy.body->body().state().angle, 0.0) << s;
    EXPECT_NE(toy.body->body().state().centre.y(), 0.5 + kX0) << s;  // heave is free
  }
}

TEST(AddedMassToy, CheckpointCarriesTheLastAcceleration) {
  // a^n is state: a run restored mid-way must continue as the one that was
  // not stopped.
  Toy a = makeToy(kM, kK, kX0, "rk4"), b = makeToy(kM, kK, kX0, "rk4");
  a.body->setAddedMass({0.0, kMa, 0.0});
  b.body->setAddedMass({0.0, kMa, 0.0});
  runToy(a, kMa, kX0, kW, kDt, 0.05, false);
  mps2d::NamedState st;
  a.body->saveState(st);
  b.body->restoreState(st);
  EXPECT_EQ(b.body->lastAcceleration(), a.body->lastAcceleration());
  EXPECT_NE(a.body->lastAcceleration().norm(), 0.0);
  // Without the correction the state has no a^n field, and a state that has
  // one is refused by name.
  Toy c = makeToy(kM, kK, kX0, "rk4");
  mps2d::NamedState plain;
  c.body->saveState(plain);
  EXPECT_FALSE(plain.has("added_mass_accel"));
  EXPECT_EQ(plain.fields().size() + 1, st.fields().size());
  try {
    c.body->restoreState(st);
    ADD_FAILURE() << "a state with an added-mass field restored into a body without one";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("field 'added_mass_accel' (3 values) is not carried"), std::string::npos)
        << e.what();
  }
}

TEST(AddedMass, EstimateOfARectangle) {
  mb::RectangleSpec r;
  r.width = 0.3;
  r.height = 0.1;
  r.density = 500;
  const auto ma = mb::addedMassEstimate(r, 1000);
  EXPECT_NEAR(ma.heave, 1000 * kPi * 0.09 / 4, 1e-12);  // 70.7 kg/m for the barge of data/oscillating_tank.ini
  EXPECT_NEAR(ma.sway, 1000 * kPi * 0.01 / 4, 1e-12);
  EXPECT_NEAR(ma.roll, 1000 * kPi * std::pow(0.3, 4) / 128, 1e-12);
  r.width = 0.1;  // a tall body: roll from its height
  r.height = 0.3;
  EXPECT_NEAR(mb::addedMassEstimate(r, 1000).roll, 1000 * kPi * std::pow(0.3, 4) / 128, 1e-12);
  r.density = 50;  // no dependence on the density
  EXPECT_EQ(mb::addedMassEstimate(r, 1000).sway, 1000 * kPi * 0.09 / 4);
}

TEST(AddedMass, SetterRefusesNegativeValues) {
  Toy toy = makeToy(kM, kK, kX0, "rk4");
  EXPECT_THROW(toy.body->setAddedMass({-1.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(toy.body->setAddedMass({0.0, NAN, 0.0}), std::invalid_argument);
  EXPECT_FALSE(toy.body->addedMass().any());
}

// ---- A coupled run (about 2 s): the tethered submerged box of
// studies/added_mass_limit.cpp (--case submerged) at density ratio 0.1,
// m = 2 kg/m against a heave added mass of about 31 kg/m or more.

std::string submergedScene(double ratio, const std::string& added_mass, double end_time, double vy) {
  const double stretch = (1.0 - ratio) * 1000.0 * 9.81 * 0.2 * 0.1 / 2000.0;
  std::ostringstream s;
  s.precision(17);
  s << "[domain]\nl0 = 0.02\n[fluid]\ndensity = 1000\nviscosity = 1e-6\n[time]\nend_time = " << end_time
    << "\ndt = 2e-3\n[output]\nsnapshot_interval = 0\nstem = sub\n"
    << "[tank.main]\nx = 0\ny = 0\nwidth = 0.6\nheight = 0.6\n[water.main]\nx = 0\ny = 0\nwidth = 0.6\nheight = 0.4\n"
    << "[body.box]\nmodel = equation_of_motion\nx = 0.3\ny = 0.21\nwidth = 0.2\nheight = 0.1\ndensity = "
    << 1000 * ratio << "\nvy = " << vy << "\nsprings = 0.3 0 0 -0.05 2000 " << 0.16 - stretch << "\nadded_mass = " << added_mass
    << "\n";
  return s.str();
}

struct Coupled {
  bool completed = false;
  std::string failure;
  double max_dev = 0.0, mean_y = 0.0;  // max |y - y0|, mean y over the second half
};

Coupled runCoupled(double ratio, const std::string& added_mass, double end_time, double vy = 0.1) {
  const auto d = mps2d::parseScene(submergedScene(ratio, added_mass, end_time, vy), "test_added_mass");
  Coupled c;
  std::vector<double> ys;
  mps2d::RunControl ctl;
  ctl.on_step = [&](const mps2d::Simulation& sim, const mps2d::StepReport&) {
    ys.push_back(sim.bodies().front()->state().centre.y());
  };
  const fs::path out = fs::temp_directory_path() / ("test_added_mass_run_" + std::to_string(::getpid()));
  const auto sum = mps2d::runScene(d, out, ctl);
  fs::remove_all(out);
  c.completed = sum.completed;
  c.failure = sum.failure;
  for (double y : ys) c.max_dev = std::max(c.max_dev, std::abs(y - 0.21));
  for (std::size_t k = ys.size() / 2; k < ys.size(); ++k) c.mean_y += ys[k] / double(ys.size() - ys.size() / 2);
  return c;
}

TEST(AddedMassCoupled, LightSubmergedBodyDivergesWithoutAndHoldsWith) {
  const Coupled off = runCoupled(0.1, "off", 0.1);
  EXPECT_FALSE(off.completed) << "the staggered coupling at m_a/m > 15 should have diverged";
  const Coupled on = runCoupled(0.1, "estimate", 0.3);
  EXPECT_TRUE(on.completed) << on.failure;
  // Released at 0.1 m/s: an amplitude of v / w, w^2 = k / (m + m_a), about
  // 13 mm for m_a = 31 kg/m; the MPS fluid damps it further. One l0 is far
  // above that and far below what a diverging run does.
  EXPECT_LT(on.max_dev, 0.02);
}

TEST(AddedMassCoupled, EquilibriumKeptWhereBothAreStable) {
  // r = 0.5, released at rest at its equilibrium: stable either way, and the
  // correction adds no offset (its lag term vanishes at rest). Measured over
  // 0.3 s: max |y - y0| 0.18 mm with it, 2.8 mm without (the MPS start-up
  // transient rings the uncorrected body in its ~0.9 s heave mode, which
  // the correction's larger inertia barely lets it start). Tolerance l0/20.
  const Coupled off = runCoupled(0.5, "off", 0.3, 0.0), on = runCoupled(0.5, "estimate", 0.3, 0.0);
  ASSERT_TRUE(off.completed && on.completed) << off.failure << on.failure;
  std::cout << "[measured] max |y - y0| off " << off.max_dev << " m, on " << on.max_dev << " m\n";
  EXPECT_LT(on.max_dev, 0.001);
  EXPECT_LT(off.max_dev, 0.005);
}

// ---- The option body.NAME.added_mass

struct Result {
  int code = -1;
  std::string err;
};

Result runMps2d(const fs::path& dir, const std::string& args) {
  const fs::path err = dir.string() + ".stderr";
  const std::string cmd = "cd '" + dir.string() + "' && '" MPS2D_BINARY "' " + args + " >/dev/null 2>'" +
                          err.string() + "' </dev/null";
  const int st = std::system(cmd.c_str());
  Result r;
  r.code = (st != -1 && WIFEXITED(st)) ? WEXITSTATUS(st) : -1;
  std::ifstream in(err);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  fs::remove(err);
  return r;
}

TEST(AddedMassOption, BadValuesAreRefusedNamingTheKey) {
  const fs::path dir = fs::temp_directory_path() / ("test_added_mass_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string scene = "'" MPS2D_SOURCE_DIR "/data/oscillating_tank.ini' --set body.barge.model=equation_of_motion";
  for (const std::string v : {"bogus", "-1", "nan", "inf", "101", "1.5x", "", "Estimate"}) {
    const Result r = runMps2d(dir, "run " + scene + " -o out --set 'body.barge.added_mass=" + v + "'");
    EXPECT_EQ(r.code, 2) << "'" << v << "': " << r.err;
    EXPECT_NE(r.err.find("body.barge.added_mass"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << "'" << v << "' wrote output";
  }
  // The passive solid has no such key: an unknown key is an error too.
  const Result p = runMps2d(dir, "run '" MPS2D_SOURCE_DIR
                                 "/data/oscillating_tank.ini' -o out --set body.barge.added_mass=estimate");
  EXPECT_EQ(p.code, 2) << p.err;
  EXPECT_NE(p.err.find("added_mass"), std::string::npos) << p.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(AddedMassOption, ParsesOffEstimateAndFactors) {
  const mps2d::OptionSource src;
  EXPECT_EQ(mb::parseAddedMassFactor("off", src, "k"), 0.0);
  EXPECT_EQ(mb::parseAddedMassFactor("estimate", src, "k"), 1.0);
  EXPECT_EQ(mb::parseAddedMassFactor("0.25", src, "k"), 0.25);
  EXPECT_EQ(mb::parseAddedMassFactor("0", src, "k"), 0.0);
  EXPECT_THROW(mb::parseAddedMassFactor("-0.5", src, "k"), mps2d::InputError);
}

}  // namespace
