// Floating-body validation in still water: real MPS runs of the barge of
// seed section 3.1 (0.3 m x 0.1 m, density 500 kg/m^3, centred in the tank)
// in the tank and water of data/still_water.ini, for each body model.
// Physics-based tolerances are stated next to each check; every measured
// figure is printed as "[measured] ..." for the record.
//
// Where the water is. Every draft is measured against the still level from
// geometry, Archimedes' reference: the run's water volume (its particle
// count times l0^2; the body displaced the lattice points where it was
// placed) plus the body's displaced area W d, spread over the tank width,
//   level_eq = (n_fluid l0^2 + W d)/B,  d = rho_b H / rho = 0.05 m,
// so the body's bottom belongs at level_eq - d and its centre at
// level_eq - d + H/2. MPS's pressure field stands slightly above that level:
// the free-surface layers (eq 13, P = 0 on the top two rows of particle
// centres) are held up by extra pressure in the third layer (README, "Known
// weakness"; test_validation_still_water measures +0.17 rho g l0 there and
// bounds it by 0.25 rho g l0), and a body floats in that pressure. The
// tolerances on the draft therefore allow 0.25 l0 for it, and state what
// else they allow. The hydrostatic head of the water away from the body,
//   head = mean over deep fluid particles of y + P/(rho g),
// is printed beside (measured 0.6-1.0 mm above level_eq), and the
// hull-pressure test HeldAtDraft also checks its force against it (that
// test is about integrating the pressure, eqs 16-17).
//
// Suite FloatValidation: slow (seconds of simulated time each, one thread);
// tests/CMakeLists.txt labels this file "validation".
//
// Environment (for looking at runs, not used by the checks):
//   MPS2D_FLOAT_SET="section.key=value;..."  extra scene overrides
//   MPS2D_FLOAT_SERIES=1                     print every 50th sample
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/scene.hpp"
#include "bodies/equation_of_motion.hpp"
#include "bodies/registry.hpp"

