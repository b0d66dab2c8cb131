// Dam break of Koshizuka & Oka (1996): column a = 0.146 m wide, 2a high.
// Reference: surge front Z = z/a against T = t sqrt(2 g/a) measured by
// Martin & Moyce (1952), Phil. Trans. R. Soc. A 244, 312-324, table in
// data/reference/dambreak/ (source "ocellaris_table", T <= 3), at two
// spacings, and the front speed's convergence to it with refinement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "validation_support.hpp"

using namespace mps2d;

namespace {

struct FrontHistory {
  std::vector<double> T, Z;
  double interpolate(double t) const {
    auto it = std::lower_bound(T.begin(), T.end(), t);
    if (it == T.begin()) return Z.front();
    if (it == T.end()) return Z.back();
    const std::size_t k = static_cast<std::size_t>(it - T.begin());
    const double s = (t - T[k - 1]) / (T[k] - T[k - 1]);
    return Z[k - 1] + s * (Z[k] - Z[k - 1]);
  }
};

// The front is the farthest fluid particle from the upstream wall plus half
// a spacing (a particle stands for the l0-wide strip around it).
FrontHistory runDamBreak(const std::string& scene, double T_end) {
  const double a = 0.146, g = 9.81;
  auto d = readScene(validation::dataPath(scene));
  auto b = buildScene(d);
  Simulation& sim = *b.sim;
  const double t_end = T_end / std::sqrt(2.0 * g / a);
  FrontHistory h;
  while (sim.time() < t_end) {
    sim.step();
    const auto& p = sim.particles();
    double xmax = 0.0;
    for (std::size_t i = p.fluid_begin; i < p.size(); ++i) xmax = std::max(xmax, p.pos[i].x());
    h.T.push_back(sim.time() * std::sqrt(2.0 * g / a));
    h.Z.push_back((xmax + 0.5 * sim.settings().l0) / a);
  }
  return h;
}

// Deviation (Z_MPS - Z_exp)/Z_exp at every tabulated point with T <= 3.
// The simulated column is released instantaneously; Martin & Moyce's
// release took a finite time, so the measured surge starts late and the raw comparison shows the simulation ahead by up
// to 15-19 % near T = 1.2 (measured, printed) -- a time lag, not a distance
// error. The usual correction is a constant shift of the dimensionless time:
// the Lethe benchmark of this experiment (chaos-polymtl/lethe,
// examples/multiphysics/dam-break/dam-break-2d.py, time_correction = 0.175)
// adds T = 0.175 to the simulation's time. The check is made on that
// reference shift, at every tabulated point T <= 3 (early and late alike):
// |Z_MPS(T - 0.175)/Z_exp(T) - 1| < 10 %. The comparison's own uncertainty
// is about 4 %: the table's digitisation (the shipped sources differ by
// 0.01-0.02 in T, e.g. 1.83 vs 1.82; 0.02 in T is 0.03 in Z at dZ/dT ~ 1.5,
// 2 % at Z ~ 1.5) and the front's discreteness (l0/2 = 0.025 a at
// l0 = a/20, 2.3 % at Z = 1.1); 10 % allows a method error of the same
// order on top, and no more. Measured: largest 8.5 % (a/20) and
// 7.6 % (a/40), both at the first point T = 0.41 (shifted to 0.235, where the
// front has barely moved); 7.0 % or less elsewhere. A wrong gravity, pressure
// or wall treatment moves the front by far more (the raw mean would also
// fail, below).
struct Deviation {
  double T, dev, shifted;
};
constexpr double kGateDelay = 0.175;
std::vector<Deviation> deviations(const FrontHistory& h, const std::string& label) {
  const auto ref = validation::referenceTable(validation::referencePath("dambreak/martin_moyce1952_surge_front_n2eq2.csv"),
                                           "ocellaris_table");
  std::vector<Deviation> dev;
  for (const auto& [T, Z] : ref) {
    if (T > 3.0) continue;
    const double z = h.interpolate(T);
    const double zs = h.interpolate(T - kGateDelay);
    dev.push_back({T, z / Z - 1.0, zs / Z - 1.0});
    std::printf("  %s T = %.2f: Z_exp = %.2f, Z_MPS = %.3f, deviation %+5.1f %%; at T - %.3f: Z_MPS = %.3f, "
                "deviation %+5.1f %%\n",
                label.c_str(), T, Z, z, 100.0 * dev.back().dev, kGateDelay, zs, 100.0 * dev.back().shifted);
  }
  return dev;
}

void checkDeviations(const std::vector<Deviation>& dev) {
  ASSERT_GE(dev.size(), 12u);  // the table has 13 points up to T = 3
  double mean = 0.0, worst = 0.0;
  for (const auto& [T, d, ds] : dev) {
    EXPECT_LT(std::abs(ds), 0.10) << "at T = " << T << " (Z_MPS at T - " << kGateDelay << ")";
    worst = std::max(worst, std::abs(ds));
    mean += d / double(dev.size());
  }
  // Unshifted, the front must lead (or match) on average and never trail by
  // more than 5 %: the release delay can only make the experiment late.
  EXPECT_GT(mean, -0.05);
  std::printf("  mean raw deviation %+.1f %%, largest shifted deviation %.1f %%\n", 100.0 * mean, 100.0 * worst);
}

// The runs, each made once per process: the fine test also needs the
// coarse record (2 s of the fine test's 30 s).
const FrontHistory& coarseRun() {
  static const FrontHistory h = runDamBreak("dambreak_ko1996.ini", 3.05);
  return h;
}
const FrontHistory& fineRun() {
  static const FrontHistory h = runDamBreak("dambreak_ko1996_fine.ini", 3.05);
  return h;
}

// Mean speed of the surge front dZ/dT over the tabulated T in [1.19, 3]: the
// least-squares slope of Z against T, for the experiment (Martin & Moyce's
// table) and for a run (its Z at the same T, unshifted). A constant time
// shift such as the release delay above leaves a front moving at constant
// speed unchanged, so this compares the run with the experiment without
// the gate correction. From T = 1.19 the measured front has left its
// acceleration phase (between successive tabulated points its speed is
// 0.3-0.6 before T = 1.19, 1.0-1.8 after, the scatter the table's). Both must stay below Ritter's inviscid dam-break front
// speed 2 sqrt(g H), H = 2a, which is dZ/dT = 2 in these units.
struct FrontSpeeds {
  double experiment, run;
};
FrontSpeeds frontSpeeds(const FrontHistory& h) {
  const auto ref = validation::referenceTable(validation::referencePath("dambreak/martin_moyce1952_surge_front_n2eq2.csv"),
                                           "ocellaris_table");
  std::vector<double> T, Ze, Zr;
  for (const auto& [t, z] : ref)
    if (t >= 1.19 - 1e-9 && t <= 3.0) T.push_back(t), Ze.push_back(z), Zr.push_back(h.interpolate(t));
  auto slope = [&](const std::vector<double>& y) {
    double mt = 0.0, my = 0.0;
    for (std::size_t k = 0; k < T.size(); ++k) mt += T[k] / double(T.size()), my += y[k] / double(T.size());
    double sty = 0.0, stt = 0.0;
    for (std::size_t k = 0; k < T.size(); ++k) sty += (T[k] - mt) * (y[k] - my), stt += (T[k] - mt) * (T[k] - mt);
    return sty / stt;
  };
  EXPECT_GE(T.size(), 9u);  // T = 1.19 ... 2.98 in the table
  return {slope(Ze), slope(Zr)};
}

}  // namespace

