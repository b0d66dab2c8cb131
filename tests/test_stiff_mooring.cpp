// Stiff moorings: springs whose natural period is far below the
// fluid step. The explicit schemes' stiffness check (explicit_schemes.hpp:
// sub-step <= 0.8 x the linear stability limit, or a clean failure), CVODE
// BDF at the fluid step against the exact spring-mass-damper solution under
// a force frozen over each fluid step, and CVODE's step reuse (same
// accuracy, carried state restored bit for bit).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "bodies/equation_of_motion.hpp"
#include "integrators/cvode_integrator.hpp"
#include "integrators/explicit_schemes.hpp"
#include "integrators/registry.hpp"

namespace mi = mps2d::integrators;
using Eigen::VectorXd;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 1e-3;  // the fluid step
// The barge of data/stiff_mooring.ini: 15 kg/m, heave period dt / 20.
constexpr double kMass = 15.0;
constexpr double kOmega = 2.0 * kPi / (kDt / 20.0);
constexpr double kStiff = kMass * kOmega * kOmega;

void report(const std::string& what, double value) { std::cout << "[measured] " << what << " = " << value << '\n'; }

VectorXd state(double q, double v) {
  VectorXd y(2);
  y << q, v;
  return y;
}

/// m q'' = F - k q - c q'.
mi::Rhs mooring(double k, double c, double F = 0.0) {
  return [k, c, F](double, const VectorXd& y, VectorXd& yd) {
    yd[0] = y[1];
    yd[1] = (F - k * y[0] - c * y[1]) / kMass;
  };
}

mi::IntegratorOptions options(const std::string& scheme) {
  mi::IntegratorOptions o;
  o.scheme = scheme;
  o.max_substep = kDt;
  return o;
}

// ------------------------------------------------------ explicit sub-steps

// Undamped: the linear stability limits are h omega = 2 (symplectic Euler,
// |trace G| <= 2) and 2 sqrt 2 (RK4 on the imaginary axis), so the rule asks
// for ceil(dt omega / (0.8 x limit)) sub-steps: 79 and 56.
TEST(StiffnessCheck, SubstepCountFollowsTheSpringsStabilityLimit) {
  const struct {
    const char* scheme;
    double limit;  // h omega
  } cases[] = {{"symplectic_euler", 2.0}, {"rk4", 2.0 * std::sqrt(2.0)}};
  for (const auto& c : cases) {
    mi::SymplecticEuler se(kDt, mi::StiffnessCheck::Substep);
    mi::Rk4 rk(kDt, mi::StiffnessCheck::Substep);
    mi::SubSteppingIntegrator& integ = std::string(c.scheme) == "rk4" ? static_cast<mi::SubSteppingIntegrator&>(rk)
                                                                       : static_cast<mi::SubSteppingIntegrator&>(se);
    VectorXd y = state(1e-9, 0.0);
    const auto f = mooring(kStiff, 0.0);
    const int n_steps = 20;
    double max_q = 0.0;
    for (int k = 0; k < n_steps; ++k) {
      integ.advance(f, k * kDt, (k + 1) * kDt, y);
      max_q = std::max(max_q, std::abs(y[0]));
    }
    const long expected = static_cast<long>(std::ceil(kDt * kOmega / (mi::kStabilityMargin * c.limit)));
    report(std::string(c.scheme) + " sub-steps per fluid step (T = dt/20)", double(integ.lastSubsteps()));
    report(std::string(c.scheme) + " max |q| / amplitude over 20 fluid steps", max_q / 1e-9);
    // The limit from the finite-difference Jacobian and the bisection: to
    // 1e-5 relative (J is exact to ~1e-8 here, the bisection to 2^-50).
    EXPECT_NEAR(integ.lastStabilityLimit() * kOmega, c.limit, 1e-5 * c.limit) << c.scheme;
    EXPECT_EQ(integ.lastSubsteps(), expected) << c.scheme;
    EXPECT_EQ(integ.stats().steps, expected * n_steps) << c.scheme;
    // One Jacobian (1 + 2 x 2 evaluations) per advance on top of the scheme's.
    EXPECT_EQ(integ.stats().jacobian_evals, n_steps) << c.scheme;
    EXPECT_EQ(integ.stats().rhs_evals, n_steps * (5 + expected * (std::string(c.scheme) == "rk4" ? 4 : 1)))
        << c.scheme;
    // Stable, not accurate (the rule is about stability; at h omega = 1.6 or
    // 2.26 the phase is lost within a period): symplectic Euler keeps its
    // modified energy, so |q| <= A / sqrt(1 - (h omega / 2)^2) = A / 0.6;
    // RK4 has |R(i h omega)| < 1 and only decays.
    EXPECT_LT(max_q, (std::string(c.scheme) == "rk4" ? 1.0 + 1e-12 : 1.0 / 0.6 + 1e-6) * 1e-9) << c.scheme;
  }
  // Without the check, at the fluid step, both blow up.
  for (const std::string scheme : {"symplectic_euler", "rk4"}) {
    auto o = options(scheme);
    o.stiffness_check = "off";
    auto integ = mi::makeIntegrator(o);
    VectorXd y = state(1e-9, 0.0);
    for (int k = 0; k < 20; ++k) integ->advance(mooring(kStiff, 0.0), k * kDt, (k + 1) * kDt, y);
    report(scheme + " unchecked |q| / amplitude after 20 fluid steps", std::abs(y[0]) / 1e-9);
    EXPECT_FALSE(std::abs(y[0]) < 1e3 * 1e-9) << scheme;
  }
}