namespace {

constexpr double kL0 = 0.01;
constexpr double kWidth = 0.3, kHeight = 0.1, kRhoBody = 500.0, kRho = 1000.0, kG = 9.81;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDraft = kRhoBody * kHeight / kRho;  // 0.05 m, Archimedes
constexpr double kWeight = kRhoBody * kWidth * kHeight * kG;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Sample {
  double t;
  mps2d::RigidState s;
  double Fx, Fy, Mz;  ///< hydrodynamic load from the body's series columns
  double level;       ///< geometric free surface away from the body [m]
  double head;        ///< hydrostatic head y + P/(rho g) away from the body [m]
};

struct FloatRun {
  std::vector<Sample> samples;
  double level_eq = 0;  ///< still level of this run's water volume with the body at its draft [m]
  double wall_seconds = 0;
  long steps = 0;
  std::string integrator;
};

/// Away from the body: 0.05 m <= x < 0.15 m or 0.55 m <= x < 0.65 m (the
/// body spans 0.2-0.5 m, the walls' first layers are left out).
bool farFromBody(double x) { return (x >= 0.05 && x < 0.15) || (x >= 0.55 && x < 0.65); }

/// Geometric level: the highest fluid particle of each l0-wide column away
/// from the body, plus l0/2 (the top row of a lattice filled to h sits l0/2
/// below h).
double surfaceLevel(const mps2d::Particles& p) {
  std::vector<double> top(70, -1e9);
  for (std::size_t i = p.fluid_begin; i < p.size(); ++i) {
    const double x = p.pos[i].x();
    if (!farFromBody(x)) continue;
    auto& t = top[static_cast<std::size_t>(std::floor(x / kL0))];
    t = std::max(t, p.pos[i].y());
  }
  double s = 0;
  int n = 0;
  for (double t : top)
    if (t > -1e8) s += t, ++n;
  return s / n + 0.5 * kL0;
}

/// Hydrostatic head of the fluid away from the body, deeper than 0.1 m
/// below the surface and 0.05 m above the floor (no free-surface particle).
double hydrostaticHead(const mps2d::Particles& p) {
  double s = 0;
  int n = 0;
  for (std::size_t i = p.fluid_begin; i < p.size(); ++i) {
    const Eigen::Vector2d& x = p.pos[i];
    if (!farFromBody(x.x()) || x.y() < 0.05 || x.y() > 0.2 || p.free_surface[i]) continue;
    s += x.y() + p.pressure[i] / (kRho * kG);
    ++n;
  }
  return s / n;
}

FloatRun runBarge(const std::string& model, const std::vector<std::string>& overrides, double duration) {
  omp_set_num_threads(1);
  const std::string dir = MPS2D_SOURCE_DIR;
  const std::string text =
      readFile(dir + "/data/still_water.ini") + "\n" + readFile(dir + "/data/bodies_test/barge_" + model + ".ini");
  std::vector<std::string> all = overrides;
  if (const char* extra = std::getenv("MPS2D_FLOAT_SET")) {
    std::istringstream in(extra);
    for (std::string kv; std::getline(in, kv, ';');)
      if (!kv.empty()) all.push_back(kv);
  }
  auto d = mps2d::parseScene(text, "still_water.ini + barge_" + model + ".ini", all);
  auto built = mps2d::buildScene(d);
  auto& sim = *built.sim;
  const auto& body = *sim.bodies().at(0);
  const auto cols = body.seriesColumns();
  auto col = [&](const std::string& c) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), c) - cols.begin());
  };
  const std::size_t iFx = col("Fx"), iFy = col("Fy"), iMz = col("Mz");

  FloatRun r;
  // Still level for the water this run has (the body displaced the lattice
  // points where it was placed): tank_width h - W draft = V_water.
  const double V = static_cast<double>(sim.particles().count(mps2d::Kind::Fluid)) * kL0 * kL0;
  const double B = mps2d::getOption<double>(d.vm, "tank.main", "width");
  const double rho_b = mps2d::getOption<double>(d.vm, "body.barge", "density");
  r.level_eq = (V + kWidth * std::min(rho_b * kHeight / kRho, kHeight)) / B;

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> row;
  while (sim.time() < duration - 1e-9) {
    sim.step();
    row.clear();
    body.appendSeries(row);
    r.samples.push_back({sim.time(), body.state(), row[iFx], row[iFy], row[iMz], surfaceLevel(sim.particles()),
                         hydrostaticHead(sim.particles())});
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.steps = sim.stepCount();
  if (auto e = dynamic_cast<const mps2d::bodies::EquationOfMotionBody*>(&body)) r.integrator = e->integratorSummary();
  return r;
}

template <class F>
double meanOver(const FloatRun& r, double ta, double tb, F f) {
  double s = 0;
  int n = 0;
  for (const auto& x : r.samples)
    if (x.t > ta && x.t <= tb) s += f(x), ++n;
  return s / n;
}

template <class F>
double maxAbsOver(const FloatRun& r, double ta, double tb, F f) {
  double m = 0;
  for (const auto& x : r.samples)
    if (x.t > ta && x.t <= tb) m = std::max(m, std::abs(f(x)));
  return m;
}

/// Sign changes of f over the run.
template <class F>
int crossings(const FloatRun& r, F f) {
  int n = 0;
  double last = 0;
  for (const auto& x : r.samples) {
    const double v = f(x);
    if (v == 0) continue;
    if (last != 0 && (v > 0) != (last > 0)) ++n;
    last = v;
  }
  return n;
}