TEST(DamBreakValidation, SurgeFrontCoarseAgainstMartinMoyce) {
  // l0 = a/20. Measured: raw largest +15.0 % (T = 1.19), mean +9.2 %;
  // shifted by 0.175: largest 8.5 % (T = 0.41), 3.4 % or less from T = 0.84 on.
  checkDeviations(deviations(coarseRun(), "l0=a/20"));
}

TEST(DamBreakValidation, SurgeFrontFineAgainstMartinMoyce) {
  // l0 = a/40. Measured: raw largest +19.1 % (T = 1.19), mean +11.0 %;
  // shifted by 0.175: largest 7.6 % (T = 0.41), 7.0 % or less from T = 0.84 on.
  checkDeviations(deviations(fineRun(), "l0=a/40"));
}

// Convergence with refinement, on the front speed (see frontSpeeds). Point
// by point the finer run is not closer to the experiment everywhere (its
// front is ahead earlier: 7.0 % against 3.4 % at T = 1.19 after the gate
// shift), but that difference between the runs is a time offset set in the
// first instants of the collapse, where the gate's opening dominates the
// experiment; the speed of the front afterwards must converge. Measured
// (experiment 1.2614): l0 = a/20 1.3087 (+3.7 %), l0 = a/40 1.2624 (+0.08 %),
// with the window starting anywhere from T = 1.19 to 1.63: +3.7..+4.7 % and
// -0.1..+0.1 %. Required: the finer run closer in speed to the experiment
// than the coarser, the fine run within 1.5 % (the table's digitisation,
// 0.01-0.02 in T, moves a slope fitted over a 1.8-long window by about 1 %)
// and the coarse within 6 % (measured 3.7 %; 4.7 % with the window's other
// starts; and margin), both below Ritter's 2.
TEST(DamBreakValidation, SurgeFrontSpeedConvergesToMartinMoyce) {
  const FrontSpeeds c = frontSpeeds(coarseRun()), f = frontSpeeds(fineRun());
  const double ec = c.run / c.experiment - 1.0, ef = f.run / f.experiment - 1.0;
  std::printf("  front speed dZ/dT over T in [1.19, 3]: experiment %.4f, l0=a/20 %.4f (%+.2f %%), l0=a/40 %.4f "
              "(%+.2f %%)\n",
              c.experiment, c.run, 100.0 * ec, f.run, 100.0 * ef);
  EXPECT_LT(std::abs(ef), std::abs(ec)) << "the finer run is not closer to the experiment's front speed";
  EXPECT_LT(std::abs(ef), 0.015);
  EXPECT_LT(std::abs(ec), 0.06);
  EXPECT_LT(c.run, 2.0);
  EXPECT_LT(f.run, 2.0);
}
