// The stability map: the oscillating tank of seed section 3.1
// (data/oscillating_tank.ini) swept over the body's density ratio, the
// tank's forcing (amplitude A0 and period T of eq 24), the time step
// (adaptive at Courant number C, or fixed) and the body model with every
// integrator; each run classified by the stated criteria of
// analysis/stability_classify.hpp (stable, diverged and which check fired,
// capsized, left the tank, timeout, crash) into one table (CSV + markdown);
// studies/plot_stability_map.py draws the maps.
//
// A case is an index over the axes given on the command line (density
// fastest, then amplitude, period, step, body): --list prints them, --case K
// runs one into OUT/case_K/, --collect OUT merges, --jobs N runs them N at a
// time then collects. Every case runs in a child process of this program
// (--child K, in-process runScene) under a supervisor that kills it after
// --timeout seconds of wall time, so a hang or a crash becomes a row of the
// table, never a lost case; the supervisor records how the child ended
// (OUT/case_K/process.txt), the child its result (result.txt: completed, the
// failure message and its record failure_check, failure_time_s and
// failure_step, which the classifier reads instead of the message) and the
// body's track after every step (track.csv, flushed as it goes, so a crash
// keeps it).
//
// A scene with a wavemaker (the flume, data/flume_breakwater.ini, seed
// section 3.2) is forced by its waves instead: the amplitude axis is the wave
// height H (wavemaker.NAME.wave_height), the period the wave's, and the tank
// stands still.
//
// The body floats at its analytic draft for each density ratio r: bottom at
// the still-water level minus r H, centre r H below it plus H / 2.
#include <omp.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/program_options.hpp>
#include <cerrno>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "studies/child_jobs.hpp"
#include "config/cli.hpp"
#include "analysis/stability_classify.hpp"
#include "studies/stability_map_table.hpp"
#include "integrators/registry.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace mps2d;
namespace st = mps2d::stability;

namespace {

// The one piece of process state: SIGINT/SIGTERM to the supervisor, which
// then kills its children rather than leave them running unsupervised.
std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) { g_stop = true; }

/// Thrown when g_stop is seen: the supervisor's children are killed, nothing
/// is collected, exit 130.
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using stability_map::kG;
using stability_map::collect;

using bench::num;

struct BodyModel {
  std::string model, scheme;  // scheme empty for the passive solid
  std::string label() const { return scheme.empty() ? model : model + ":" + scheme; }
};

struct Step {
  bool adaptive = true;
  double value = 0;  // Courant number or fixed dt [s]
  std::string label() const { return adaptive ? "C=" + num(value) : "dt=" + num(value); }
};

struct Options {
  std::string out = "results/stability_map";
  std::string scene = std::string(MPS2D_SOURCE_DIR) + "/data/oscillating_tank.ini";
  double l0 = 0.02, duration = 3.0, max_dt = 0.01, timeout = 600.0, capsize_deg = 90.0, kick_g = 100.0;
  std::vector<double> density = {0.1, 0.3, 0.5, 0.7, 0.9}, amplitude = {0.005, 0.02, 0.05}, period = {1.0, 1.5},
                      courant = {0.1, 0.3, 0.5}, dt;
  std::vector<BodyModel> bodies;
  std::vector<std::string> sets;
  int threads = 0;
  std::vector<Step> steps() const {
    std::vector<Step> s;
    for (double c : courant) s.push_back({true, c});
    for (double d : dt) s.push_back({false, d});
    return s;
  }
  std::size_t count() const {
    return density.size() * amplitude.size() * period.size() * steps().size() * bodies.size();
  }
};

struct Case {
  int index = 0;
  double density = 0, amplitude = 0, period = 0;
  Step step;
  BodyModel body;
};

