// The Table 1 sweep of the seed's section 3.2: 3 wave periods x 2 tides x
// {no body (data/flume.ini), passive solid, equations of motion
// (data/flume_breakwater.ini, body.breakwater.model)} = 18 cases, each a
// scene run with --set overrides, analysed with analysis/wave_analysis
// (heights at the gauges, wavelength from the phase between two gauges,
// the absorber's reflection, the transmissivity of eq 25), merged into one
// table (CSV + markdown); studies/plot_flume_sweep.py draws Fig. 13.
//
// A case is an index, so an existing engine runs them: --list prints them,
// --case K runs one into OUT/case_K/, --collect OUT merges. --jobs N runs
// them N at a time as child processes of this program (each with --case),
// then collects. studies/flume_sweep.slurm is the Slurm array version;
// GNU parallel: `flume_sweep --list | cut -f1 | parallel flume_sweep --case {} --out OUT`.
//
// What moves with the tide (depth 0.82 m low, 1.02 m high): the water
// (water.flume.height), the wavemaker's depth for its Biesel stroke
// (wavemaker.paddle.depth), the breakwater's centre (body.breakwater.y: same
// draft) and the mooring lines (their anchors slide out along the bed so each
// line keeps its angle, and its rest length grows so it keeps its stretch,
// i.e. its pretension: the excess buoyancy is the same at the same draft).
// The hinge stays on the bed (hinge_y of the scene), so the arm lengthens by
// the tide. The gauges and the absorber's end stay where they are; the
// absorber's default length follows the wave (one wavelength).
//
// The depth is laid on the lattice: with l0 = 0.04 m, 0.82 m is not a whole
// number of spacings and is run at the nearest multiple (0.84 m); the table
// gives both depths and the target wavelength at the depth run.
//
// Analysis window, one per wave (the same for its three cases, so eq 25
// compares like with like): from t_a = ramp + x_far / cg, when the end of
// the paddle's start ramp has reached the farthest gauge x_far travelling at
// the group velocity cg (linear theory at the depth run), to t_b =
// ramp / 2 + (2 x_end - x_far) / cg, when the middle of the ramp (half the
// amplitude) could be back at that gauge after a reflection from the flume's
// end wall x_end, or the end of the run if earlier. The absorber's
// reflection is measured after that, over [ramp + (2 x_end - x_far) / cg,
// end of run], by Mansard & Funke (1980) on the gauges g6, r1, r2 (0.3 and
// 0.8 m apart) with the incident wave's wavenumber by Stokes' third order
// for its height (separateWithAmplitudeDispersion); the body's own
// reflection would need a gauge pair in front of it (there is only g4) and
// is not given.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "studies/child_jobs.hpp"
#include "config/cli.hpp"
#include "analysis/roll_analysis.hpp"
#include "analysis/grid_convergence.hpp"
#include "analysis/wave_analysis.hpp"
#include "bodies/restraints.hpp"
#include "waves/wave_theory.hpp"
#include "studies/flume_sweep_table.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace mps2d;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The one piece of process state, as in app/main.cpp: a signal handler can
// reach nothing else. SIGINT or SIGTERM (Ctrl-C, a cluster's time limit)
// stops a case's run at the end of its step, with a checkpoint.
std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) { g_stop.store(true); }

// Seed Table 1 (model scale, Froude 1:10 of the prototype periods).
struct Wave {
  const char* tide;
  double depth, period, prototype, wavelength;  // wavelength: Table 1's
};
constexpr Wave kWaves[6] = {{"low", 0.82, 1.285, 4.0, 2.498},  {"low", 0.82, 1.479, 4.5, 3.162},
                            {"low", 0.82, 1.698, 5.0, 3.903},  {"high", 1.02, 1.272, 4.0, 2.498},
                            {"high", 1.02, 1.446, 4.5, 3.162}, {"high", 1.02, 1.638, 5.0, 3.903}};
const char* const kBodies[3] = {"none", "passive_solid", "equation_of_motion"};
constexpr int kCases = 18;

struct Case {
  int index = 0;
  Wave wave{};
  std::string body;
  int waveIndex() const { return index / 3; }
};

Case caseOf(int k) {
  if (k < 0 || k >= kCases)
    throw InputError("<command line>: --case " + std::to_string(k) + ": no such case (0 .. " +
                     std::to_string(kCases - 1) + "; see --list)");
  return {k, kWaves[k / 3], kBodies[k % 3]};
}

struct Options {
  std::string out = "results/flume_sweep";
  std::string scene_none = std::string(MPS2D_SOURCE_DIR) + "/data/flume.ini";
  std::string scene_body = std::string(MPS2D_SOURCE_DIR) + "/data/flume_breakwater.ini";
  double l0 = 0.0;  // 0: the scene's
  double duration = 20.0;
  std::vector<std::string> sets;
  int threads = 0;
  std::string calibrate_from;  // a sweep whose no-body cases set each wave's stroke gain
  double depth_lattice = 0.0;  // lay the depths on this spacing's lattice (0: the run's own l0)
  bool resume = false;         // --case K --resume: continue the case's run from its checkpoint
};

using bench::exact;
using bench::num;
using sweep::Row;
using sweep::readResult;
using sweep::strokeGain;
using sweep::val;
using sweep::collect;
using sweep::convergence;

/// depth on the lattice of spacing l0: itself when a whole number of
/// spacings, else the nearest multiple.
double depthOnLattice(double depth, double l0) {
  const double n = depth / l0;
  if (std::abs(n - std::round(n)) < 1e-9 * std::max(1.0, n)) return depth;
  return std::stod(num(std::max(1.0, std::round(n)) * l0));
}

// Keys the sweep sets itself: each has its own option.
const std::map<std::string, std::string> kSweepKeys = {
    {"domain.l0", "--l0"},
    {"time.end_time", "--duration"},
    {"water.flume.height", "the case's tide"},
    {"wavemaker.paddle.depth", "the case's tide"},
    {"wavemaker.paddle.period", "the case's wave"},
    {"body.breakwater.model", "the case's body model"}};
// Keys read from the scene (with --set) and moved with the tide.
const std::set<std::string> kTideKeys = {"body.breakwater.y", "body.breakwater.moorings"};

std::string keyOf(const std::string& set) { return set.substr(0, set.find('=')); }