TEST(StiffnessCheck, FailModeNamesTheLimitAndTheFixes) {
  mi::Rk4 rk(kDt, mi::StiffnessCheck::Fail);
  VectorXd y = state(1e-9, 0.0);
  try {
    rk.advance(mooring(kStiff, 0.0), 0.0, kDt, y);
    FAIL() << "rk4 at h omega = 126 was accepted";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    std::cout << "[measured] diagnostic: " << msg << '\n';
    // The natural period 5e-5 s and the stable limit 2 sqrt 2 / omega = 2.25e-5 s.
    EXPECT_NE(msg.find("natural period 2 pi/|lambda| = 5e-05 s"), std::string::npos) << msg;
    EXPECT_NE(msg.find("sub-steps up to 2.251e-05 s"), std::string::npos) << msg;
    EXPECT_NE(msg.find("stiffness_check = substep"), std::string::npos) << msg;
  }
  EXPECT_EQ(rk.stats().steps, 0);
  // The same spring at a stable max_substep passes the check untouched.
  mi::Rk4 ok(1e-5, mi::StiffnessCheck::Fail);
  ok.advance(mooring(kStiff, 0.0), 0.0, kDt, y);
  EXPECT_EQ(ok.lastSubsteps(), 100);
}

TEST(StiffnessCheck, AutomaticSubstepsAreCapped) {
  mi::SymplecticEuler se(kDt, mi::StiffnessCheck::Substep);
  VectorXd y = state(1e-9, 0.0);
  // omega = 1e10 1/s: 6e6 sub-steps, beyond kMaxAutoSubsteps.
  EXPECT_THROW(se.advance(mooring(kMass * 1e20, 0.0), 0.0, kDt, y), std::runtime_error);
  EXPECT_EQ(y, state(1e-9, 0.0));
}

TEST(StiffnessCheck, AGrowingModeIsNotMistakenForInstability) {
  // k < 0 (a compressed bar's transverse stiffness): the exact solution
  // grows like exp(t sqrt(|k|/m)); the check must not refuse any step.
  for (auto check : {mi::StiffnessCheck::Fail, mi::StiffnessCheck::Substep}) {
    mi::Rk4 rk(kDt, check);
    mi::SymplecticEuler se(kDt, check);
    VectorXd y = state(1e-3, 0.0), z = y;
    EXPECT_NO_THROW(rk.advance(mooring(-kMass * 100.0, 0.0), 0.0, kDt, y));
    EXPECT_NO_THROW(se.advance(mooring(-kMass * 100.0, 0.0), 0.0, kDt, z));
    EXPECT_EQ(rk.lastSubsteps(), 1);
    EXPECT_EQ(se.lastSubsteps(), 1);
  }
}