Case caseOf(const Options& o, int k) {
  const long n = long(o.count());
  if (k < 0 || k >= n)
    throw InputError("<command line>: --case " + std::to_string(k) + ": no such case (0 .. " + std::to_string(n - 1) +
                     "; see --list)");
  Case c;
  c.index = k;
  std::size_t i = std::size_t(k);
  c.density = o.density[i % o.density.size()];
  i /= o.density.size();
  c.amplitude = o.amplitude[i % o.amplitude.size()];
  i /= o.amplitude.size();
  c.period = o.period[i % o.period.size()];
  i /= o.period.size();
  const auto steps = o.steps();
  c.step = steps[i % steps.size()];
  i /= steps.size();
  c.body = o.bodies[i];
  return c;
}

std::vector<double> parseList(const std::string& name, const std::string& s, double lo, double hi) {
  std::vector<double> v;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');) {
    char* e = nullptr;
    const double x = std::strtod(t.c_str(), &e);
    if (t.empty() || *e != '\0' || !std::isfinite(x) || x < lo || x > hi)
      throw InputError("<command line>: --" + name + " '" + s + "': '" + t + "' is not a number in [" + num(lo) + ", " +
                       num(hi) + "]");
    v.push_back(x);
  }
  return v;
}

std::vector<BodyModel> parseBodies(const std::string& s) {
  const auto names = integrators::integratorNames();
  std::vector<BodyModel> v;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');) {
    const auto colon = t.find(':');
    BodyModel b{t.substr(0, colon), colon == std::string::npos ? "" : t.substr(colon + 1)};
    const bool ok = (b.model == "passive_solid" && b.scheme.empty()) ||
                    (b.model == "equation_of_motion" && std::find(names.begin(), names.end(), b.scheme) != names.end());
    if (!ok) {
      std::string list = "passive_solid";
      for (const auto& n : names) list += ", equation_of_motion:" + n;
      throw InputError("<command line>: --bodies '" + s + "': '" + t + "' is not one of " + list);
    }
    v.push_back(b);
  }
  return v;
}

std::vector<BodyModel> allBodies() {
  std::vector<BodyModel> v = {{"passive_solid", ""}};
  for (const auto& n : integrators::integratorNames()) v.push_back({"equation_of_motion", n});
  return v;
}

// ------------------------------------------------------------ the scene

struct CaseScene {
  SceneDescription d;
  std::vector<std::string> overrides;
  std::string body, tank;
  std::string wavemaker;  ///< the forcing wavemaker's name; empty: the tank moves (eq 24)
  st::TankBox box;
  double radius = 0;  ///< the body's half diagonal [m]
};

std::string keyOf(const std::string& set) { return set.substr(0, set.find('=')); }

double key(const SceneDescription& d, const std::string& k) {
  if (!d.vm.count(k)) throw InputError(d.path + ": the stability map needs the key '" + k + "'");
  return d.vm[k].as<double>();
}