void checkSets(const Options& o) {
  for (const auto& s : o.sets) {
    const auto it = kSweepKeys.find(keyOf(s));
    if (it != kSweepKeys.end())
      throw InputError("<command line>: --set '" + s + "': the sweep sets " + it->first + " itself (" + it->second + ")");
  }
  if (o.l0 < 0 || !std::isfinite(o.l0)) throw InputError("<command line>: --l0 " + num(o.l0) + ": must be > 0");
  if (o.depth_lattice < 0 || !std::isfinite(o.depth_lattice))
    throw InputError("<command line>: --depth-lattice " + num(o.depth_lattice) + ": must be > 0");
  if (!(o.duration > 0) || !std::isfinite(o.duration))
    throw InputError("<command line>: --duration " + num(o.duration) + ": must be > 0");
  if (!o.calibrate_from.empty()) {
    for (const auto& s : o.sets)
      if (keyOf(s) == "wavemaker.paddle.stroke_gain")
        throw InputError("<command line>: --set '" + s + "': with --calibrate-from the sweep sets the stroke gain itself");
    if (!fs::is_directory(o.calibrate_from))
      throw InputError("<command line>: --calibrate-from " + o.calibrate_from + ": no such folder");
  }
}

/// The paddle's stroke gain in a case's scene: 1 (the wavemaker's default)
/// when the scene and --set leave it unset.
double strokeGain(const SceneDescription& d) {
  const std::string k = "wavemaker.paddle.stroke_gain";
  return d.vm.count(k) ? d.vm[k].as<double>() : 1.0;
}

/// The stroke gain that brings wave c's incident height at 5 m (gauge g5,
/// no body) to the paddle's target: the calibration sweep's gain times
/// target / measured. Heights are linear in the stroke to first order, so
/// one calibration run lands within the wave's nonlinearity (a few per cent
/// at H/L = 0.08; the calibrated no-body run measures what it achieved).
double calibratedGain(const Options& o, const Case& c, double l0, double target) {
  const int base = 3 * c.waveIndex();
  const fs::path dir = fs::path(o.calibrate_from) / ("case_" + std::to_string(base));
  const Row r = readResult(dir);
  const std::string f = (dir / "result.csv").string();
  if (std::abs(val(r, "l0_m") - l0) > 1e-12)
    throw InputError(f + ": l0_m = " + r.at("l0_m") + ", this sweep's l0 = " + num(l0) +
                     ": calibrate at the spacing you run (the losses depend on it)");
  if (r.at("body") != "none") throw InputError(f + ": body = " + r.at("body") + ": the calibration is the empty flume's");
  const double H5 = val(r, "H_g5_m"), g_old = strokeGain(r);
  if (!(H5 > 0) || !std::isfinite(H5) || !(g_old > 0))
    throw InputError(f + ": H_g5_m = " + r.at("H_g5_m") + ": no incident height to calibrate on");
  if (!(target > 0))
    throw InputError("wavemaker.paddle.wave_height = " + num(target) + ": --calibrate-from needs a target wave height");
  return g_old * target / H5;
}

struct CaseScene {
  SceneDescription d;
  std::vector<std::string> overrides;
  double depth = 0.0;  ///< as run
};

/// The case's scene: the scene file with the user's --set, the tide, the
/// wave and the body model. InputError on bad input, before anything runs.
CaseScene caseScene(const Options& o, const Case& c) {
  const std::string& file = c.body == "none" ? o.scene_none : o.scene_body;
  const SceneDescription base = readScene(file, o.sets);  // the scene's own depth, body place and lines
  const double l0 = o.l0 > 0 ? o.l0 : base.sim.l0;
  CaseScene cs;
  // A grid-convergence study runs one depth at every spacing: the one on
  // the coarsest lattice (--depth-lattice), a multiple of the finer ones.
  const double lattice = o.depth_lattice > 0 ? o.depth_lattice : l0;
  const double ratio = lattice / l0;
  if (o.depth_lattice > 0 && std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
    throw InputError("<command line>: --depth-lattice " + num(o.depth_lattice) + ": not a whole multiple of l0 = " + num(l0));
  cs.depth = depthOnLattice(c.wave.depth, lattice);
  auto& v = cs.overrides;
  v = {"domain.l0=" + num(l0), "time.end_time=" + num(o.duration), "water.flume.height=" + num(cs.depth),
       "wavemaker.paddle.depth=" + num(cs.depth), "wavemaker.paddle.period=" + num(c.wave.period)};
  if (!base.vm.count("water.flume.height") || !base.vm.count("wavemaker.paddle.depth"))
    throw InputError(file + ": the sweep needs [water.flume] and [wavemaker.paddle]");
  if (c.body != "none") {
    if (!base.vm.count("body.breakwater.y")) throw InputError(file + ": the sweep needs [body.breakwater]");
    const double dy = cs.depth - base.vm["water.flume.height"].as<double>();
    const double yc = base.vm["body.breakwater.y"].as<double>(), xc = base.vm["body.breakwater.x"].as<double>();
    v.push_back("body.breakwater.model=" + c.body);
    v.push_back("body.breakwater.y=" + num(yc + dy));
    const std::string key = "body.breakwater.moorings";
    const auto lines = bodies::parseMoorings(base.vm[key].as<std::string>(), OptionSource{file}, key);
    std::string m;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto& s = lines[i];
      const double ax = xc + s.attachment.x(), ay = yc + s.attachment.y();  // attachment at rest
      const double h = ax - s.anchor.x(), rise = ay - s.anchor.y();
      if (!(rise > 0))
        throw InputError(file + ": key '" + key + "': mooring line " + std::to_string(i + 1) +
                         " does not rise from its anchor: the sweep cannot move it with the tide");
      const double f = (rise + dy) / rise, length = std::hypot(h, rise), stretch = length - s.rest_length;
      m += (i ? "; " : "") + num(ax - h * f) + " " + num(s.anchor.y()) + " " + num(s.attachment.x()) + " " +
           num(s.attachment.y()) + " " + num(s.stiffness) + " " + num(length * f - stretch);
    }
    if (!lines.empty()) v.push_back(key + "=" + m);
  }
  for (const auto& s : o.sets)
    if (!kTideKeys.count(keyOf(s))) v.push_back(s);
  if (!o.calibrate_from.empty()) {
    const double H = base.vm.count("wavemaker.paddle.wave_height") ? base.vm["wavemaker.paddle.wave_height"].as<double>() : 0.0;
    v.push_back("wavemaker.paddle.stroke_gain=" + exact(calibratedGain(o, c, l0, H)));
  }
  cs.d = readScene(file, v);
  return cs;
}

