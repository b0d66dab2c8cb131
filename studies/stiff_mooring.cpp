// Stiff moorings: a work-precision diagram of the body's ODE
// inside the fluid run, the counterpart of compare_bodies' roll-error
// diagram. The scene (data/stiff_mooring.ini) holds the barge of seed
// section 3.1 with tendons whose natural period is dt / 20, so the explicit
// schemes must sub-step and CVODE BDF can stay at the fluid step.
//
// Two measurements per integrator setting:
//  coupled  the full run (fluid + body). Error = RMS over the run of the
//           body's heave y, sway x and roll theta against a reference run
//           with tiny steps (rk4, max_substep 1e-6 s); wall time of the
//           whole run, dominated by the fluid.
//  replay   the body's ODE alone, driven by the per-step hydrodynamic loads
//           recorded in the reference run (open loop: the same frozen-force
//           stepping as in the run, EquationOfMotionBody::advance). Error
//           against the replay with the reference setting; wall time of the
//           ODE alone (what the integrator choice controls).
// Prints the table and writes OUT/stiff_mooring.csv;
// studies/plot_stiff_mooring.py draws the diagram.
#include <omp.h>

#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "app/wait_policy.hpp"
#include "config/cli.hpp"
#include "bodies/equation_of_motion.hpp"

namespace po = boost::program_options;
using namespace mps2d;