/// The case's scene: the scene file, the case's axes, the user's --set.
/// InputError on bad input, before anything runs.
CaseScene caseScene(const Options& o, const Case& c) {
  // The user's --set may hold keys that only the case's body model declares
  // (body.NAME.added_mass of the equations of motion), so the file is read
  // first as it is, for the names, then with the case's model and the sets.
  const SceneDescription file = readScene(o.scene, {});
  if (file.bodies.size() != 1 || file.tanks.size() != 1 || file.waters.empty())
    throw InputError(o.scene + ": the stability map needs one body, one tank and its water (has " +
                     std::to_string(file.bodies.size()) + " bodies, " + std::to_string(file.tanks.size()) + " tanks)");
  CaseScene cs;
  cs.body = file.bodies.front();
  cs.tank = file.tanks.front();
  const std::string b = "body." + cs.body + ".", t = "tank." + cs.tank + ".";
  // The forcing: a scene with a wavemaker (the flume of seed section 3.2)
  // is forced by its waves, the amplitude axis being the wave height H and
  // the period the wave's, its tank at rest; otherwise the tank is moved by
  // eq 24 with amplitude A0.
  if (file.wavemakers.size() > 1)
    throw InputError(o.scene + ": the stability map needs at most one wavemaker (has " +
                     std::to_string(file.wavemakers.size()) + ")");
  cs.wavemaker = file.wavemakers.empty() ? "" : file.wavemakers.front();
  const std::string w = "wavemaker." + cs.wavemaker + ".";
  std::vector<std::string> base_sets = {b + "model=" + c.body.model};
  base_sets.insert(base_sets.end(), o.sets.begin(), o.sets.end());
  std::set<std::string> swept = {"domain.l0", "time.end_time", "time.adaptive", "time.courant", "time.dt",
                                 b + "density", b + "y", b + "model", b + "integrator.scheme"};
  if (cs.wavemaker.empty())
    swept.insert({t + "amplitude", t + "period", t + "motion"});
  else
    swept.insert({w + "wave_height", w + "period", w + "stroke"});
  for (const auto& s : o.sets)
    if (swept.count(keyOf(s)))
      throw InputError("<command line>: --set '" + s + "': the stability map sets " + keyOf(s) +
                       " itself (see --density, --amplitude, --period, --courant, --dt, --max-dt, --bodies, --l0, "
                       "--duration)");
  const SceneDescription base = readScene(o.scene, base_sets);
  double level = -1e300;  // still-water level: the top of the highest water block
  for (const auto& w : base.waters) level = std::max(level, key(base, "water." + w + ".y") + key(base, "water." + w + ".height"));
  const double H = key(base, b + "height"), rho = key(base, "fluid.density");
  auto& v = cs.overrides;
  v = {"domain.l0=" + num(o.l0), "time.end_time=" + num(o.duration), b + "density=" + num(c.density * rho),
       b + "y=" + num(level - c.density * H + 0.5 * H), b + "model=" + c.body.model, "output.snapshot_interval=0"};
  if (cs.wavemaker.empty())
    v.insert(v.end(), {t + "motion=sinusoidal", t + "amplitude=" + num(c.amplitude), t + "period=" + num(c.period)});
  else
    v.insert(v.end(), {w + "wave_height=" + num(c.amplitude), w + "period=" + num(c.period)});
  if (!c.body.scheme.empty()) v.push_back(b + "integrator.scheme=" + c.body.scheme);
  if (c.step.adaptive)
    v.insert(v.end(), {"time.adaptive=true", "time.courant=" + num(c.step.value), "time.dt=" + num(o.max_dt)});
  else
    v.insert(v.end(), {"time.adaptive=false", "time.dt=" + num(c.step.value)});
  for (const auto& s : o.sets) v.push_back(s);  // after ours: output.* of the user's win
  cs.d = readScene(o.scene, v);
  const auto& vm = cs.d.vm;
  cs.box.x0 = key(cs.d, t + "x");
  cs.box.y0 = key(cs.d, t + "y");
  cs.box.x1 = cs.box.x0 + key(cs.d, t + "width");
  cs.box.y1 = cs.box.y0 + key(cs.d, t + "height");
  cs.radius = 0.5 * std::hypot(key(cs.d, b + "width"), H);
  cs.box.amplitude = cs.wavemaker.empty() ? c.amplitude : 0.0;  // a flume's tank stands still
  cs.box.period = c.period;
  if (cs.wavemaker.empty() && vm.count(t + "direction") && vm[t + "direction"].as<std::string>() != "x")
    throw InputError(o.scene + ": key '" + t + "direction': the stability map moves the tank along x");
  return cs;
}

// ------------------------------------------------------------ files

using bench::KeyValues;
using bench::readKeyValues;
using bench::writeKeyValues;


fs::path caseDir(const std::string& out, int k) { return fs::path(out) / ("case_" + std::to_string(k)); }