// ------------------------------------------------------------ the window

struct Window {
  double cg = 0, ramp = 0, x_far = 0, x_end = 0, ta = 0, tb = 0, late = 0, end = 0;
};

double key(const SceneDescription& d, const std::string& k) {
  if (!d.vm.count(k)) throw InputError(d.path + ": the sweep needs the key '" + k + "'");
  return d.vm[k].as<double>();
}

const std::vector<std::string> kGauges = {"g4", "g5", "g6"}, kTriple = {"g6", "r1", "r2"};

Window windowOf(const SceneDescription& d, double period, double depth, double duration) {
  Window w;
  const double g = std::abs(d.sim.gravity.y());
  w.cg = waves::groupVelocity(period, depth, g);
  w.ramp = period * key(d, "wavemaker.paddle.ramp_periods");
  w.x_end = key(d, "tank.main.x") + key(d, "tank.main.width");
  for (const auto& n : {"g4", "g5", "g6", "r1", "r2"})
    if (d.vm.count(std::string("gauge.") + n + ".x")) w.x_far = std::max(w.x_far, key(d, std::string("gauge.") + n + ".x"));
  w.ta = w.ramp + w.x_far / w.cg;
  w.tb = std::min(duration, 0.5 * w.ramp + (2.0 * w.x_end - w.x_far) / w.cg);
  w.late = w.ramp + (2.0 * w.x_end - w.x_far) / w.cg;
  w.end = duration;
  return w;
}

// ------------------------------------------------------------ one case

/// Columns of a series CSV (its first column the time): every column of
/// `want` (std::runtime_error naming the file and the column when one is
/// missing) and those of `optional` the file has (the caller decides what
/// a missing one means).
std::map<std::string, analysis::Series> readSeries(const fs::path& csv, const std::vector<std::string>& want,
                                                   const std::vector<std::string>& optional = {}) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error("cannot read " + csv.string());
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  std::vector<std::pair<std::string, std::size_t>> at;  // (column, its index), in the order asked
  for (const auto& w : want) {
    const auto it = std::find(cols.begin(), cols.end(), w);
    if (it == cols.end()) throw std::runtime_error(csv.string() + ": no column " + w);
    at.emplace_back(w, std::size_t(it - cols.begin()));
  }
  for (const auto& w : optional) {
    const auto it = std::find(cols.begin(), cols.end(), w);
    if (it != cols.end()) at.emplace_back(w, std::size_t(it - cols.begin()));
  }
  std::map<std::string, analysis::Series> s;
  for (const auto& [w, i] : at) s[w];  // a column with no rows is there, empty
  std::vector<double> row(cols.size());
  while (std::getline(in, line)) {
    const char* p = line.c_str();
    for (std::size_t i = 0; i < cols.size(); ++i) {
      char* e = nullptr;
      row[i] = std::strtod(p, &e);
      p = *e == ',' ? e + 1 : e;
    }
    for (const auto& [w, i] : at) {
      s[w].t.push_back(row[0]);
      s[w].y.push_back(row[i]);
    }
  }
  return s;
}

constexpr double kSample = 0.005;  // [s] uniform resampling of the variable-step series

// still_at_start: the series starts after the first step; t = 0 is the
// still water, eta = 0 (a gauge); otherwise the first value stands for t = 0.
analysis::UniformSeries uniform(const analysis::Series& s, double t1, bool still_at_start = true) {
  analysis::UniformSeries u;
  u.t0 = 0.0;
  u.dt = kSample;
  analysis::Series z = s;
  z.t.insert(z.t.begin(), 0.0);
  z.y.insert(z.y.begin(), still_at_start || s.y.empty() ? 0.0 : s.y.front());
  u.y = analysis::resample(z, 0.0, t1, kSample);
  return u;
}

/// The window of a case; InputError when the run is too short to hold one
/// period of it (nothing would be measured).
Window checkedWindow(const Options& o, const Case& c, const CaseScene& cs) {
  const Window w = windowOf(cs.d, c.wave.period, cs.depth, o.duration);
  if (w.tb - w.ta < c.wave.period) {
    const double need = w.ta + c.wave.period;
    throw InputError("<command line>: --duration " + num(o.duration) + ": case " + std::to_string(c.index) +
                     " is analysed from t = " + num(w.ta, 4) + " s (the end of the paddle's start ramp at the gauge at " +
                     num(w.x_far, 4) + " m) and needs at least one period after it: --duration " + num(need, 4) +
                     (need > 0.5 * w.ramp + (2.0 * w.x_end - w.x_far) / w.cg
                          ? " (longer than the time the end wall's reflection takes to return: a longer flume is needed)"
                          : " or more"));
  }
  return w;
}

/// What the analysis needs of a finished run (runScene's summary, or the
/// result.csv of an earlier analysis for --reanalyse).
struct CaseRun {
  fs::path csv;
  double sim_time = 0.0, wall_seconds = 0.0;
  long steps = 0;
  std::size_t particles = 0;
  std::string failure;  ///< empty when the run completed
};

/// A run that failed is analysed up to one period before it failed (the
/// blow-up's onset excluded), when that leaves at least two periods of the
/// window: the transmissivity of a run that breaks down at 14 s of 20 is
/// still measured over the waves before. Otherwise there is nothing to
/// analyse (nullopt).
std::optional<Window> windowBefore(const Window& w, const CaseRun& run, double period) {
  if (run.failure.empty()) return w;
  const auto tb = analysis::windowEndBefore(w.ta, w.tb, run.sim_time, period, 2.0);
  if (!tb) return std::nullopt;
  Window cut = w;
  cut.tb = *tb;
  cut.end = std::min(w.end, run.sim_time - period);  // the absorber's reflection window too
  return cut;
}

/// Why windowBefore gave nothing: said when a failed run is not analysed.
std::string notAnalysed(const Window& w, const CaseRun& run, double period) {
  return "not analysed: the run failed at t = " + num(run.sim_time, 5) + " s; the window [" + num(w.ta, 4) + ", " +
         num(w.tb, 4) + "] s up to one period before that (" + num(run.sim_time - period, 5) +
         " s) holds less than two periods (" + num(2.0 * period, 4) + " s)";
}

