// The measurements of pressure, one table for every pressure scheme:
//   dambreak  wall pressure of a dam break against Lobovsky et al. (2014),
//             sensor 1 (data/dambreak_lobovsky.ini, the experiment's run in
//             data/reference/lobovsky2014): impact peak, its arrival, the
//             level after it, samples that fall to zero under water;
//   held      the section-3.1 barge held at its draft in still water, the
//             equation-of-motion model (data/still_water.ini +
//             data/bodies_test/barge_equation_of_motion.ini, x, y and
//             rotation locked): mean and noise of the hull force Fy against
//             the weight over t in (1, 3] s (the early window) and over
//             (3, 7] s, once the water has settled from its lattice start;
//   slosh     free sloshing (data/sloshing.ini): period and damping ratio of
//             the first standing mode, fitted over 13 gauges, against linear
//             theory;
//   tank      the oscillating tank (data/oscillating_tank.ini) with both body
//             models: RMS difference of their roll over t in [2, end] s as a
//             fraction of the passive solid's roll amplitude (compare_bodies'
//             figures), and the passive solid's mean projection loss over
//             the same window (its series column projection_loss).
// A scheme is a named set of scene overrides ("solver.key=value", ...); the
// built-in ones are listed by --list, others are given as NAME:key=value,...
// Each run's HDF5/XDMF/CSV goes to OUT/SCHEME/CASE/, the table to
// OUT/pressure_schemes.{csv,md}. A run that fails is reported with when and
// why; the figures it allows are still computed from what it produced.
#include <omp.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "app/wait_policy.hpp"
#include "config/cli.hpp"
#include "analysis/pressure_analysis.hpp"
#include "analysis/roll_analysis.hpp"
#include "bodies/passive_solid.hpp"
#include "config/options.hpp"
#include "core/sampling.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace mps2d;