namespace {

struct Setting {
  std::string scheme, label;
  std::vector<std::string> sets;  // body.barge.integrator.* overrides
};

struct Track {
  std::vector<double> x, y, theta;
};

struct Result {
  Setting setting;
  bool completed = false;
  std::string failure;
  Track coupled, replay;
  double wall = 0, replay_wall = 0;
  long fluid_steps = 0;
  integrators::IntegratorStats stats, replay_stats;
  std::vector<bodies::Load> loads;  // per fluid step, for the replay
  std::vector<double> times;        // end of each fluid step
};

const bodies::EquationOfMotionBody& eom(const Simulation& sim) {
  const auto* b = dynamic_cast<const bodies::EquationOfMotionBody*>(sim.bodies().front().get());
  if (!b) throw std::runtime_error("the scene's first body is not an equation_of_motion body");
  return *b;
}

std::vector<std::string> overrides(const Setting& s, double duration) {
  std::vector<std::string> v = {"time.end_time=" + std::to_string(duration), "body.barge.integrator.scheme=" + s.scheme,
                                "output.snapshot_interval=" + std::to_string(duration)};
  for (const auto& k : s.sets) v.push_back("body.barge.integrator." + k);
  return v;
}

Result runCoupled(const std::string& scene, const Setting& s, double duration, const std::string& out) {
  Result r;
  r.setting = s;
  const auto d = readScene(scene, overrides(s, duration));
  RunControl ctl;
  ctl.command_line = "stiff_mooring " + s.label;
  ctl.on_step = [&](const Simulation& sim, const StepReport& st) {
    const auto& b = eom(sim);
    r.coupled.x.push_back(b.state().centre.x());
    r.coupled.y.push_back(b.state().centre.y());
    r.coupled.theta.push_back(b.state().angle);
    r.loads.push_back(b.hydrodynamicLoad());
    r.times.push_back(st.time);
    r.stats = b.integrator().stats();
  };
  std::fprintf(stderr, "coupled %-36s ...\n", s.label.c_str());
  const RunSummary sum = runScene(d, out + "/" + s.label, ctl);
  r.completed = sum.completed;
  r.failure = sum.failure;
  r.wall = sum.wall_seconds;
  r.fluid_steps = sum.steps;
  return r;
}

// The body's ODE alone under the reference run's loads, from the scene's
// initial state.
void runReplay(const std::string& scene, Result& r, const Result& ref, double duration) {
  const auto d = readScene(scene, overrides(r.setting, duration));
  BuiltScene built = buildScene(d);
  auto* b = dynamic_cast<bodies::EquationOfMotionBody*>(built.sim->bodies().front().get());
  if (!b) throw std::runtime_error("the scene's first body is not an equation_of_motion body");
  const Vec2 g = built.sim->settings().gravity;
  r.replay = {};
  const auto t_start = std::chrono::steady_clock::now();
  double t0 = 0.0;
  try {
    for (std::size_t n = 0; n < ref.loads.size(); ++n) {
      b->beginStep(t0);
      b->advance(ref.loads[n], g, t0, ref.times[n]);
      t0 = ref.times[n];
      r.replay.x.push_back(b->state().centre.x());
      r.replay.y.push_back(b->state().centre.y());
      r.replay.theta.push_back(b->state().angle);
    }
  } catch (const std::exception& e) {
    r.replay = {};
  }
  r.replay_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  r.replay_stats = b->integrator().stats();
}

double rms(const std::vector<double>& a, const std::vector<double>& ref) {
  if (a.size() != ref.size() || a.empty()) return NAN;
  double s = 0;
  for (std::size_t k = 0; k < a.size(); ++k) s += (a[k] - ref[k]) * (a[k] - ref[k]);
  return std::sqrt(s / double(a.size()));
}

/// The integrator settings compared (a few with `quick`): RMS error against
/// the reference, rk4 with its default refusing the stiff tendons first.
std::vector<Setting> comparedSettings(bool quick) {
  std::vector<Setting> settings;
  settings.push_back({"rk4", "rk4_default_fail", {}});  // the refusal, for the record
  for (const char* h : quick ? std::vector<const char*>{"1e-3"} : std::vector<const char*>{"1e-3", "8e-6", "4e-6"})
    settings.push_back({"rk4", std::string("rk4_auto_h") + h, {std::string("max_substep=") + h, "stiffness_check=substep"}});
  for (const char* h : quick ? std::vector<const char*>{"1e-3"}
                             : std::vector<const char*>{"1e-3", "1e-5", "4e-6", "2e-6"})
    settings.push_back({"symplectic_euler", std::string("symplectic_euler_auto_h") + h,
                        {std::string("max_substep=") + h, "stiffness_check=substep"}});
  for (const char* tol : quick ? std::vector<const char*>{"1e-6"}
                               : std::vector<const char*>{"1e-3", "1e-4", "1e-5", "1e-6", "1e-8"})
    for (const char* reuse : {"false", "true"}) {
      const double rtol = std::stod(tol);
      char atol[32];
      std::snprintf(atol, sizeof atol, "%.0e", rtol * 1e-3);
      settings.push_back({"cvode_bdf", std::string("cvode_bdf_rtol") + tol + (reuse[0] == 't' ? "_reuse" : ""),
                          {std::string("rtol=") + tol, std::string("atol=") + atol, std::string("reuse_step=") + reuse}});
    }
  if (!quick)
    for (const char* reuse : {"false", "true"})
      settings.push_back({"cvode_adams", std::string("cvode_adams_rtol1e-6") + (reuse[0] == 't' ? "_reuse" : ""),
                          {"rtol=1e-6", "atol=1e-9", std::string("reuse_step=") + reuse}});
  return settings;
}

/// The table (stdout and OUT/stiff_mooring.csv) of every setting against the
/// reference, in the coupled run and in the ODE replay under the reference's
/// loads.
void writeTable(const std::string& scene, const std::string& out, double duration, const Setting& reference,
                const Result& ref, const std::vector<Result>& results) {
  std::ofstream csv(out + "/stiff_mooring.csv");
  if (!csv) throw std::runtime_error("cannot write " + out + "/stiff_mooring.csv");
  csv << "setting,scheme,completed,fluid_steps,wall_s,steps,rhs_evals,jacobian_evals,steps_per_fluid_step,"
         "rms_heave_m,rms_sway_m,rms_roll_rad,replay_wall_s,replay_steps,replay_rhs_evals,replay_rms_heave_m,"
         "replay_rms_sway_m,replay_rms_roll_rad\n";
  std::printf("\nStiff tendons (%s), %.2f s, error = RMS against %s\n", scene.c_str(), duration,
              reference.label.c_str());
  std::printf("%-30s %6s %7s %9s %10s %6s | %9s %9s %9s | %8s %9s %9s %9s\n", "setting", "fluid", "wall s", "steps",
              "rhs evals", "st/dt", "heave m", "sway m", "roll rad", "ODE s", "heave m", "sway m", "roll rad");
  std::printf("%-30s %6s %7s %9s %10s %6s | %29s | %37s\n", "", "steps", "", "", "", "", "coupled run",
              "ODE replay under the reference loads");
  for (const auto& r : results) {
    const double eh = r.completed ? rms(r.coupled.y, ref.coupled.y) : NAN;
    const double es = r.completed ? rms(r.coupled.x, ref.coupled.x) : NAN;
    const double er = r.completed ? rms(r.coupled.theta, ref.coupled.theta) : NAN;
    const double ph = rms(r.replay.y, ref.replay.y), ps = rms(r.replay.x, ref.replay.x),
                 pr = rms(r.replay.theta, ref.replay.theta);
    const double per_step = r.fluid_steps > 0 ? double(r.stats.steps) / double(r.fluid_steps) : NAN;
    if (!r.completed) {
      std::printf("%-30s FAILED at step %ld: %.110s...\n", r.setting.label.c_str(), r.fluid_steps + 1,
                  r.failure.c_str());
    } else {
      std::printf("%-30s %6ld %7.2f %9ld %10ld %6.1f | %9.2e %9.2e %9.2e | %8.4f %9.2e %9.2e %9.2e\n",
                  r.setting.label.c_str(), r.fluid_steps, r.wall, r.stats.steps, r.stats.rhs_evals, per_step, eh,
                  es, er, r.replay_wall, ph, ps, pr);
    }
    csv << r.setting.label << "," << r.setting.scheme << "," << r.completed << "," << r.fluid_steps << "," << r.wall
        << "," << r.stats.steps << "," << r.stats.rhs_evals << "," << r.stats.jacobian_evals << "," << per_step
        << "," << eh << "," << es << "," << er << "," << r.replay_wall << "," << r.replay_stats.steps << ","
        << r.replay_stats.rhs_evals << "," << ph << "," << ps << "," << pr << "\n";
  }
  auto motion = [](const std::vector<double>& v) {
    std::vector<double> zero(v.size(), v.empty() ? 0.0 : v.front());
    return rms(v, zero);
  };
  std::printf("reference motion (RMS from the initial state): heave %.2e m, sway %.2e m, roll %.2e rad\n",
              motion(ref.coupled.y), motion(ref.coupled.x), motion(ref.coupled.theta));
  std::printf("reference: %ld fluid steps, %.2f s wall, %ld integrator steps; ODE replay %.4f s\n", ref.fluid_steps,
              ref.wall, ref.stats.steps, ref.replay_wall);
  std::printf("table: %s/stiff_mooring.csv ; plot: /usr/bin/python3 studies/plot_stiff_mooring.py %s\n",
              out.c_str(), out.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  mps2d::preferPassiveOpenMpWaiting(argv);  // before any OpenMP region; see app/wait_policy.hpp
  std::string scene = std::string(MPS2D_SOURCE_DIR) + "/data/stiff_mooring.ini", out = "results/stiff_mooring";
  double duration = 0.3;
  int threads = 1, replay_repeats = 5;
  po::options_description desc("stiff_mooring: work-precision of the body integrators with stiff tendons");
  desc.add_options()("help,h", "this help")("scene", po::value(&scene), "scene file (default data/stiff_mooring.ini)")(
      "out,o", po::value(&out), "output folder (default results/stiff_mooring)")(
      "duration", po::value(&duration), "simulated time of each run [s] (default 0.3)")(
      "threads", po::value(&threads), "OpenMP threads (default 1)")(
      "replay-repeats", po::value(&replay_repeats), "replays per setting, the fastest is kept (default 5)")(
      "quick", "only a few settings (smoke run)");
  po::variables_map vm;
  if (const auto stop = mps2d::bench::parseOptions("stiff_mooring", argc, argv, desc, vm)) return *stop;
  if (threads < 1 || !(duration > 0) || replay_repeats < 1) {
    std::cerr << "stiff_mooring: <command line>: --threads and --replay-repeats must be >= 1, --duration > 0\n";
    return 2;
  }
  omp_set_num_threads(threads);
  return mps2d::bench::exitCodeOf("stiff_mooring", [&]() -> int {
    std::filesystem::create_directories(out);
    const Setting reference{"rk4", "reference_rk4_h1e-6", {"max_substep=1e-6", "stiffness_check=substep"}};
    const std::vector<Setting> settings = comparedSettings(vm.count("quick") > 0);
    Result ref = runCoupled(scene, reference, duration, out);
    if (!ref.completed) throw std::runtime_error("the reference run failed: " + ref.failure);
    std::vector<Result> results;
    for (const auto& s : settings) results.push_back(runCoupled(scene, s, duration, out));
    runReplay(scene, ref, ref, duration);
    for (auto& r : results) {  // the fastest of replay_repeats replays
      Result best = r;
      for (int k = 0; k < replay_repeats; ++k) {
        Result trial = r;
        runReplay(scene, trial, ref, duration);
        if (k == 0 || trial.replay_wall < best.replay_wall) best = trial;
      }
      r = best;
    }
    writeTable(scene, out, duration, reference, ref, results);
    return 0;
  });
}