/// The gauge columns the analysis reads: g4, g5, g6 (InputError naming the
/// scene and key when one is missing) and, when the scene has them, the
/// reflection triple's r1 and r2.
struct GaugeColumns {
  std::vector<std::string> columns;  ///< gauge_g4, gauge_g5, gauge_g6[, gauge_r1, gauge_r2]
  bool triple = false;               ///< r1 and r2 are there (the absorber's reflection is measured)
};
GaugeColumns gaugeColumns(const SceneDescription& d) {
  GaugeColumns g;
  for (const auto& n : kGauges) {
    key(d, "gauge." + n + ".x");
    g.columns.push_back("gauge_" + n);
  }
  g.triple = d.vm.count("gauge.r1.x") && d.vm.count("gauge.r2.x");
  if (g.triple)
    for (const auto& n : {"r1", "r2"}) g.columns.push_back(std::string("gauge_") + n);
  return g;
}

/// The analysis needs the gauges g4, g5 and g6: a scene without one fails
/// here (InputError), before its run, not after it.
void checkGauges(const SceneDescription& d) { gaugeColumns(d); }

int analyseCase(const Options& o, const Case& c, const CaseScene& cs, const Window& w, const fs::path& dir,
                const CaseRun& run);

int runCase(const Options& o, int k) {
  const Case c = caseOf(k);
  CaseScene cs = caseScene(o, c);
  const auto& d = cs.d;
  const Window w = checkedWindow(o, c, cs);
  checkGauges(d);
  const fs::path dir = fs::path(o.out) / ("case_" + std::to_string(k));
  fs::create_directories(dir);
  fs::remove(dir / "result.csv");
  RunControl ctl;
  ctl.command_line = "flume_sweep --case " + std::to_string(k) + (o.resume ? " --resume" : "");
  ctl.overrides = cs.overrides;
  // A stopped case (a cluster job's time limit, Ctrl-C) continues from the
  // checkpoint its run left (README, "Checkpoints"); the checkpoint holds the
  // scene and overrides, which must be this case's. The wall time and steps
  // count every part of the run.
  ctl.resume = o.resume;
  ctl.stop = &g_stop;
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  std::fprintf(stderr, "case %d: %s tide (depth %g m), T = %g s (prototype %g s), body %s, l0 = %g m, %g s\n", k,
               c.wave.tide, cs.depth, c.wave.period, c.wave.prototype, c.body.c_str(), d.sim.l0, o.duration);
  std::string shown;
  for (const auto& v : cs.overrides) shown += " --set '" + v + "'";
  std::fprintf(stderr, "case %d: %s%s\n", k, (c.body == "none" ? o.scene_none : o.scene_body).c_str(), shown.c_str());
  const RunSummary sum = runScene(d, dir, ctl);
  const CaseRun run{sum.csv, sum.sim_time, sum.wall_seconds, sum.steps, sum.particles, sum.failure};
  if (!sum.completed && g_stop.load()) {
    // Stopped, not failed: nothing to analyse yet.
    std::fprintf(stderr, "case %d: stopped: %s\ncase %d: continue with flume_sweep --case %d --resume and the same options\n",
                 k, sum.failure.c_str(), k, k);
    return 1;
  }
  if (!sum.completed) {
    std::fprintf(stderr, "case %d: the run failed: %s\n", k, sum.failure.c_str());
    if (!windowBefore(w, run, c.wave.period)) {
      std::fprintf(stderr, "case %d: %s\n", k, notAnalysed(w, run, c.wave.period).c_str());
      return 1;
    }
    std::fprintf(stderr, "case %d: analysed up to one period before the failure\n", k);
  }
  return analyseCase(o, c, cs, w, dir, run);
}

/// The last time in a series CSV (its first column).
double lastSeriesTime(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return std::strtod(last.c_str(), nullptr);
}

/// The run of a case analysed before (its result.csv in dir), checked
/// against this invocation's options: InputError when it ran with another
/// spacing, duration, stroke gain or body.
CaseRun previousRun(const Options& o, const Case& c, const CaseScene& cs, const fs::path& dir, const fs::path& csv) {
  const Row old = readResult(dir);
  const double gain = strokeGain(cs.d), old_gain = strokeGain(old);
  if (std::abs(val(old, "l0_m") - cs.d.sim.l0) > 1e-12 || std::abs(val(old, "duration_s") - o.duration) > 1e-9 ||
      std::abs(old_gain - gain) > 1e-12 * gain || old.at("body") != c.body)
    throw InputError((dir / "result.csv").string() + ": run with l0 " + old.at("l0_m") + ", duration " +
                     old.at("duration_s") + ", stroke gain " + num(old_gain) + ", body " + old.at("body") +
                     "; give --reanalyse the options the sweep ran with (now l0 " + num(cs.d.sim.l0) + ", duration " +
                     num(o.duration) + ", gain " + num(gain) + ")");
  if (!fs::exists(csv)) throw InputError(dir.string() + ": no " + csv.filename().string() + " to analyse");
  const bool failed = old.count("failure") && !old.at("failure").empty();
  return CaseRun{csv, failed ? lastSeriesTime(csv) : o.duration, val(old, "wall_s"), long(val(old, "steps")),
                 std::size_t(val(old, "particles")), failed ? old.at("failure") : std::string()};
}