/// What collect needs to classify a case without the command line.
KeyValues caseParams(const Options& o, const Case& c, const CaseScene& cs) {
  return {{"case", std::to_string(c.index)},
          {"model", c.body.model},
          {"integrator", c.body.scheme},
          {"density_ratio", num(c.density)},
          {"amplitude_m", num(c.amplitude)},
          {"forcing", cs.wavemaker.empty() ? "tank" : "wavemaker"},
          {"tank_amplitude_m", num(cs.box.amplitude)},
          {"period_s", num(c.period)},
          {"step", c.step.adaptive ? "courant" : "fixed_dt"},
          {"courant", c.step.adaptive ? num(c.step.value) : ""},
          {"dt_s", c.step.adaptive ? num(o.max_dt) : num(c.step.value)},
          {"l0_m", num(o.l0)},
          {"end_time_s", num(o.duration)},
          {"timeout_s", num(o.timeout)},
          {"capsize_deg", num(o.capsize_deg)},
          {"kick_accel", num(o.kick_g * kG, 17)},
          {"body_radius_m", num(cs.radius, 17)},
          {"tank_x0", num(cs.box.x0, 17)},
          {"tank_y0", num(cs.box.y0, 17)},
          {"tank_x1", num(cs.box.x1, 17)},
          {"tank_y1", num(cs.box.y1, 17)}};
}

// ------------------------------------------------------------ the child

int runChild(const Options& o, int k) {
  const Case c = caseOf(o, k);
  const CaseScene cs = caseScene(o, c);
  const fs::path dir = caseDir(o.out, k);
  fs::create_directories(dir);
  fs::remove(dir / "result.txt");
  std::ofstream track(dir / "track.csv");
  if (!track) throw std::runtime_error("cannot write " + (dir / "track.csv").string());
  track << "time,x,y,angle,vx,vy,omega\n";
  track.precision(17);
  const st::Limits lim{o.capsize_deg, o.kick_g * kG, cs.radius};
  bool have_prev = false;
  st::TrackPoint prev;
  RunControl ctl;
  ctl.command_line = "stability_map --case " + std::to_string(k);
  ctl.overrides = cs.overrides;
  ctl.on_step = [&](const Simulation& sim, const StepReport& r) {
    const auto& s = sim.bodies().front()->state();
    const st::TrackPoint p{r.time, s.centre.x(), s.centre.y(), s.angle, s.velocity.x(), s.velocity.y(),
                           s.angular_velocity};
    track << p.t << "," << p.x << "," << p.y << "," << p.angle << "," << p.vx << "," << p.vy << "," << p.omega << "\n"
          << std::flush;
    // These stops are the map's own criteria (check Other in the run's
    // failure record); collect classifies them from track.csv, which holds
    // the step that tripped them.
    if (have_prev)
      if (const auto kick = st::kickBetween(prev, p, lim))
        throw SimulationError(FailureCheck::Other, r.time, r.step, "stability_map: stopped, a body kick: " + *kick);
    prev = p;
    have_prev = true;
    // A physical end stops the run: it is the case's outcome, and what the
    // fluid does after the body has turned over is not what is mapped.
    if (const auto ev = st::physicalEvent(p, cs.box, lim))
      throw SimulationError(FailureCheck::Other, r.time, r.step,
                            "stability_map: stopped, the body " +
                                std::string(ev->outcome == st::Outcome::Capsized ? "capsized" : "left the tank") +
                                ": " + ev->detail);
  };
  std::string shown;
  for (const auto& v : cs.overrides) shown += " --set '" + v + "'";
  std::fprintf(stderr, "case %d: %s%s\n", k, o.scene.c_str(), shown.c_str());
  const RunSummary sum = runScene(cs.d, dir, ctl);
  if (!sum.completed) std::fprintf(stderr, "case %d: the run stopped: %s\n", k, sum.failure.c_str());
  writeKeyValues(dir / "result.txt", {{"completed", sum.completed ? "1" : "0"},
                                      {"failure", sum.failure},
                                      {"failure_check", sum.failure_check ? failureCheckName(*sum.failure_check) : ""},
                                      {"failure_time_s", sum.failure_check ? num(sum.failure_time, 17) : ""},
                                      {"failure_step", sum.failure_check ? std::to_string(sum.failure_step) : ""},
                                      {"sim_time_s", num(sum.sim_time, 17)},
                                      {"steps", std::to_string(sum.steps)},
                                      {"particles", std::to_string(sum.particles)},
                                      {"run_wall_s", num(sum.wall_seconds, 6)}});
  return 0;
}

// ------------------------------------------------------------ the supervisor

double now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