// --------------------------------------------------- CVODE BDF, stiff spring

/// Exact critically damped response (c = 2 m omega) over one fluid step with
/// the force F frozen: u = q - F/k, u(t) = (u0 + (v0 + omega u0) t) e^{-omega t}.
void exactCritical(double F, double h, double& q, double& v) {
  const double u0 = q - F / kStiff, v0 = v, e = std::exp(-kOmega * h);
  q = F / kStiff + (u0 + (v0 + kOmega * u0) * h) * e;
  v = (v0 - kOmega * (v0 + kOmega * u0) * h) * e;
}

struct MooringRun {  // max over the fluid steps
  double max_err = 0, amplitude = 0;
  long steps = 0;
};

/// 1 s of fluid steps under F_n = 150 + 30 sin(2 pi t_n) N/m (the barge's
/// weight and a wave-like load), frozen over each step.
MooringRun runCritical(mi::OdeIntegrator& integ) {
  const double c = 2.0 * kMass * kOmega;
  double q = 150.0 / kStiff, v = 0.0;
  VectorXd y = state(q, v);
  MooringRun r;
  for (int n = 0; n < 1000; ++n) {
    const double F = 150.0 + 30.0 * std::sin(2.0 * kPi * n * kDt);
    integ.advance(mooring(kStiff, c, F), n * kDt, (n + 1) * kDt, y);
    exactCritical(F, kDt, q, v);
    r.max_err = std::max(r.max_err, std::abs(y[0] - q));
    r.amplitude = std::max(r.amplitude, std::abs(q));
  }
  r.steps = integ.stats().steps;
  return r;
}

mi::IntegratorOptions bdfOptions(bool reuse) {
  auto o = options("cvode_bdf");
  // Displacements are O(1e-9 m), velocities O(1e-6 m/s): atol below both.
  o.rtol = 1e-4;
  o.atol = 1e-15;
  o.reuse_step = reuse;
  return o;
}

// Measured (1000 fluid steps, atol 1e-12 = 1e-3 of the displacement):
//   rtol 1e-2: 53 internal steps per fluid step (reuse 60), error 9e-9
//   rtol 1e-3: 65 (reuse 73), error 9e-9;  rk4 auto: 57 sub-steps, 7e-16.
// So BDF does not stay at the fluid step: after every restart (order 1, a
// fresh initial step) the error test on the velocity's transient, set off
// by the jump of the frozen force, makes it climb from a tiny first step.
// It is stable and accurate at any rtol, which is what is asserted; the
// step count is bounded to catch a regression, not claimed small.
TEST(StiffMooringBdf, AccurateAgainstTheExactSolutionAtEveryStepReuse) {
  for (double rtol : {1e-2, 1e-3})
    for (bool reuse : {false, true}) {
      auto o = bdfOptions(reuse);
      o.rtol = rtol;
      o.atol = 1e-12;
      auto bdf = mi::makeIntegrator(o);
      const MooringRun r = runCritical(*bdf);
      const std::string tag = "cvode_bdf rtol " + std::to_string(rtol) + (reuse ? " reuse" : "");
      report(tag + " max |q - exact| / max |q|", r.max_err / r.amplitude);
      report(tag + " internal steps per fluid step", double(r.steps) / 1000.0);
      std::cout << "[measured] " << tag << ": " << bdf->stats().summary() << '\n';
      EXPECT_LT(r.max_err, 1e-7 * r.amplitude) << tag;
      EXPECT_LT(r.steps, 100L * 1000) << tag;
    }
  mi::Rk4 rk(kDt, mi::StiffnessCheck::Substep);
  const MooringRun r = runCritical(rk);
  report("rk4 auto sub-steps per fluid step", double(r.steps) / 1000.0);
  report("rk4 auto max |q - exact| / max |q|", r.max_err / r.amplitude);
  // Critically damped: eigenvalue -omega (double), RK4's real-axis limit
  // 2.785 / omega, so ceil(126 / (0.8 x 2.785)) = 57 sub-steps.
  EXPECT_EQ(r.steps, 57L * 1000);
  EXPECT_LT(r.max_err, 1e-6 * r.amplitude);
}