/// --reanalyse: the analysis of cases already run, from their series, with
/// this build's analysis (the options must be the sweep's, which the
/// scene's l0, duration and stroke gain are checked against).
int reanalyse(const Options& o, const std::vector<int>& cases) {
  int done = 0;
  for (int k : cases) {
    const fs::path dir = fs::path(o.out) / ("case_" + std::to_string(k));
    const Case c = caseOf(k);
    const CaseScene cs = caseScene(o, c);
    const Window w = checkedWindow(o, c, cs);
    const fs::path csv = dir / (cs.d.vm["output.stem"].as<std::string>() + "_series.csv");
    CaseRun run;
    if (!fs::exists(dir / "result.csv")) {
      // A failed run (no result.csv): its log says why; analysed up to
      // before the failure if that leaves enough of the window. A series
      // that reaches the duration without a result.csv is a run completed
      // outside the sweep (continued with mps2d run --resume after the
      // sweep was stopped): analysed whole, its wall time unknown.
      std::ifstream log(dir / "log.txt");
      std::string line, failure;
      const std::string tag = "case " + std::to_string(k) + ": the run failed: ";
      while (std::getline(log, line))
        if (line.rfind(tag, 0) == 0) failure = line.substr(tag.size());
      if (!fs::exists(csv)) continue;
      const double last = lastSeriesTime(csv);
      if (failure.empty() && last >= o.duration - 1e-9) {
        std::fprintf(stderr, "case %d: no result.csv, but its series reaches %g s: analysed as a completed run\n", k,
                     last);
        run = CaseRun{csv, o.duration, kNaN, 0, 0, ""};
      } else if (!failure.empty()) {
        run = CaseRun{csv, last, kNaN, 0, 0, failure};
      } else {
        continue;
      }
    } else {
      run = previousRun(o, c, cs, dir, csv);
    }
    if (!windowBefore(w, run, c.wave.period)) {
      // Not analysed, as runCase does not: a result.csv of an earlier
      // analysis, which this one would not make, is not left to be collected.
      std::fprintf(stderr, "case %d: %s\n", k, notAnalysed(w, run, c.wave.period).c_str());
      fs::remove(dir / "result.csv");
      continue;
    }
    analyseCase(o, c, cs, w, dir, run);
    ++done;
  }
  if (done == 0)
    throw InputError("--reanalyse: no case to analyse in " + o.out +
                     " (no case_K/result.csv, nor a failed run with two periods of its window before the failure)");
  return collect(o.out);
}

/// What one case's analysis works on, and the result row it fills in order.
struct CaseAnalysis {
  const Options& o;
  const Case& c;
  const CaseScene& cs;
  const CaseRun& run;
  const SceneDescription& d;
  Window w;                          ///< the window, cut before a failure
  double T, g, L, kw;                ///< period, gravity, linear wavelength and wavenumber
  std::vector<std::string> gauges = {};  ///< every gauge column
  bool triple = false;               ///< the three gauges of the reflection analysis are there
  std::string hold = {};             ///< the breakwater's hold ("" without it)
  std::vector<std::string> motion = {}, forces = {};  ///< its columns
  std::map<std::string, analysis::Series> series = {};
  std::map<std::string, analysis::UniformSeries> u = {};  ///< the gauges, resampled
  std::map<std::string, analysis::HarmonicFit> fits = {};  ///< g4, g5, g6's harmonics, fitted once
  std::map<std::string, std::string> r = {};
  std::vector<std::string> order = {};
  std::string notes = {};

  void put(const std::string& name, const std::string& value) {
    order.push_back(name);
    r[name] = value;
  }
  void note(const std::string& s) {
    notes += (notes.empty() ? "" : "; ") + s;
    std::fprintf(stderr, "case %d: %s\n", c.index, s.c_str());
  }
};

/// The case's parameters, first in the row.
void putCaseParameters(CaseAnalysis& x) {
  const auto& c = x.c;
  x.put("case", std::to_string(c.index));
  x.put("tide", c.wave.tide);
  x.put("depth_table_m", num(c.wave.depth));
  x.put("depth_m", num(x.cs.depth));
  x.put("period_s", num(x.T));
  x.put("prototype_period_s", num(c.wave.prototype));
  x.put("body", c.body);
  x.put("l0_m", num(x.d.sim.l0));
  x.put("duration_s", num(x.o.duration));
  x.put("stroke_gain", exact(strokeGain(x.d)));
  x.put("table1_wavelength_m", num(c.wave.wavelength));
  x.put("target_wavelength_m", exact(x.L));
  x.put("group_velocity_m_s", exact(x.w.cg));
  x.put("window_start_s", exact(x.w.ta));
  x.put("window_end_s", exact(x.w.tb));
  std::string failure = x.run.failure;
  std::replace(failure.begin(), failure.end(), ',', ';');
  x.put("failure", failure);
}

/// Each gauge's zero-crossing and first-harmonic heights, the wave period at
/// g4, and without the body the wavelength from the phase between g4 and g6
/// and the length Stokes' third order gives the height at 5 m.
void analyseGauges(CaseAnalysis& x) {
  const Window& w = x.w;
  for (const auto& n : kGauges) {
    const auto& s = x.u["gauge_" + n];
    double H = kNaN, H1 = kNaN;
    // With the body, g5 stands in it and reads the water under its bottom,
    // not a wave (data/flume_breakwater.ini): the incident height is the
    // no-body case's.
    if (!(n == "g5" && x.c.body != "none")) {
      try {
        H = analysis::zeroUpCrossing(s, w.ta, w.tb).mean_height;
      } catch (const std::exception& e) {
        x.note(n + " zero crossing: " + e.what());
      }
      try {
        const auto f = analysis::fitHarmonics(s, x.T, w.ta, w.tb, 3);
        H1 = 2.0 * f.amplitude(1);
        x.fits[n] = f;
      } catch (const std::exception& e) {
        x.note(n + " harmonics: " + e.what());
      }
    }
    x.put("x_" + n + "_m", num(key(x.d, "gauge." + n + ".x")));
    x.put("H_" + n + "_m", exact(H));
    x.put("H1_" + n + "_m", exact(H1));
  }
  double period = kNaN;
  try {
    period = analysis::dominantWavePeriod(x.u["gauge_g4"], w.ta, w.tb, 0.5 * x.T, 2.0 * x.T);
  } catch (const std::exception& e) {
    x.note(std::string("period: ") + e.what());
  }
  x.put("measured_period_s", exact(period));
  // Wavelength of the incident wave: phase between g4 and g6 without the
  // body (with it, the body stands between them).
  double Lm = kNaN;
  if (x.c.body == "none" && x.fits.count("g4") && x.fits.count("g6"))
    Lm = analysis::wavelengthFromPhase(x.fits["g4"].z[0], x.fits["g6"].z[0],
                                       key(x.d, "gauge.g6.x") - key(x.d, "gauge.g4.x"), x.L);
  x.put("measured_wavelength_m", exact(Lm));
  // The length a wave of the measured height has by Stokes' third order
  // (amplitude dispersion): Table 1's lengths are linear theory's.
  double L3 = kNaN;
  if (x.c.body == "none" && x.fits.count("g5"))
    L3 = waves::stokesThirdOrderWavelength(2.0 * std::abs(x.fits["g5"].z[0]), x.T, x.cs.depth, x.g);
  x.put("stokes3_wavelength_m", exact(L3));
}