std::vector<std::string> childArgs(const Options& o) {
  std::vector<std::string> a = {"--out", o.out, "--scene", o.scene, "--l0", num(o.l0, 17), "--duration",
                                num(o.duration, 17), "--max-dt", num(o.max_dt, 17), "--timeout", num(o.timeout, 17),
                                "--capsize-deg", num(o.capsize_deg, 17), "--kick-g", num(o.kick_g, 17)};
  auto list = [](const std::vector<double>& v) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : ",") + num(x, 17);
    return s;
  };
  a.insert(a.end(), {"--density", list(o.density), "--amplitude", list(o.amplitude), "--period", list(o.period),
                     "--courant", list(o.courant)});
  if (!o.dt.empty()) a.insert(a.end(), {"--dt", list(o.dt)});
  std::string b;
  for (const auto& m : o.bodies) b += (b.empty() ? "" : ",") + m.label();
  a.insert(a.end(), {"--bodies", b});
  for (const auto& s : o.sets) a.insert(a.end(), {"--set", s});
  return a;
}

/// Runs the cases N at a time, each as `self --child K` with its log in
/// OUT/case_K/log.txt, killing any that passes --timeout; writes
/// OUT/case_K/params.txt first and OUT/case_K/process.txt when it ends.
void supervise(const Options& o, const std::vector<int>& cases, int jobs) {
  if (jobs < 1 || jobs > 1024) throw InputError("<command line>: --jobs " + std::to_string(jobs) + ": must be 1 .. 1024");
  std::map<int, KeyValues> params;
  for (int k : cases) {  // every case checked before any runs
    const Case c = caseOf(o, k);
    params[k] = caseParams(o, c, caseScene(o, c));
  }
  const std::string self = bench::selfExecutable();
  std::vector<std::string> common = childArgs(o);
  // Each child gets its share of the cores unless --threads says otherwise.
  const int threads = o.threads > 0 ? o.threads : std::max(1, omp_get_max_threads() / jobs);
  common.insert(common.end(), {"--threads", std::to_string(threads)});
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::fprintf(stderr, "stability_map: %zu case(s), %d at a time, %d thread(s) each, wall-time limit %g s\n",
               cases.size(), jobs, threads, o.timeout);
  struct Running {
    int k;
    double start;
    bool killed = false;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0, done = 0;
  auto finish = [&](pid_t p, int status) {
    const Running r = running.at(p);
    running.erase(p);
    KeyValues pr = {{"wall_s", num(now() - r.start, 6)}, {"timeout_s", num(o.timeout)}};
    std::string how;
    if (r.killed) {
      pr["end"] = "timeout";
      how = "TIMEOUT (killed)";
    } else if (WIFSIGNALED(status)) {
      pr["end"] = "signaled";
      pr["signal"] = std::to_string(WTERMSIG(status));
      how = "CRASHED on signal " + std::to_string(WTERMSIG(status));
    } else {
      pr["end"] = "exited";
      pr["exit_code"] = std::to_string(WEXITSTATUS(status));
      how = WEXITSTATUS(status) == 0 ? "ended" : "FAILED with exit code " + std::to_string(WEXITSTATUS(status));
    }
    writeKeyValues(caseDir(o.out, r.k) / "process.txt", pr);
    ++done;
    std::fprintf(stderr, "[%zu/%zu] case %d %s after %.1f s\n", done, cases.size(), r.k, how.c_str(), now() - r.start);
  };
  while (next < cases.size() || !running.empty()) {
    if (next < cases.size() && int(running.size()) < jobs) {
      const int k = cases[next++];
      const fs::path dir = caseDir(o.out, k);
      fs::create_directories(dir);
      for (const char* f : {"process.txt", "result.txt", "track.csv"}) fs::remove(dir / f);
      writeKeyValues(dir / "params.txt", params[k]);
      std::vector<std::string> args = {self};
      args.insert(args.end(), common.begin(), common.end());
      args.insert(args.end(), {"--child", std::to_string(k)});
      running[bench::spawnChild(args, dir / "log.txt")] = {k, now()};
      continue;
    }
    int status = 0;
    const pid_t p = waitpid(-1, &status, WNOHANG);
    if (p < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    if (p > 0) {
      if (running.count(p)) finish(p, status);
      continue;
    }
    if (g_stop) {
      for (auto& [pid, r] : running) kill(pid, SIGKILL);
      for (auto& [pid, r] : running) waitpid(pid, &status, 0);
      throw Interrupted("interrupted: " + std::to_string(running.size()) + " running case(s) killed, " +
                        std::to_string(cases.size() - done - running.size()) +
                        " not started; nothing collected (their folders have no process.txt)");
    }
    const double t = now();
    for (auto& [pid, r] : running)
      if (!r.killed && t - r.start > o.timeout) {
        kill(pid, SIGKILL);  // reaped by waitpid above, recorded as a timeout
        r.killed = true;
      }
    usleep(20000);
  }
}


/// The scalar options' ranges (InputError naming the option and value).
void checkLimits(const Options& o) {
  if (!(o.l0 > 0) || !std::isfinite(o.l0)) throw InputError("<command line>: --l0 " + num(o.l0) + ": must be > 0");
  if (!(o.duration > 0) || !std::isfinite(o.duration))
    throw InputError("<command line>: --duration " + num(o.duration) + ": must be > 0");
  if (!(o.max_dt > 0) || !std::isfinite(o.max_dt))
    throw InputError("<command line>: --max-dt " + num(o.max_dt) + ": must be > 0");
  if (!(o.timeout > 0) || !std::isfinite(o.timeout))
    throw InputError("<command line>: --timeout " + num(o.timeout) + ": must be > 0");
  if (!(o.capsize_deg > 0) || !(o.capsize_deg <= 180))
    throw InputError("<command line>: --capsize-deg " + num(o.capsize_deg) + ": must be in (0, 180]");
  if (!(o.kick_g > 0) || !std::isfinite(o.kick_g))
    throw InputError("<command line>: --kick-g " + num(o.kick_g) + ": must be > 0");
}

/// --list: the cases, one per line. The amplitude axis is the tank's A0
/// (eq 24), or the wave height H in a scene with a wavemaker (caseScene).
int listCases(const Options& o, const std::string& cases) {
  const bool waves = !readScene(o.scene, {}).wavemakers.empty();
  for (int k : bench::parseCaseList(cases, int(o.count()))) {
    const Case c = caseOf(o, k);
    std::printf("%d\tbody=%s\tdensity=%g\t%s=%g\tT=%g\t%s\n", k, c.body.label().c_str(), c.density,
                waves ? "H" : "A0", c.amplitude, c.period, c.step.label().c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  int case_index = -1, child_index = -1, jobs = 0;
  std::string collect_dir, cases, density, amplitude, period, courant, dt, bodies;
  po::options_description desc(
      "stability_map: the oscillating tank (seed section 3.1) over density ratio x forcing x time step x body model\n"
      "  stability_map --list [AXES]                 the cases, one per line\n"
      "  stability_map --case K --out OUT [AXES]     run case K into OUT/case_K/ (a supervised child process)\n"
      "  stability_map --collect OUT                 classify OUT/case_*/ into OUT/stability_map.{csv,md}\n"
      "  stability_map --jobs N --out OUT [AXES]     run every case, N at a time, then collect\n"
      "Options");
  desc.add_options()("help,h", "this help")("list", "print the cases")("case", po::value(&case_index), "run case K")(
      "child", po::value(&child_index), "(internal) run case K in this process")(
      "jobs", po::value(&jobs), "run the cases N at a time")(
      "cases", po::value(&cases), "with --jobs or --list: only these cases (comma-separated indices)")(
      "collect", po::value(&collect_dir), "classify and merge the cases in this folder")(
      "out,o", po::value(&o.out), "output folder (default results/stability_map)")(
      "scene", po::value(&o.scene),
      "the scene (default data/oscillating_tank.ini; one with a wavemaker, e.g. data/flume_breakwater.ini, is "
      "forced by its waves)")(
      "density", po::value(&density), "body density / fluid density, comma-separated (default 0.1,0.3,0.5,0.7,0.9)")(
      "amplitude", po::value(&amplitude),
      "tank amplitude A0 [m], or with a wavemaker in the scene the wave height H [m] (default 0.005,0.02,0.05)")(
      "period", po::value(&period), "tank period T [s] (default 1.0,1.5: on and off the first sloshing mode, 1.01 s)")(
      "courant", po::value(&courant), "adaptive steps at these Courant numbers (default 0.1,0.3,0.5; '' for none)")(
      "dt", po::value(&dt), "fixed steps [s] (default none)")(
      "max-dt", po::value(&o.max_dt), "the largest adaptive step [s] (time.dt; default 0.01)")(
      "bodies", po::value(&bodies),
      "body models: passive_solid, equation_of_motion:SCHEME (default passive_solid and every integrator)")(
      "l0", po::value(&o.l0), "particle spacing [m] (default 0.02)")(
      "duration", po::value(&o.duration), "simulated time per case [s] (default 3)")(
      "timeout", po::value(&o.timeout), "wall-time limit per case [s] (default 600)")(
      "capsize-deg", po::value(&o.capsize_deg), "|angle| beyond which the body has capsized [deg] (default 90)")(
      "kick-g", po::value(&o.kick_g), "body acceleration between steps beyond which it was kicked [g] (default 100)")(
      "set", po::value(&o.sets)->composing(), "section.key=value scene override for every case (repeatable)")(
      "threads", po::value(&o.threads), "OpenMP threads per case (default: all / jobs)");
  po::variables_map vm;
  if (const auto stop = mps2d::bench::parseOptions("stability_map", argc, argv, desc, vm)) return *stop;
  const int modes = int(vm.count("list")) + int(vm.count("case")) + int(vm.count("jobs")) + int(vm.count("collect")) +
                    int(vm.count("child"));
  if (modes != 1) {
    std::cerr << "stability_map: <command line>: give exactly one of --list, --case, --jobs, --collect\n" << desc;
    return 2;
  }
  try {
    if (o.threads < 0 || o.threads > 1024)
      throw InputError("<command line>: --threads " + std::to_string(o.threads) + ": must be 1 .. 1024");
    if (o.threads > 0) omp_set_num_threads(o.threads);
    if (vm.count("collect")) return collect(collect_dir);
    if (vm.count("density")) o.density = parseList("density", density, 1e-3, 10.0);
    if (vm.count("amplitude")) o.amplitude = parseList("amplitude", amplitude, 0.0, 1.0);
    if (vm.count("period")) o.period = parseList("period", period, 1e-3, 1e3);
    if (vm.count("courant")) o.courant = courant.empty() ? std::vector<double>{} : parseList("courant", courant, 1e-4, 1.0);
    if (vm.count("dt")) o.dt = dt.empty() ? std::vector<double>{} : parseList("dt", dt, 1e-7, 1.0);
    o.bodies = vm.count("bodies") ? parseBodies(bodies) : allBodies();
    if (o.density.empty() || o.amplitude.empty() || o.period.empty() || o.bodies.empty() || o.steps().empty())
      throw InputError("<command line>: an axis is empty (each of --density, --amplitude, --period, --bodies and "
                       "--courant or --dt needs a value)");
    checkLimits(o);
    if (vm.count("list")) return listCases(o, cases);
    if (vm.count("child")) return runChild(o, child_index);
    if (vm.count("case")) {
      supervise(o, {caseOf(o, case_index).index}, 1);
      return 0;
    }
    supervise(o, bench::parseCaseList(cases, int(o.count())), jobs);
    return collect(o.out);
  } catch (const InputError& e) {
    std::cerr << "stability_map: bad input: " << e.what() << "\n";
    return 2;
  } catch (const Interrupted& e) {
    std::cerr << "stability_map: " << e.what() << "\n";
    return 130;
  } catch (const std::exception& e) {
    std::cerr << "stability_map: error: " << e.what() << "\n";
    return 1;
  }
}