/// Mean period from the upward zero crossings of f (linear interpolation).
template <class F>
double periodOf(const FloatRun& r, F f) {
  std::vector<double> up;
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    const double a = f(r.samples[k - 1]), b = f(r.samples[k]);
    if (a < 0 && b >= 0) up.push_back(r.samples[k - 1].t + (r.samples[k].t - r.samples[k - 1].t) * (-a) / (b - a));
  }
  return up.size() < 2 ? NAN : (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

void report(const std::string& what, double v) { std::cout << "[measured] " << what << " = " << v << "\n"; }

void reportRun(const std::string& what, const FloatRun& r) {
  if (std::getenv("MPS2D_FLOAT_SERIES"))
    for (std::size_t k = 0; k < r.samples.size(); k += 50) {
      const auto& x = r.samples[k];
      std::cout << "[series] " << what << " t=" << x.t << " x=" << x.s.centre.x() << " y=" << x.s.centre.y()
                << " theta_deg=" << x.s.angle * 180 / kPi << " Fy=" << x.Fy << " level=" << x.level
                << " head=" << x.head << "\n";
    }
  std::cout << "[measured] " << what << r.steps << " steps in " << r.wall_seconds << " s wall"
            << (r.integrator.empty() ? "" : ", integrator " + r.integrator) << "\n";
}

const auto centreY = [](const Sample& x) { return x.s.centre.y(); };
const auto angleOf = [](const Sample& x) { return x.s.angle; };
const auto headOf = [](const Sample& x) { return x.head; };
const auto levelOf = [](const Sample& x) { return x.level; };
const auto bottomOf = [](const Sample& x) { return x.s.centre.y() - 0.5 * kHeight; };

/// Archimedes: the body's centre height at its draft below the still level
/// of this run's water volume, level_eq - d + H/2.
double equilibriumY(const FloatRun& r) { return r.level_eq - kDraft + 0.5 * kHeight; }

/// Allowance for the pressure field's head above the geometric still level
/// (the free-surface layer's extra pressure, bounded by 0.25 rho g l0 in
/// test_validation_still_water): a body floats up to this much high.
constexpr double kHeadExcess = 0.25 * kL0;

class FloatValidation : public ::testing::TestWithParam<std::string> {};

std::string paramName(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

// Placed at the analytic draft (bottom 0.05 m below the 0.30 m level) and
// left alone for 3 s. Starting from P = 0 the water column settles in the
// first steps, which kicks the body into a heave of about a millimetre that
// radiation damps slowly (period ~0.7 s).
//  - mean draft below the still level from geometry (level_eq, 0.30 m
//    here) over the last second within 0.25 l0 of d = 0.05 m: the head
//    excess kHeadExcess; the residual heave (rms 0.3-0.8 mm) averages out
//    over the second's 1.4 periods to well under 0.1 l0. Measured 0.0490 m
//    (passive solid) and 0.0488 m (equation of motion), i.e. floating
//    0.10 and 0.12 l0 high; the draft below the head is 0.0500 and 0.0494 m;
//  - no drift: the means of y over [1, 2] s and [2, 3] s within 0.1 l0 (a
//    residual heave of amplitude A, period T moves a 1 s mean by at most
//    A T/pi = 0.22 A, so this holds for A up to 2 l0);
//  - still water is symmetric: |x - 0.35| < l0 and |theta| < 1 deg all along;
//  - the time-averaged hydrodynamic force of the last second equals the
//    weight: mean(Fy) - m g = m (v(3) - v(2))/1 s for both models (it is what
//    moves the body), and |v| < 0.1 m/s bounds that by 1 %.
TEST_P(FloatValidation, StaysAtDraft) {
  const FloatRun r = runBarge(GetParam(), {}, 3.0);
  const std::string tag = GetParam() + " at draft: ";
  reportRun(tag, r);
  const double head = meanOver(r, 2.0, 3.0, headOf), level = meanOver(r, 2.0, 3.0, levelOf);
  const double bottom = meanOver(r, 2.0, 3.0, bottomOf);
  const double draft = r.level_eq - bottom;
  const double drift = meanOver(r, 2.0, 3.0, centreY) - meanOver(r, 1.0, 2.0, centreY);
  const double fy = meanOver(r, 2.0, 3.0, [](const Sample& x) { return x.Fy; });
  const double ym = meanOver(r, 2.0, 3.0, centreY);
  const double rms = std::sqrt(meanOver(r, 2.0, 3.0, [&](const Sample& x) {
    const double d = x.s.centre.y() - ym;
    return d * d;
  }));
  const double dx = maxAbsOver(r, 0.0, 3.0, [](const Sample& x) { return x.s.centre.x() - 0.35; });
  const double th = maxAbsOver(r, 0.0, 3.0, angleOf);
  report(tag + "mean draft below the head over [2, 3] s [m]", head - bottom);
  report(tag + "mean draft below the geometric level [m]", level - bottom);
  report(tag + "mean draft below the nominal 0.30 m [m]", 0.30 - bottom);
  report(tag + "mean head over [2, 3] s [m]", head);
  report(tag + "still level from the water volume [m]", r.level_eq);
  report(tag + "mean draft below the still level from the water volume [m]", draft);
  report(tag + "mean geometric level over [2, 3] s [m]", level);
  report(tag + "heave rms about the mean over [2, 3] s [m]", rms);
  report(tag + "mean y [2, 3] s - mean y [1, 2] s [m]", drift);
  report(tag + "mean Fy over [2, 3] s / weight", fy / kWeight);
  report(tag + "max |x - 0.35| [m]", dx);
  report(tag + "max |theta| [deg]", th * 180 / kPi);
  EXPECT_NEAR(draft, kDraft, kHeadExcess);
  EXPECT_LT(std::abs(drift), 0.1 * kL0);
  EXPECT_LT(dx, kL0);
  EXPECT_LT(th, 1.0 * kPi / 180);
  EXPECT_NEAR(fy, kWeight, 0.01 * kWeight);
}

// Held at the analytic draft (x, y and rotation locked), the time-averaged
// hydrodynamic force is a measurement of the hull pressure: it must equal
// the buoyancy of the draft in the pressure field, rho g W (head - 0.25),
// the weight when the head is 0.30 m. Pressure noise averages out over the
// 1000 steps of the last second; the bound, 2 %, is l0/(5 d): a fifth of the
// l0/2 sampling offset that hull_pressure = face removes. With
// hull_pressure = particle the expectation is rho g W (head - 0.25 - l0/2),
// 10 % less (reported, not checked). Against Archimedes with the still level
// from geometry, rho g W (level_eq - 0.25), the force may exceed by the head
// excess: bound kHeadExcess/d = 5 % (measured +1.2 % passive solid, +1.7 %
// equation of motion; the head-based ratio is 0.9997 for both).
TEST_P(FloatValidation, HeldAtDraftForceEqualsBuoyancy) {
  const std::vector<std::string> held{"body.barge.lock_x=true", "body.barge.lock_y=true",
                                      "body.barge.lock_rotation=true"};
  const FloatRun r = runBarge(GetParam(), held, 2.0);
  const std::string tag = GetParam() + " held at draft: ";
  reportRun(tag, r);
  const double fy = meanOver(r, 1.0, 2.0, [](const Sample& x) { return x.Fy; });
  const double head = meanOver(r, 1.0, 2.0, headOf);
  const double buoyancy = kRho * kG * kWidth * (head - 0.25);
  report(tag + "mean head over [1, 2] s [m]", head);
  report(tag + "still level from the water volume [m]", r.level_eq);
  report(tag + "mean Fy over [1, 2] s / rho g W (level_eq - bottom)", fy / (kRho * kG * kWidth * (r.level_eq - 0.25)));
  report(tag + "mean geometric level over [1, 2] s [m]", meanOver(r, 1.0, 2.0, levelOf));
  report(tag + "mean Fy over [1, 2] s / rho g W (head - bottom)", fy / buoyancy);
  report(tag + "mean Fy over [1, 2] s / weight", fy / kWeight);
  report(tag + "mean Mz over [1, 2] s [N m/m]", meanOver(r, 1.0, 2.0, [](const Sample& x) { return x.Mz; }));
  // The noise figures (reported, not checked: the goal is a standard
  // deviation of 1 % of the weight; the equation of motion measures about
  // 3-4 %, the passive solid about 2.5 %).
  const double fy_rms = std::sqrt(meanOver(r, 1.0, 2.0, [fy](const Sample& x) { return (x.Fy - fy) * (x.Fy - fy); }));
  report(tag + "std of Fy over [1, 2] s / weight", fy_rms / kWeight);
  report(tag + "largest |Fy - weight| over [1, 2] s / weight",
         maxAbsOver(r, 1.0, 2.0, [](const Sample& x) { return x.Fy - kWeight; }) / kWeight);
  EXPECT_NEAR(fy, buoyancy, 0.02 * buoyancy);
  const double archimedes = kRho * kG * kWidth * (r.level_eq - 0.25);
  EXPECT_NEAR(fy, archimedes, kHeadExcess / kDraft * archimedes);
  if (GetParam() == "equation_of_motion") {
    auto particle = held;
    particle.push_back("body.barge.hull_pressure=particle");
    const FloatRun rp = runBarge(GetParam(), particle, 2.0);
    const double fp = meanOver(rp, 1.0, 2.0, [](const Sample& x) { return x.Fy; });
    const double hp = meanOver(rp, 1.0, 2.0, headOf);
    report(tag + "hull_pressure = particle: mean Fy / rho g W (head - bottom - l0/2)",
           fp / (kRho * kG * kWidth * (hp - 0.25 - 0.5 * kL0)));
    report(tag + "hull_pressure = particle: mean Fy / weight", fp / kWeight);
  }
}

// Released 0.02 m (2 l0) above or below the draft: the body returns, swings
// through its equilibrium and the heave decays by radiation. Equilibrium:
// Archimedes, centre at level_eq - d + H/2 (level_eq differs with the
// release height: the body displaced the lattice points where it was
// placed: 0.3086 m released high, 0.2914 m low). Checks: at least two
// crossings of the equilibrium; the largest excursion A over the last second
// below half the release offset; the mean over the last second between
// -0.25 A and kHeadExcess + 0.25 A: a residual swing of amplitude A and
// period T moves a 1 s mean by at most A T/pi = 0.24 A (T = 0.74 s), and
// the body floats up to kHeadExcess high. Measured (passive / equation of
// motion), against the head of the run: A = 5.4 / 6.6 mm high, 3.3 / 4.8 mm
// low; mean +1.0 / +1.5 mm high, -0.6 / -0.6 mm low; the head stood
// 0.9-1.0 mm above level_eq, so against Archimedes the means are +2.0 / +2.4
// mm high and +0.4 / +0.4 mm low. The heave
// period is printed (no closed form: the added mass of a wide barge in
// shallow water is of the order of its own mass).
void checkRelease(const std::string& model, double offset) {
  std::ostringstream y;
  y << "body.barge.y=" << 0.30 + offset;
  const FloatRun r = runBarge(model, {y.str()}, 3.0);
  const std::string tag = model + (offset > 0 ? " released high: " : " released low: ");
  reportRun(tag, r);
  const double y_eq = equilibriumY(r);
  const auto dev = [y_eq](const Sample& x) { return x.s.centre.y() - y_eq; };
  const int n = crossings(r, dev);
  const double late = maxAbsOver(r, 2.0, 3.0, dev);
  const double mean = meanOver(r, 2.0, 3.0, dev);
  report(tag + "head over [2, 3] s [m]", meanOver(r, 2.0, 3.0, headOf));
  report(tag + "geometric level over [2, 3] s [m]", meanOver(r, 2.0, 3.0, levelOf));
  report(tag + "still level from the water volume [m]", r.level_eq);
  report(tag + "crossings of the equilibrium", n);
  report(tag + "heave period [s]", periodOf(r, dev));
  report(tag + "largest |y - y_eq| over [2, 3] s [m]", late);
  report(tag + "mean y - y_eq over [2, 3] s [m]", mean);
  EXPECT_GE(n, 2);
  EXPECT_LT(late, 0.5 * std::abs(offset));
  EXPECT_GT(mean, -0.25 * late);
  EXPECT_LT(mean, kHeadExcess + 0.25 * late);
}

TEST_P(FloatValidation, ReturnsToDraftFromAbove) { checkRelease(GetParam(), +0.02); }
TEST_P(FloatValidation, ReturnsToDraftFromBelow) { checkRelease(GetParam(), -0.02); }

// Heeled by 10 deg about its centre (on the still level, so it displaces
// the same area): GM = KB + BM - KG = 0.025 + 0.15 - 0.05 = 0.125 m > 0, so
// it rights itself and rolls about upright; radiation damps the roll.
// Checks: at least two zero crossings of theta; the largest |theta| over the
// last second below half the initial heel; its mean within 1 deg of 0. The
// roll period without added inertia, 2 pi sqrt(I/(m g GM)) = 0.52 s, is
// printed beside the measured one.
TEST_P(FloatValidation, RightsItselfWhenHeeled) {
  const FloatRun r = runBarge(GetParam(), {"body.barge.angle=10"}, 3.0);
  const std::string tag = GetParam() + " heeled 10 deg: ";
  reportRun(tag, r);
  const double heel = 10.0 * kPi / 180;
  const int n = crossings(r, angleOf);
  const double late = maxAbsOver(r, 2.0, 3.0, angleOf);
  const double mean = meanOver(r, 2.0, 3.0, angleOf);
  const double m = kRhoBody * kWidth * kHeight, I = m * (kWidth * kWidth + kHeight * kHeight) / 12.0;
  const double GM = 0.5 * kDraft + kWidth * kWidth / (12 * kDraft) - 0.5 * kHeight;
  report(tag + "zero crossings of theta", n);
  report(tag + "roll period [s]", periodOf(r, angleOf));
  report(tag + "roll period without added inertia [s]", 2 * kPi * std::sqrt(I / (m * kG * GM)));
  report(tag + "largest |theta| over [2, 3] s [deg]", late * 180 / kPi);
  report(tag + "mean theta over [2, 3] s [deg]", mean * 180 / kPi);
  EXPECT_GE(n, 2);
  EXPECT_LT(late, 0.5 * heel);
  EXPECT_NEAR(mean, 0.0, 1.0 * kPi / 180);
}

// Density 1200 > 1000: net weight (1200 - 1000) g W H = 59 N/m once under
// water; it must go under and keep going down. Checks after 2 s: the top of
// the body below the still level (centre below 0.30 - 0.05 - l0) and the
// centre lower than at 1 s, unless the body already rests on the floor
// (bottom within 2 l0 of it).
TEST_P(FloatValidation, DenseBodySinks) {
  const FloatRun r = runBarge(GetParam(), {"body.barge.density=1200"}, 2.0);
  const std::string tag = GetParam() + " density 1200: ";
  reportRun(tag, r);
  const double y1 = meanOver(r, 0.99, 1.0, centreY), y2 = r.samples.back().s.centre.y();
  report(tag + "centre y at 1 s [m]", y1);
  report(tag + "centre y at 2 s [m]", y2);
  report(tag + "vy at 2 s [m/s]", r.samples.back().s.velocity.y());
  EXPECT_LT(y2 + 0.5 * kHeight, 0.30 - kL0);
  const bool on_floor = y2 - 0.5 * kHeight < 2 * kL0;
  EXPECT_TRUE(on_floor || y2 < y1);
}

INSTANTIATE_TEST_SUITE_P(Models, FloatValidation, ::testing::ValuesIn(mps2d::bodies::bodyModelNames()), paramName);

}  // namespace