/// The absorber's reflection (Mansard & Funke on g6, r1, r2) over the time
/// after the end wall's reflection has come back to them.
void analyseReflection(CaseAnalysis& x) {
  const Window& w = x.w;
  double kr = kNaN;
  if (!x.run.failure.empty())
    x.note("the run failed at t = " + num(x.run.sim_time, 5) + " s; analysed over [" + num(w.ta, 4) + ", " +
           num(w.tb, 4) + "] s, up to one period before");
  if (x.triple && w.end - w.late < x.T) {
    x.note("no absorber reflection: the end wall's reflection is back at the gauges g6, r1, r2 at " + num(w.late, 4) +
           " s, less than one period before the end of the run");
  } else if (x.triple) {
    try {
      std::vector<analysis::UniformSeries> rec;
      std::vector<double> xs;
      for (const auto& n : kTriple) {
        rec.push_back(x.u["gauge_" + n]);
        xs.push_back(key(x.d, "gauge." + n + ".x"));
      }
      // The incident wave's own length (Stokes' third order for its height),
      // not linear theory's: the steepest wave is 5.5 % longer, which the
      // separation would read as reflection (wave_analysis.hpp).
      auto kOfHeight = [&](double H) {
        return 2.0 * M_PI / (H > 0.0 ? waves::stokesThirdOrderWavelength(H, x.T, x.cs.depth, x.g) : x.L);
      };
      kr = analysis::separateWithAmplitudeDispersion(rec, xs, x.T, kOfHeight, w.late, w.end).reflection_coefficient;
    } catch (const std::exception& e) {
      x.note(std::string("reflection over [") + num(w.late, 4) + ", " + num(w.end, 4) + "] s: " + e.what());
    }
  }
  x.put("reflection_window_start_s", exact(w.late));
  x.put("absorber_reflection", exact(kr));
}

/// The second harmonic without the body: bound (Stokes, wavenumber 2k) and
/// free (dispersion at 2 omega) parts from the gauges along the flume; the
/// free part against the first harmonic tests the first-order paddle
/// (Madsen's correction is advised above 10 %).
void analyseSecondHarmonic(CaseAnalysis& x) {
  double b2 = kNaN, f2 = kNaN, s2 = kNaN, r2 = kNaN;
  if (x.c.body == "none" && x.fits.count("g5")) {
    try {
      std::vector<double> xs;
      std::vector<std::complex<double>> zs;
      for (const auto& n : x.gauges) {
        const std::string name = n.substr(6);  // gauge_g4 -> g4
        xs.push_back(key(x.d, "gauge." + name + ".x"));
        // g4, g5 and g6 are fitted above; the triple's r1 and r2 here.
        const auto it = x.fits.find(name);
        zs.push_back(it != x.fits.end() ? it->second.z[1]
                                        : analysis::fitHarmonics(x.u[n], x.T, x.w.ta, x.w.tb, 3).z[1]);
      }
      const double k2 = 2.0 * M_PI / waves::wavelength(0.5 * x.T, x.cs.depth, x.g);
      const auto bf = analysis::separateBoundFree(xs, zs, 2.0 * x.kw, k2);
      const double a1 = std::abs(x.fits["g5"].z[0]);
      b2 = std::abs(bf.bound);
      f2 = std::abs(bf.free);
      s2 = waves::stokesSecondHarmonicAmplitude(2.0 * a1, x.T, x.cs.depth, x.g);
      r2 = f2 / a1;
    } catch (const std::exception& e) {
      x.note(std::string("second harmonic: ") + e.what());
    }
  }
  x.put("second_bound_m", exact(b2));
  x.put("second_stokes_bound_m", exact(s2));
  x.put("second_free_m", exact(f2));
  x.put("free_second_to_first", exact(r2));
}

/// The breakwater's motion over the same window, for the seed's statements:
/// "inclined toward the waves" is the mean roll (theta is counter-clockwise,
/// so theta > 0 leans the top toward the paddle at x = 0, into the waves) and
/// "moved elliptically" the orbit of its centre from the first harmonics of
/// x and y (ratio 0: along a line or the hinge's short arc; 1: a circle);
/// and the hold's load.
void analyseMotion(CaseAnalysis& x) {
  const Window& w = x.w;
  x.put("hold", x.hold);
  try {
    std::map<std::string, analysis::UniformSeries> mu;
    for (const auto& n : x.motion) {
      const auto it = x.series.find(n);
      if (it == x.series.end()) throw std::runtime_error(x.run.csv.string() + ": no column " + n);
      mu[n] = uniform(it->second, std::min(x.o.duration, x.run.sim_time), false);
    }
    const auto fx = analysis::fitHarmonics(mu["breakwater_x"], x.T, w.ta, w.tb, 3);
    const auto fy = analysis::fitHarmonics(mu["breakwater_y"], x.T, w.ta, w.tb, 3);
    const auto ft = analysis::fitHarmonics(mu["breakwater_theta"], x.T, w.ta, w.tb, 3);
    const auto orbit = analysis::orbitEllipse(fx.z[0], fy.z[0]);
    x.put("roll_mean_deg", exact(ft.mean * 180.0 / M_PI));
    x.put("roll_amplitude_deg", exact(ft.amplitude(1) * 180.0 / M_PI));
    x.put("surge_mean_m", exact(fx.mean - key(x.d, "body.breakwater.x")));
    x.put("surge_amplitude_m", exact(fx.amplitude(1)));
    x.put("heave_mean_m", exact(fy.mean - key(x.d, "body.breakwater.y")));
    x.put("heave_amplitude_m", exact(fy.amplitude(1)));
    x.put("orbit_ratio", exact(orbit.ratio));
    x.put("orbit_angle_deg", exact(orbit.angle * 180.0 / M_PI));
    // The hold's load: the largest hinge force or line tension, and for
    // lines the fraction of the window with a slack line (tension 0).
    const auto range = analysis::windowSamples(mu[x.motion[0]], w.ta, w.tb);
    double fmax = 0.0;
    std::size_t slack = 0;
    for (std::size_t i = range.first; i < range.last; ++i) {
      const double f0 = mu[x.forces[0]].y[i], f1 = mu[x.forces[1]].y[i];
      if (x.hold == "moorings") {
        fmax = std::max({fmax, f0, f1});
        slack += (f0 <= 0.0 || f1 <= 0.0) ? 1 : 0;
      } else {
        fmax = std::max(fmax, std::hypot(f0, f1));
      }
    }
    x.put("hold_max_force_N_m", exact(fmax));
    x.put("slack_fraction", exact(x.hold == "moorings" ? double(slack) / double(range.last - range.first) : kNaN));
  } catch (const std::exception& e) {
    x.note(std::string("breakwater motion: ") + e.what());
  }
}