namespace {

constexpr double kPi = 3.14159265358979323846, kG = 9.81;

struct Scheme {
  std::string name, what;
  std::vector<std::string> sets;
};

std::vector<Scheme> builtinSchemes() {
  return {{"default", "the defaults (README, \"Where mps2d departs from the seed\")", {}},
          {"seed", "the seed's recipe: eq 9 as written, no dummy pressure, re_n = 2.1 l0, no collisions",
           {"solver.source=standard", "solver.dummy_pressure=none", "solver.re_number_density=2.1", "solver.collision=false"}},
          {"compressible", "Ikeda et al. (2001) compressibility alpha = 1e-8 1/Pa in eq 9",
           {"solver.compressibility=1e-8"}},
          {"clip_dummies", "wet dummies' extrapolated pressure clipped at zero in the gradient (eq 4)",
           {"solver.clip_negative_dummy_pressure=true"}},
          {"elastic_collisions", "collisions with restitution 1 (no dissipation by the collision model)",
           {"solver.collision_restitution=1.0"}},
          {"higher_order", "Khayyer & Gotoh (2009) higher-order source: Dn/Dt of eq 5 for (n* - n0)/dt, gamma = 0",
           {"solver.source=higher_order", "solver.gamma=0"}},
          {"higher_order_gamma", "the higher-order source with the default's density term (gamma = 0.01)",
           {"solver.source=higher_order"}},
          {"error_compensating", "Khayyer & Gotoh (2011) higher-order source with the error-compensating terms",
           {"solver.source=error_compensating"}},
          {"shifting", "particle shifting after the corrector (Xu, Stansby & Laurence 2009, C = 0.04), not on the free surface",
           {"solver.shifting=true"}},
          {"surface_asymmetry", "eq 13 and the neighbour-centroid test (Khayyer, Gotoh & Shao 2009), offset > 0.2 l0",
           {"solver.surface_asymmetry=0.2"}},
          {"corrected", "the corrected gradient (Khayyer & Gotoh 2011: P_i and the inverse moment matrix) with the "
                        "default collision model",
           {"solver.gradient=corrected"}},
          {"corrected_half", "the corrected gradient plus half the minimum form's repulsion (solver.gradient_minimum_weight = 0.5)",
           {"solver.gradient=corrected", "solver.gradient_minimum_weight=0.5"}},
          {"corrected_ds", "the corrected gradient with dynamic stabilisation (after Tsuruta et al. 2013, d_DS = 0.8 l0) "
                           "in place of the collision model",
           {"solver.gradient=corrected", "solver.dynamic_stabilization=0.8", "solver.collision=false"}},
          {"band_force", "the equation-of-motion hull force from the fluid's pressure over a 3 l0 band at each face",
           {"body.barge.hull_pressure=band"}},
          {"quiet_force", "shifting and compressibility 1e-8 1/Pa, and a 0.02 s low-pass on the equation-of-motion "
                          "hull force (lags a 1 s roll by 7 deg)",
           {"solver.shifting=true", "solver.compressibility=1e-8", "body.barge.force_filter=0.02"}}};
}

/// NAME (built-in) or NAME:key=value,key=value.
Scheme parseScheme(const std::string& arg) {
  const auto colon = arg.find(':');
  if (colon == std::string::npos) {
    for (const auto& s : builtinSchemes())
      if (s.name == arg) return s;
    std::string names;
    for (const auto& s : builtinSchemes()) names += " " + s.name;
    throw InputError("<command line>: --scheme " + arg + ": no such built-in scheme (built-in:" + names +
                     "; or NAME:key=value,key=value)");
  }
  Scheme s{arg.substr(0, colon), "user-defined", {}};
  if (s.name.empty()) throw InputError("<command line>: --scheme " + arg + ": empty name");
  std::stringstream in(arg.substr(colon + 1));
  for (std::string kv; std::getline(in, kv, ',');)
    if (!kv.empty()) s.sets.push_back(kv);
  s.what = "user-defined:";
  for (const auto& kv : s.sets) s.what += " " + kv;
  return s;
}

struct Options {
  std::string out = "results/pressure_schemes";
  double l0 = 0;  // 0: each scene's own
  double tank_duration = 10.0;
  int impact_runs = 9;  // dam-break runs per scheme, the step spread over +-5 %
};

std::string source(const std::string& rel) { return std::string(MPS2D_SOURCE_DIR) + "/" + rel; }

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One run of a scene with the scheme's overrides, an observer called after
/// every step, and its summary.
RunSummary run(const SceneDescription& d, const fs::path& dir, const std::string& tag,
               const std::function<void(const Simulation&, const StepReport&)>& observe) {
  RunControl ctl;
  ctl.command_line = "pressure_schemes " + tag;
  ctl.on_step = observe;
  std::fprintf(stderr, "running %s ...\n", tag.c_str());
  const RunSummary s = runScene(d, dir, ctl);
  if (!s.completed) std::fprintf(stderr, "  %s FAILED: %s\n", tag.c_str(), s.failure.c_str());
  return s;
}

// A scheme's body.barge.* overrides (e.g. body.barge.hull_pressure) apply to
// the cases with the barge (held, tank) only; the others have no body. A
// key in `extra` replaces the scheme's own setting of it (the dam-break
// ensemble spreads the scheme's time.dt, so a scheme may set that key too).
std::vector<std::string> withCommon(const Scheme& sc, const Options& o, std::vector<std::string> extra,
                                    bool barge = false) {
  auto keyOf = [](const std::string& kv) { return kv.substr(0, kv.find('=')); };
  auto replaced = [&](const std::string& kv) {
    return std::any_of(extra.begin(), extra.end(), [&](const std::string& e) { return keyOf(e) == keyOf(kv); });
  };
  std::vector<std::string> v;
  for (const auto& kv : sc.sets) {
    if (!barge && kv.rfind("body.", 0) == 0) continue;
    if (replaced(kv))
      std::fprintf(stderr, "  %s: %s is replaced by the case's own %s\n", sc.name.c_str(), kv.c_str(), keyOf(kv).c_str());
    else
      v.push_back(kv);
  }
  v.push_back("output.snapshot_interval=0");
  if (o.l0 > 0) v.push_back("domain.l0=" + optionValueText(o.l0));
  v.insert(v.end(), extra.begin(), extra.end());
  return v;
}

using Row = std::map<std::string, double>;

double msPerStep(const RunSummary& s) { return s.steps > 0 ? 1e3 * s.wall_seconds / double(s.steps) : NAN; }

std::string failureOf(const RunSummary& s, const std::string& c) {
  return s.completed ? "" : c + ": " + s.failure;
}

/// The case's figures are computed from what a failed run produced; the
/// table marks them with the time it stopped.
void noteFailure(const RunSummary& s, const std::string& c, Row& r) {
  if (!s.completed) r[c + "_failed_at_s"] = s.sim_time;
}

// Lobovsky et al. (2014), H = 0.3 m, rho = 997 kg/m^3: sensor 1, 3 mm above
// the floor on the downstream wall, as the scene's probe s1 reads it.
//
// The first impact's peak is one sample of a spike that lasts a step or two,
// and it is chaotic: runs whose step differs by 1 % peak anywhere between
// 4.6 and 23 rho g H (docs/pressure.md). The experiment
// answers this with 100 repeats; here a scheme's figures are the medians
// over o.impact_runs runs whose step (the scene's dt, the largest step the
// Courant rule allows) is spread evenly over +-5 %, with the peak's
// smallest and largest beside the median. The run at the scene's own step
// (the middle one for an odd count) keeps its series in SCHEME/dambreak/.
std::string caseDambreak(const Scheme& sc, const Options& o, Row& r) {
  const double rho = 997.0, H = 0.3;
  const int K = std::max(1, o.impact_runs);
  std::vector<double> peak, t_peak, arrival, level, low, wpeak, impulse, after;
  double ms = 0, failed_at = NAN, peak_own = NAN;
  std::string fail;
  // Every run is this scene with another step; the probe is the scene's own
  // s1 (its place and settings), as the series column probe_s1 reads it.
  const std::string scene = source("data/dambreak_lobovsky.ini");
  const auto base = readScene(scene, withCommon(sc, o, {}));
  auto key = [&](const std::string& k) { return base.vm.at("probe.s1." + k); };
  const PressureProbe probe("s1", Vec2(key("x").as<double>(), key("y").as<double>()), surfaceKernel(base.sim.l0),
                            ProbeSettings{key("order").as<int>(), key("dry_fraction").as<double>()});
  for (int k = 0; k < K; ++k) {
    const double f = K == 1 ? 1.0 : 0.95 + 0.10 * double(k) / double(K - 1);
    const bool own = std::abs(f - 1.0) < 1e-12;
    const auto d = own ? base : readScene(scene, withCommon(sc, o, {"time.dt=" + optionValueText(base.sim.time.dt * f)}));
    analysis::Series p;
    char sub[32];
    std::snprintf(sub, sizeof sub, "dambreak_dt%.4f", f);
    const std::string where = own ? "dambreak" : sub;
    const auto s = run(d, fs::path(o.out) / sc.name / where, sc.name + " " + where, [&](const Simulation& sim, const StepReport& st) {
      p.t.push_back(st.time * std::sqrt(kG / H));
      p.y.push_back(probe.pressure(sim.particles()) / (rho * kG * H));
    });
    const auto fig = analysis::impactFigures(p);
    peak.push_back(fig.peak);
    t_peak.push_back(fig.t_peak);
    arrival.push_back(fig.arrival);
    level.push_back(fig.level);
    low.push_back(fig.low_fraction);
    wpeak.push_back(fig.window_peak);
    impulse.push_back(fig.impulse);
    after.push_back(fig.after_impact);
    if (own) peak_own = fig.peak;
    ms += msPerStep(s) / K;
    if (!s.completed && std::isnan(failed_at)) {
      failed_at = s.sim_time;
      fail = failureOf(s, where);
    }
  }
  r["impact_peak"] = analysis::median(peak);
  r["impact_peak_min"] = *std::min_element(peak.begin(), peak.end());
  r["impact_peak_max"] = *std::max_element(peak.begin(), peak.end());
  r["impact_peak_own_dt"] = peak_own;
  r["impact_t_peak"] = analysis::median(t_peak);
  r["impact_arrival"] = analysis::median(arrival);
  r["impact_level"] = analysis::median(level);
  r["impact_low_percent"] = 100.0 * *std::max_element(low.begin(), low.end());
  r["impact_runs"] = K;
  r["impact_window_peak"] = analysis::median(wpeak);
  r["impact_window_peak_min"] = *std::min_element(wpeak.begin(), wpeak.end());
  r["impact_window_peak_max"] = *std::max_element(wpeak.begin(), wpeak.end());
  r["impact_impulse"] = analysis::median(impulse);
  r["impact_after_impact"] = analysis::median(after);
  r["dambreak_ms_per_step"] = ms;
  if (!std::isnan(failed_at)) r["dambreak_failed_at_s"] = failed_at;
  return fail;
}

// The barge of section 3.1 held at its draft: the hull force of the
// equation-of-motion model (eqs 16-17) must carry the weight, quietly.
// The early window is (1, 3] s; the settled one runs from 3 s to the end.
constexpr double kHeldSettledFrom = 3.0, kHeldEnd = 7.0;
// A time filter on the force is acceptable when its time constant and its
// effect on phase are reported. Most of the corrected gradient's settled
// noise is above 200 Hz, step-to-step jitter (docs/pressure/measurements.md,
// "Where the held force's noise lives"); a first-order low-pass of 2 ms, computed on the recorded series
// after the run, takes it out and lags the barge's 0.70 s roll by 1.0 deg.
// The run itself is not filtered (body.NAME.force_filter is the filter
// inside the coupling).
constexpr double kHeldLowPass = 0.002;

std::string caseHeld(const Scheme& sc, const Options& o, Row& r) {
  const std::string text = readFile(source("data/still_water.ini")) + "\n" +
                           readFile(source("data/bodies_test/barge_equation_of_motion.ini"));
  const auto d = parseScene(text, "still_water.ini + barge_equation_of_motion.ini",
                            withCommon(sc, o,
                                       {"body.barge.lock_x=true", "body.barge.lock_y=true", "body.barge.lock_rotation=true",
                                        "time.end_time=" + optionValueText(kHeldEnd)},
                                       true));
  const double weight = 500.0 * 0.3 * 0.1 * kG;  // rho_b W H g [N/m]
  analysis::Series fy;
  long column = -1;
  const auto s = run(d, fs::path(o.out) / sc.name / "held", sc.name + " held", [&](const Simulation& sim, const StepReport& st) {
    const auto& b = *sim.bodies().front();
    if (column < 0) {
      const auto cols = b.seriesColumns();
      for (std::size_t k = 0; k < cols.size(); ++k)
        if (cols[k] == "Fy") column = long(k);
      if (column < 0) throw std::runtime_error("the body writes no Fy column");
    }
    std::vector<double> row;
    b.appendSeries(row);
    fy.t.push_back(st.time);
    fy.y.push_back(row[std::size_t(column)]);
  });
  const auto w = analysis::windowStats(fy, 1.0, 3.0, weight);
  r["held_mean_over_weight"] = w.mean / weight;
  r["held_std_percent"] = 100.0 * w.std / weight;
  r["held_max_dev_percent"] = 100.0 * w.max_dev / weight;
  // The early window (1, 3] s holds the water's settling from the lattice
  // start: the force still climbs 2-3 % of the weight a second there, and
  // stops by 3 s. (3, 7] s is the settled water's noise.
  const auto ws = analysis::windowStats(fy, kHeldSettledFrom, kHeldEnd, weight);
  r["held_settled_mean_over_weight"] = ws.mean / weight;
  r["held_settled_std_percent"] = 100.0 * ws.std / weight;
  r["held_settled_max_dev_percent"] = 100.0 * ws.max_dev / weight;
  const analysis::Series lp = analysis::lowPass(fy, kHeldLowPass);
  r["held_lowpass_std_percent"] = 100.0 * analysis::windowStats(lp, 1.0, 3.0, weight).std / weight;
  r["held_settled_lowpass_std_percent"] = 100.0 * analysis::windowStats(lp, kHeldSettledFrom, kHeldEnd, weight).std / weight;
  r["held_ms_per_step"] = msPerStep(s);
  noteFailure(s, "held", r);
  return failureOf(s, "held");
}

// Free sloshing: the first mode's amplitude from the 13 gauges at every
// step; its period against linear theory and its damping ratio over six
// periods.
std::string caseSlosh(const Scheme& sc, const Options& o, Row& r) {
  const auto d = readScene(source("data/sloshing.ini"), withCommon(sc, o, {}));
  const double L = 0.7, h = 0.3, k = kPi / L;
  const double T1 = 2 * kPi / std::sqrt(kG * k * std::tanh(k * h));
  std::vector<double> xs;
  for (const auto& g : d.gauges) xs.push_back(d.vm.at("gauge." + g + ".x").as<double>());
  const auto kern = surfaceKernel(d.sim.l0);
  analysis::Series a1;
  const auto s = run(d, fs::path(o.out) / sc.name / "slosh", sc.name + " slosh", [&](const Simulation& sim, const StepReport& st) {
    std::vector<double> eta;
    for (double x : xs) eta.push_back(freeSurfaceLevel(sim.particles(), kern, x));
    a1.t.push_back(st.time);
    a1.y.push_back(analysis::standingModes(xs, eta, L, 3)[1]);
  });
  const auto f = analysis::decayFit(a1, 0.0, 6.0);
  r["slosh_period_s"] = f.period;
  r["slosh_linear_period_s"] = T1;
  r["slosh_damping_ratio"] = f.damping_ratio;
  r["slosh_amplitude_m"] = f.first;
  r["slosh_ratio_6_periods"] = f.ratio;
  r["slosh_ms_per_step"] = msPerStep(s);
  noteFailure(s, "slosh", r);
  return failureOf(s, "slosh");
}

// The oscillating tank with both models (seed Fig. 10): how far apart their
// roll histories are, against the roll amplitude.
std::string caseTank(const Scheme& sc, const Options& o, Row& r) {
  std::map<std::string, analysis::Series> roll;
  std::map<std::string, RunSummary> sum;
  analysis::Series loss;  // the passive solid's projection loss [W/m]
  std::string fail;
  for (const std::string model : {"passive_solid", "equation_of_motion"}) {
    // A scheme's body keys are the equation-of-motion hull force's
    // (hull_pressure, force_filter): the passive solid runs without them.
    const bool eom = model == "equation_of_motion";
    const auto d = readScene(source("data/oscillating_tank.ini"),
                             withCommon(sc, o, {"body.barge.model=" + model, "time.end_time=" + optionValueText(o.tank_duration)}, eom));
    auto& y = roll[model];
    // The passive solid's projection loss (bodies/passive_solid.hpp): the
    // energy its rigid projection takes each step, the model's own damping
    // (docs/pressure.md).
    sum[model] = run(d, fs::path(o.out) / sc.name / ("tank_" + model), sc.name + " tank " + model,
                     [&](const Simulation& sim, const StepReport& st) {
                       const auto& body = *sim.bodies().front();
                       y.t.push_back(st.time);
                       y.y.push_back(body.state().angle);
                       if (const auto* ps = dynamic_cast<const bodies::PassiveSolidBody*>(&body)) {
                         loss.t.push_back(st.time);
                         loss.y.push_back(ps->projectionLoss());
                       }
                     });
    if (!sum[model].completed) fail += (fail.empty() ? "" : "; ") + failureOf(sum[model], "tank " + model);
    if (!sum[model].completed && !r.count("tank_failed_at_s")) noteFailure(sum[model], "tank", r);
  }
  const double h = 0.005, t_from = std::min(2.0, 0.2 * o.tank_duration), deg = 180.0 / kPi;
  const auto& ps = roll["passive_solid"];
  const auto& es = roll["equation_of_motion"];
  const double t_end = std::min(ps.t.empty() ? 0.0 : ps.t.back(), es.t.empty() ? 0.0 : es.t.back());
  if (t_end > t_from + 2.0) {
    const auto a = analysis::resample(ps, t_from, t_end, h), b = analysis::resample(es, t_from, t_end, h);
    auto amplitude = [&](const std::vector<double>& y) {
      return analysis::settledAmplitude(analysis::amplitudesPerPeriod(y, h, 1.0));  // the forcing period, 1 s
    };
    const double amp = amplitude(a);
    r["tank_roll_amplitude_passive_deg"] = amp * deg;
    r["tank_roll_amplitude_eom_deg"] = amplitude(b) * deg;
    const double rms = analysis::rmsDifference(a, b);
    r["tank_rms_difference_deg"] = rms * deg;
    r["tank_rms_difference_percent"] = 100.0 * rms / amp;
    r["tank_window_end_s"] = t_end;
    const auto w = analysis::windowStats(loss, t_from, t_end, 0.0);
    if (w.samples > 0) r["tank_projection_loss_w_per_m"] = w.mean;
  }
  r["tank_ms_per_step"] = 0.5 * (msPerStep(sum["passive_solid"]) + msPerStep(sum["equation_of_motion"]));
  return fail;
}

const std::vector<std::string> kCases = {"dambreak", "held", "slosh", "tank"};

// ------------------------------------------------------------ the table

const std::vector<std::string> kColumns = {
    "impact_peak", "impact_peak_min", "impact_peak_max", "impact_peak_own_dt", "impact_runs", "impact_window_peak",
    "impact_window_peak_min", "impact_window_peak_max", "impact_impulse", "impact_after_impact", "impact_t_peak", "impact_arrival", "impact_level", "impact_low_percent", "dambreak_ms_per_step",
    "held_mean_over_weight", "held_std_percent", "held_max_dev_percent", "held_settled_mean_over_weight",
    "held_settled_std_percent", "held_settled_max_dev_percent", "held_lowpass_std_percent",
    "held_settled_lowpass_std_percent", "held_ms_per_step", "slosh_period_s",
    "slosh_linear_period_s", "slosh_damping_ratio", "slosh_amplitude_m", "slosh_ratio_6_periods", "slosh_ms_per_step",
    "tank_roll_amplitude_passive_deg", "tank_roll_amplitude_eom_deg", "tank_rms_difference_deg",
    "tank_rms_difference_percent", "tank_projection_loss_w_per_m", "tank_window_end_s", "tank_ms_per_step", "dambreak_failed_at_s",
    "held_failed_at_s", "slosh_failed_at_s", "tank_failed_at_s"};

std::string num(const Row& r, const std::string& k, int digits) {
  const auto it = r.find(k);
  if (it == r.end() || !std::isfinite(it->second)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, it->second);
  return b;
}

void writeTable(const std::vector<Scheme>& schemes, const std::vector<Row>& rows, const std::vector<std::string>& fails,
                const fs::path& out) {
  std::ofstream csv(out / "pressure_schemes.csv");
  std::ofstream md(out / "pressure_schemes.md");
  if (!csv || !md) throw std::runtime_error("cannot write the table in " + out.string());
  csv << "scheme,overrides";
  for (const auto& c : kColumns) csv << "," << c;
  csv << ",failure\n";
  csv.precision(10);
  for (std::size_t i = 0; i < schemes.size(); ++i) {
    std::string sets;
    for (const auto& kv : schemes[i].sets) sets += (sets.empty() ? "" : " ") + kv;
    csv << schemes[i].name << ",\"" << sets << "\"";
    for (const auto& c : kColumns) csv << "," << (rows[i].count(c) ? rows[i].at(c) : NAN);
    csv << ",\"" << fails[i] << "\"\n";
  }
  md << "Dam break: Lobovsky et al. (2014) sensor 1, P* = p/(rho g H), t* = t sqrt(g/H); the experiment's run "
        "peaks at 3.04 (t* 2.455), arrives at 2.443, level 0.681; its 100 runs' median peak 3.12 "
        "(2.5-97.5 %: 2.56-4.46). Each scheme's dam-break figures are medians over its runs with the step "
        "spread over +-5 % (the peak: median [smallest-largest], the peak at the scene's own step after "
        "\"own\"; below 0.02: the largest share). Held: the goal is a standard deviation of at most 1 % of the weight and a mean "
        "within 0.5 %, over t in (1, 3] s; settled: over (3, 7] s, after the water has settled from its lattice "
        "start; \"lp\": the standard deviation after a first-order low-pass of 2 ms on the recorded force (it "
        "lags the barge's 0.70 s roll by 1.0 deg; the run is not filtered). Sloshing: the goal is a damping ratio of at most 0.005 and the period within 2 % of linear "
        "theory. Tank: the goal is an RMS roll difference of at most 10 % of the amplitude; the passive "
        "projection loss is the mean power its rigid projection (eqs 18-22) takes from its particles, the model's "
        "own damping.\n\n";
  {
    // The experiment's run through the same reading (analysis::impactFigures).
    const auto e = analysis::impactFigures(
        analysis::readTwoColumns(source("data/reference/lobovsky2014/sensor1_run_fig18.dat")));
    char b[600];
    std::snprintf(b, sizeof b,
                  "The experiment's run read as the model's is: peak %.2f, mean over the best t* %.2f window "
                  "(\"%.2f window\") %.2f, impulse over t* %.1f from the arrival %.3f, mean from t* %.2f to %.2f "
                  "after the arrival (\"after impact\") %.3f.\n\n",
                  e.peak, analysis::kImpactWindow, analysis::kImpactWindow, e.window_peak, analysis::kImpulseSpan, e.impulse,
                  analysis::kImpactWindow, analysis::kAfterImpactEnd, e.after_impact);
    md << b;
  }
  md << "| scheme | peak P* (t*) | window peak | impulse | after impact | arrival t* | level P* | below 0.02 | held Fy mean/W | held std / max dev, lp | "
        "settled mean/W, std / max dev, lp | slosh T / T_lin | slosh zeta | slosh ratio 6 T | tank amplitude P / EoM | tank rms diff | passive projection loss | ms/step D/H/S/T |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < schemes.size(); ++i) {
    const Row& r = rows[i];
    // A failed case's first cell says when (its other cells are what the run
    // produced until then).
    auto mark = [&](const std::string& c, const std::string& cell) {
      return r.count(c + "_failed_at_s") ? "failed at " + num(r, c + "_failed_at_s", 2) + " s: " + cell : cell;
    };
    md << "| " << schemes[i].name << " | " << mark("dambreak", num(r, "impact_peak", 2)) << " [" << num(r, "impact_peak_min", 2)
       << "-" << num(r, "impact_peak_max", 2) << "], own " << num(r, "impact_peak_own_dt", 2) << " (" << num(r, "impact_t_peak", 2) << "), "
       << num(r, "impact_runs", 0) << " runs | " << num(r, "impact_window_peak", 2) << " [" << num(r, "impact_window_peak_min", 2)
       << "-" << num(r, "impact_window_peak_max", 2) << "] | " << num(r, "impact_impulse", 3) << " | "
       << num(r, "impact_after_impact", 3) << " | " << num(r, "impact_arrival", 3) << " | " << num(r, "impact_level", 3) << " | " << num(r, "impact_low_percent", 1)
       << " % | " << mark("held", num(r, "held_mean_over_weight", 4)) << " | " << num(r, "held_std_percent", 2) << " / "
       << num(r, "held_max_dev_percent", 1) << " %, " << num(r, "held_lowpass_std_percent", 2) << " | "
       << num(r, "held_settled_mean_over_weight", 4) << ", " << num(r, "held_settled_std_percent", 2) << " / "
       << num(r, "held_settled_max_dev_percent", 1) << " %, " << num(r, "held_settled_lowpass_std_percent", 2) << " | "
       << mark("slosh", num(r, "slosh_period_s", 3)) << " / "
       << num(r, "slosh_linear_period_s", 3) << " s | " << num(r, "slosh_damping_ratio", 4) << " | "
       << num(r, "slosh_ratio_6_periods", 3) << " | " << mark("tank", num(r, "tank_roll_amplitude_passive_deg", 1)) << " / "
       << num(r, "tank_roll_amplitude_eom_deg", 1) << " deg | " << num(r, "tank_rms_difference_deg", 2) << " deg ("
       << num(r, "tank_rms_difference_percent", 1) << " %) | " << num(r, "tank_projection_loss_w_per_m", 3)
       << " W/m | " << num(r, "dambreak_ms_per_step", 1) << " / "
       << num(r, "held_ms_per_step", 1) << " / " << num(r, "slosh_ms_per_step", 1) << " / "
       << num(r, "tank_ms_per_step", 1) << " |\n";
  }
  md << "\n";
  for (std::size_t i = 0; i < schemes.size(); ++i) {
    std::string sets;
    for (const auto& kv : schemes[i].sets) sets += (sets.empty() ? "" : " ") + ("`" + kv + "`");
    md << "- **" << schemes[i].name << "**: " << schemes[i].what << (sets.empty() ? "" : " (" + sets + ")") << ".";
    if (!fails[i].empty()) md << " Failed: " << fails[i] << ".";
    md << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  mps2d::preferPassiveOpenMpWaiting(argv);  // before any OpenMP region; see app/wait_policy.hpp
  Options o;
  std::vector<std::string> scheme_args, case_args;
  int threads = 0;
  po::options_description desc(
      "pressure_schemes: the four measurements of pressure (dam-break wall pressure against Lobovsky et al. "
      "2014, the held barge's force noise, free-sloshing period and damping, the two body models' roll difference) "
      "for each pressure scheme, in one table");
  desc.add_options()("help,h", "this help")("list", "print the built-in schemes and the cases")(
      "scheme", po::value(&scheme_args)->composing(),
      "a built-in scheme by name, or NAME:key=value,key=value (repeatable; default: every built-in one)")(
      "case", po::value(&case_args)->composing(), "dambreak, held, slosh or tank (repeatable; default: all four)")(
      "l0", po::value(&o.l0), "particle spacing of every run [m] (default: the scenes', 0.01)")(
      "impact-runs", po::value(&o.impact_runs),
      "dam-break runs per scheme, their step (time.dt: the scene's, or the scheme's if it sets one) spread "
      "evenly over +-5 %; the figures are medians (default 9; 1 runs that step alone)")(
      "tank-duration", po::value(&o.tank_duration), "simulated time of each oscillating-tank run [s] (default 10)")(
      "threads", po::value(&threads), "OpenMP threads (default: all, or OMP_NUM_THREADS)")(
      "out,o", po::value(&o.out), "output folder (default results/pressure_schemes)");
  po::variables_map vm;
  if (const auto stop = mps2d::bench::parseOptions("pressure_schemes", argc, argv, desc, vm)) return *stop;
  return mps2d::bench::exitCodeOf("pressure_schemes", [&]() -> int {
    if (vm.count("list")) {
      for (const auto& s : builtinSchemes()) std::printf("%-20s %s\n", s.name.c_str(), s.what.c_str());
      std::printf("cases: dambreak held slosh tank\n");
      return 0;
    }
    std::vector<Scheme> schemes;
    for (const auto& a : scheme_args) schemes.push_back(parseScheme(a));
    if (schemes.empty()) schemes = builtinSchemes();
    std::vector<std::string> cases = case_args.empty() ? kCases : case_args;
    for (const auto& c : cases)
      if (std::find(kCases.begin(), kCases.end(), c) == kCases.end())
        throw InputError("<command line>: --case " + c + ": no such case (dambreak, held, slosh, tank)");
    if (!(o.tank_duration >= 4.0))
      throw InputError("<command line>: --tank-duration " + std::to_string(o.tank_duration) + ": at least 4 s");
    if (o.impact_runs < 1 || o.impact_runs > 101)
      throw InputError("<command line>: --impact-runs " + std::to_string(o.impact_runs) + ": 1 to 101");
    if (vm.count("l0") && !(o.l0 > 0))
      throw InputError("<command line>: --l0 " + std::to_string(o.l0) + ": must be positive");
    if (threads > 0) omp_set_num_threads(threads);
    fs::create_directories(o.out);
    std::vector<Row> rows(schemes.size());
    std::vector<std::string> fails(schemes.size());
    for (std::size_t i = 0; i < schemes.size(); ++i) {
      for (const auto& c : cases) {
        const std::string f = c == "dambreak" ? caseDambreak(schemes[i], o, rows[i])
                              : c == "held"   ? caseHeld(schemes[i], o, rows[i])
                              : c == "slosh"  ? caseSlosh(schemes[i], o, rows[i])
                                              : caseTank(schemes[i], o, rows[i]);
        if (!f.empty()) fails[i] += (fails[i].empty() ? "" : "; ") + f;
      }
      // After every scheme, the schemes so far: a stopped sweep keeps what it measured.
      writeTable({schemes.begin(), schemes.begin() + long(i) + 1}, rows, fails, o.out);
    }
    std::cout << readFile((fs::path(o.out) / "pressure_schemes.md").string());
    return 0;
  });
}