// ------------------------------------------------------------- step reuse

TEST(CvodeStepReuse, SameAccuracyOnASmoothSpring) {
  // The test_integrators spring (omega = 2 pi, 500 fluid steps of 1e-2 s).
  const double w = 2.0 * kPi;
  const mi::Rhs f = [w](double, const VectorXd& y, VectorXd& yd) {
    yd[0] = y[1];
    yd[1] = -w * w * y[0];
  };
  for (const std::string scheme : {"cvode_bdf", "cvode_adams"}) {
    double err[2] = {0, 0};
    long steps[2] = {0, 0};
    for (int reuse = 0; reuse < 2; ++reuse) {
      auto o = options(scheme);
      o.reuse_step = reuse == 1;
      auto integ = mi::makeIntegrator(o);
      VectorXd y = state(1.0, 0.0);
      for (int n = 0; n < 500; ++n) {
        integ->advance(f, n * 1e-2, (n + 1) * 1e-2, y);
        err[reuse] = std::max(err[reuse], std::abs(y[0] - std::cos(w * (n + 1) * 1e-2)));
      }
      steps[reuse] = integ->stats().steps;
    }
    report(scheme + " max error without reuse", err[0]);
    report(scheme + " max error with reuse", err[1]);
    report(scheme + " steps without reuse", double(steps[0]));
    report(scheme + " steps with reuse", double(steps[1]));
    // Measured 7.3e-4 / 7.2e-4 (BDF), 2.4e-4 / 6.4e-4 (Adams) with 6713 /
    // 7183 and 4030 / 4518 steps: reuse costs more steps (the reused step,
    // taken at a high order, fails the order-1 error test after the
    // restart) and keeps the accuracy of 500 restarts at rtol 1e-6 on a
    // unit amplitude, below 1e-3.
    EXPECT_LT(err[0], 1e-3) << scheme;
    EXPECT_LT(err[1], 1e-3) << scheme;
    EXPECT_NE(steps[1], steps[0]) << scheme << ": reuse_step changed nothing";
  }
}

TEST(CvodeStepReuse, CarriedStateRestoresBitForBit) {
  const double c = 2.0 * kMass * kOmega;
  for (bool reuse : {true, false}) {
    auto o = bdfOptions(reuse);
    mi::CvodeIntegrator a(mi::CvodeMethod::Bdf, {o.rtol, o.atol, o.max_steps, o.reuse_step});
    mi::CvodeIntegrator b(mi::CvodeMethod::Bdf, {o.rtol, o.atol, o.max_steps, o.reuse_step});
    mi::CvodeIntegrator fresh(mi::CvodeMethod::Bdf, {o.rtol, o.atol, o.max_steps, o.reuse_step});
    auto force = [](int n) { return 150.0 + 30.0 * std::sin(2.0 * kPi * n * kDt); };
    VectorXd y = state(150.0 / kStiff, 0.0);
    for (int n = 0; n < 20; ++n) a.advance(mooring(kStiff, c, force(n)), n * kDt, (n + 1) * kDt, y);
    mps2d::NamedState saved;
    a.saveState(saved);
    ASSERT_EQ(saved.fields().size(), 6u);  // five counters and the step size
    EXPECT_GT(saved.scalar("integrator.next_step"), 0.0);
    b.restoreState(saved);
    VectorXd ya = y, yb = y, yf = y;
    for (int n = 20; n < 40; ++n) {
      const auto f = mooring(kStiff, c, force(n));
      a.advance(f, n * kDt, (n + 1) * kDt, ya);
      b.advance(f, n * kDt, (n + 1) * kDt, yb);
      fresh.advance(f, n * kDt, (n + 1) * kDt, yf);
    }
    // Bit for bit: the resumed integrator repeats the straight one exactly.
    EXPECT_TRUE(ya == yb) << "reuse " << reuse;
    EXPECT_EQ(a.stats().steps, b.stats().steps);
    EXPECT_EQ(a.stats().rhs_evals, b.stats().rhs_evals);
    EXPECT_EQ(a.nextStep(), b.nextStep());
    // Without the carried step the run differs when (and only when) reuse is on.
    if (reuse)
      EXPECT_FALSE(ya == yf) << "the carried step size made no difference";
    else
      EXPECT_TRUE(ya == yf);
  }
}