int analyseCase(const Options& o, const Case& c, const CaseScene& cs, const Window& w_full, const fs::path& dir,
                const CaseRun& run) {
  const int k = c.index;
  const auto cut = windowBefore(w_full, run, c.wave.period);
  if (!cut) throw std::logic_error("case " + std::to_string(k) + ": " + notAnalysed(w_full, run, c.wave.period));
  const auto& d = cs.d;
  const double T = c.wave.period, g = std::abs(d.sim.gravity.y());
  const double L = waves::wavelength(T, cs.depth, g);
  CaseAnalysis x{o, c, cs, run, d, *cut, T, g, L, 2.0 * M_PI / L};
  const GaugeColumns gc = gaugeColumns(d);
  x.gauges = gc.columns;
  x.triple = gc.triple;
  // The breakwater's columns (its motion): centre, roll and the hold's two
  // forces.
  if (c.body != "none") {
    x.hold = d.vm["body.breakwater.hold"].as<std::string>();
    x.forces = x.hold == "moorings" ? std::vector<std::string>{"breakwater_mooring1_T", "breakwater_mooring2_T"}
                                    : std::vector<std::string>{"breakwater_hinge_Fx", "breakwater_hinge_Fy"};
    x.motion = {"breakwater_x", "breakwater_y", "breakwater_theta"};
    x.motion.insert(x.motion.end(), x.forces.begin(), x.forces.end());
  }
  // One read of the series: the gauges must be there; a missing body
  // column is a note of the motion's analysis.
  x.series = readSeries(run.csv, x.gauges, x.motion);
  for (const auto& n : x.gauges) x.u[n] = uniform(x.series[n], std::min(o.duration, run.sim_time));
  putCaseParameters(x);
  if (x.w.tb - x.w.ta < 2.0 * T)
    x.note("the window [" + num(x.w.ta, 4) + ", " + num(x.w.tb, 4) +
           "] s holds less than two periods: the zero-crossing height needs two up-crossings");
  analyseGauges(x);
  analyseReflection(x);
  analyseSecondHarmonic(x);
  if (c.body != "none") analyseMotion(x);
  x.put("wall_s", num(run.wall_seconds, 6));
  x.put("particles", std::to_string(run.particles));
  x.put("steps", std::to_string(run.steps));
  std::replace(x.notes.begin(), x.notes.end(), ',', ';');
  x.put("notes", x.notes);
  std::ofstream out(dir / "result.csv");
  for (std::size_t i = 0; i < x.order.size(); ++i) out << (i ? "," : "") << x.order[i];
  out << "\n";
  for (std::size_t i = 0; i < x.order.size(); ++i) out << (i ? "," : "") << x.r[x.order[i]];
  out << "\n";
  if (!out) throw std::runtime_error("cannot write " + (dir / "result.csv").string());
  std::fprintf(stderr, "case %d: done in %.1f s; window [%.3f, %.3f] s; H at g4, g5, g6 = %s, %s, %s m -> %s\n", k,
               run.wall_seconds, x.w.ta, x.w.tb, num(std::stod(x.r["H_g4_m"]), 4).c_str(),
               num(std::stod(x.r["H_g5_m"]), 4).c_str(), num(std::stod(x.r["H_g6_m"]), 4).c_str(),
               (dir / "result.csv").c_str());
  return 0;
}

// ------------------------------------------------------------ --jobs

int runJobs(const Options& o, const std::vector<int>& cases, int jobs) {
  if (jobs < 1 || jobs > 1024) throw InputError("<command line>: --jobs " + std::to_string(jobs) + ": must be 1 .. 1024");
  for (int k : cases) checkedWindow(o, caseOf(k), caseScene(o, caseOf(k)));  // every case checked before any runs
  const std::string self = bench::selfExecutable();
  std::vector<std::string> common = {self, "--out", o.out, "--duration", exact(o.duration), "--scene-none", o.scene_none,
                                     "--scene-body", o.scene_body};
  if (o.l0 > 0) common.insert(common.end(), {"--l0", exact(o.l0)});
  if (!o.calibrate_from.empty()) common.insert(common.end(), {"--calibrate-from", o.calibrate_from});
  if (o.depth_lattice > 0) common.insert(common.end(), {"--depth-lattice", exact(o.depth_lattice)});
  // Each child gets its share of the cores unless --threads says otherwise
  // (N jobs of all cores each would oversubscribe them). Results are
  // reproducible at a given thread count: give --threads to compare runs.
  const int threads = o.threads > 0 ? o.threads : std::max(1, omp_get_max_threads() / jobs);
  common.insert(common.end(), {"--threads", std::to_string(threads)});
  std::fprintf(stderr, "flume_sweep: %zu case(s), %d at a time, %d thread(s) each\n", cases.size(), jobs, threads);
  for (const auto& s : o.sets) common.insert(common.end(), {"--set", s});
  std::vector<std::vector<std::string>> args;
  std::vector<fs::path> logs;
  for (int k : cases) {
    const fs::path dir = fs::path(o.out) / ("case_" + std::to_string(k));
    fs::create_directories(dir);
    args.push_back(common);
    args.back().insert(args.back().end(), {"--case", std::to_string(k)});
    logs.push_back(dir / "log.txt");
  }
  std::vector<int> failed;
  bench::runChildren(
      args, logs, jobs,
      [&](std::size_t i, pid_t pid) { std::fprintf(stderr, "case %d started (pid %d)\n", cases[i], int(pid)); },
      [&](std::size_t i, bool ok) {
        const int k = cases[i];
        std::fprintf(stderr, "case %d %s (%s/case_%d/log.txt)\n", k, ok ? "done" : "FAILED", o.out.c_str(), k);
        if (!ok) failed.push_back(k);
      });
  if (!failed.empty()) {
    std::fprintf(stderr, "flume_sweep: %zu case(s) failed:", failed.size());
    for (int k : failed) std::fprintf(stderr, " %d", k);
    std::fprintf(stderr, " (see their log.txt); not collected\n");
    return 1;
  }
  return collect(o.out);
}