// ------------------------------------------------ the scene, 10 fluid steps

struct SceneRun {
  mps2d::RunSummary summary;
  mi::IntegratorStats stats;
  double mass = 0;
};

SceneRun runStiffScene(const std::vector<std::string>& extra, const std::string& name) {
  std::vector<std::string> sets = {"domain.l0=0.02", "time.end_time=0.01", "output.snapshot_interval=0.01"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  const auto d = mps2d::readScene(std::string(MPS2D_SOURCE_DIR) + "/data/stiff_mooring.ini", sets);
  SceneRun r;
  mps2d::RunControl ctl;
  ctl.command_line = "test_stiff_mooring";
  ctl.on_step = [&](const mps2d::Simulation& sim, const mps2d::StepReport&) {
    const auto& b = dynamic_cast<const mps2d::bodies::EquationOfMotionBody&>(*sim.bodies().front());
    r.stats = b.integrator().stats();
    r.mass = b.body().mass();
  };
  const auto dir = std::filesystem::temp_directory_path() / ("mps2d_test_stiff_mooring_" + name);
  std::filesystem::remove_all(dir);
  r.summary = mps2d::runScene(d, dir, ctl);
  std::filesystem::remove_all(dir);
  return r;
}

TEST(StiffMooringScene, ExplicitSchemeRefusesByDefaultAndSubstepsOnRequest) {
  const SceneRun refused = runStiffScene({"body.barge.integrator.scheme=rk4"}, "refused");
  EXPECT_FALSE(refused.summary.completed);
  EXPECT_EQ(refused.summary.steps, 0);
  EXPECT_NE(refused.summary.failure.find("above the stability limit"), std::string::npos) << refused.summary.failure;
  std::cout << "[measured] scene refusal: " << refused.summary.failure << '\n';

  const SceneRun sub =
      runStiffScene({"body.barge.integrator.scheme=rk4", "body.barge.integrator.stiffness_check=substep"}, "substep");
  ASSERT_TRUE(sub.summary.completed) << sub.summary.failure;
  ASSERT_EQ(sub.summary.steps, 10);
  // The stiffest mode is the sway damper's real eigenvalue -c/m (heave and
  // roll are critically damped at -1.26e5 and -1.38e5 1/s); RK4's real-axis
  // limit is 2.7853 / |lambda|, so the rule gives
  // ceil(dt (c/m) / (0.8 x 2.7853)) sub-steps per fluid step (113).
  const double lambda = 3.77e6 / sub.mass;
  const long per_step = static_cast<long>(std::ceil(1e-3 * lambda / (mi::kStabilityMargin * 2.785293563405282)));
  report("scene rk4 sub-steps per fluid step", double(sub.stats.steps) / 10.0);
  EXPECT_EQ(sub.stats.steps, 10 * per_step);
  EXPECT_EQ(sub.stats.jacobian_evals, 10);

  const SceneRun bdf = runStiffScene({}, "bdf");  // the scene's cvode_bdf
  ASSERT_TRUE(bdf.summary.completed) << bdf.summary.failure;
  report("scene cvode_bdf internal steps per fluid step", double(bdf.stats.steps) / 10.0);
}

}  // namespace