/// --list: the cases, one per line.
int listCases(const std::string& cases) {
  for (int k : bench::parseCaseList(cases, kCases)) {
    const Case c = caseOf(k);
    std::printf("%d\ttide=%s\tdepth=%g\tT=%g\tTp=%g\tbody=%s\n", k, c.wave.tide, c.wave.depth, c.wave.period,
                c.wave.prototype, c.body.c_str());
  }
  return 0;
}

/// --show K: the case's scene, overrides and analysis window.
int showCase(const Options& o, int k) {
  const Case c = caseOf(k);
  const CaseScene cs = caseScene(o, c);
  const Window w = checkedWindow(o, c, cs);
  std::printf("scene %s\n", cs.d.path.c_str());
  for (const auto& v : cs.overrides) std::printf("--set %s\n", v.c_str());
  std::printf("window %.6g %.6g s (group velocity %.6g m/s, farthest gauge %.6g m, end wall %.6g m)\n", w.ta, w.tb,
              w.cg, w.x_far, w.x_end);
  return 0;
}

std::vector<std::string> splitCommas(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');) v.push_back(t);
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  int case_index = -1, jobs = 0, show_index = -1;
  std::string collect_dir, cases, convergence_dirs;
  po::options_description desc(
      "flume_sweep: the seed's Table 1 (3 periods x 2 tides x {no body, passive solid, equations of motion})\n"
      "  flume_sweep --list                     the cases, one per line: index, tide, depth, T, Tp, body\n"
      "  flume_sweep --case K --out OUT         run case K into OUT/case_K/\n"
      "  flume_sweep --collect OUT              merge OUT/case_*/result.csv into OUT/flume_sweep.{csv,md}\n"
      "  flume_sweep --jobs N --out OUT         run every case, N at a time (child processes), then collect\n"
      "  flume_sweep --convergence A,B,C --out OUT   grid convergence over three sweeps at l0, r l0, r^2 l0\n"
      "Options");
  desc.add_options()("help,h", "this help")("list", "print the cases")(
      "case", po::value(&case_index), "run case K (0 .. 17)")("show", po::value(&show_index),
                                                                   "print case K's scene and overrides, do not run")("jobs", po::value(&jobs), "run the cases N at a time")(
      "cases", po::value(&cases), "with --jobs or --list: only these cases (comma-separated indices)")(
      "collect", po::value(&collect_dir), "merge the per-case results in this folder")(
      "reanalyse", "analyse the cases already run in --out again (from their series, with this build), then collect; "
                   "give the options the sweep ran with")(
      "resume", "with --case: continue the case's stopped run from its checkpoint in OUT/case_K, then analyse it")(
      "convergence", po::value(&convergence_dirs),
      "A,B,C: three sweep folders at spacings in a constant ratio; observed order and GCI of the transmissivity and "
      "the motion amplitudes of every body case in all three, into OUT/convergence.{csv,md}")(
      "out,o", po::value(&o.out), "output folder (default results/flume_sweep)")(
      "l0", po::value(&o.l0), "particle spacing [m] (default: the scenes', 0.02)")(
      "duration", po::value(&o.duration), "simulated time per case [s] (default 20, the seed's)")(
      "set", po::value(&o.sets)->composing(), "section.key=value scene override for every case (repeatable)")(
      "threads", po::value(&o.threads), "OpenMP threads per case (default: all, or OMP_NUM_THREADS)")(
      "scene-none", po::value(&o.scene_none), "the no-body scene (default data/flume.ini)")(
      "scene-body", po::value(&o.scene_body), "the breakwater scene (default data/flume_breakwater.ini)")(
      "depth-lattice", po::value(&o.depth_lattice),
      "lay each tide's depth on the lattice of this spacing [m], a multiple of l0 (default l0): for a grid-"
      "convergence study, give the coarsest spacing to every run, so all run one depth")(
      "calibrate-from", po::value(&o.calibrate_from),
      "a sweep folder (same l0) whose no-body cases calibrate the paddle: each wave's stroke gain becomes "
      "its gain there x wave_height / H(5 m) there (the laboratory's calibration in the empty flume)");
  po::variables_map vm;
  if (const auto stop = mps2d::bench::parseOptions("flume_sweep", argc, argv, desc, vm)) return *stop;
  const int modes = int(vm.count("list")) + int(vm.count("case")) + int(vm.count("jobs")) + int(vm.count("collect")) +
                    int(vm.count("show")) + int(vm.count("convergence")) + int(vm.count("reanalyse"));
  if (modes != 1) {
    std::cerr << "flume_sweep: <command line>: give exactly one of --list, --case, --jobs, --collect, --show, --convergence, --reanalyse\n" << desc;
    return 2;
  }
  o.resume = vm.count("resume") > 0;
  if (o.resume && !vm.count("case")) {
    std::cerr << "flume_sweep: <command line>: --resume goes with --case K\n";
    return 2;
  }
  if (o.threads < 0 || o.threads > 1024) {
    std::cerr << "flume_sweep: <command line>: --threads " << o.threads << ": must be 1 .. 1024\n";
    return 2;
  }
  if (o.threads > 0) omp_set_num_threads(o.threads);
  try {
    checkSets(o);
    if (vm.count("list")) return listCases(cases);
    if (vm.count("show")) return showCase(o, show_index);
    if (vm.count("case")) return runCase(o, case_index);
    if (vm.count("jobs")) return runJobs(o, bench::parseCaseList(cases, kCases), jobs);
    if (vm.count("reanalyse")) return reanalyse(o, bench::parseCaseList(cases, kCases));
    if (vm.count("convergence")) return convergence(splitCommas(convergence_dirs), o.out);
    return collect(collect_dir);
  } catch (const InputError& e) {
    std::cerr << "flume_sweep: bad input: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "flume_sweep: error: " << e.what() << "\n";
    return 1;
  }
}
