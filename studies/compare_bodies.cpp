// The floating-body comparison of seed section 3.1 (Figs. 9, 10): the barge in
// the oscillating tank with Koshizuka's passively moving solid and with
// Sueyoshi's equations of motion under each integrator, on the same fluid
// core and scene. Writes each run's HDF5/XDMF/CSV (roll = theta, sway = x,
// heave = y, their rates, hydrodynamic force and moment) under OUT/<run>/,
// a summary table (OUT/summary.csv) and, with --sweep, the error against run
// time (OUT/sweep.csv). scripts/plot_comparison.py draws the figures.
// The runs go --jobs at a time, each in a child process of this program
// (studies/child_jobs.hpp), which writes its roll history beside its run's
// files for the parent to read back at full precision.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <boost/program_options.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "app/wait_policy.hpp"
#include "studies/child_jobs.hpp"
#include "config/cli.hpp"
#include "analysis/roll_analysis.hpp"

namespace po = boost::program_options;
using namespace mps2d;

namespace {

// The one piece of process state, as in app/main.cpp: SIGINT or SIGTERM ends
// each run at the end of its step, its files whole (with --jobs the parent
// passes SIGTERM on to its children and starts no more).
std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) { g_stop.store(true); }

struct RunSpec {
  std::string name, model, scheme;  // scheme empty for the passive solid
  double l0 = 0.01, dt = 1e-3;
};

// What every run shares: the scene, the simulated times, where the output
// goes, and how many runs go at a time on how many threads.
struct Plan {
  std::string scene, out;
  double duration = 10.0, sweep_duration = 4.0;
  int jobs = 1, threads = 0;  // threads 0: the process's default (all cores)
  int sweep_jobs = 1;         // the sweep times its runs: one at a time unless --jobs says
};

const std::vector<RunSpec> kComparison = {{"passive_solid", "passive_solid", ""},
                                          {"eom_symplectic_euler", "equation_of_motion", "symplectic_euler"},
                                          {"eom_rk4", "equation_of_motion", "rk4"},
                                          {"eom_cvode_bdf", "equation_of_motion", "cvode_bdf"}};

// The sweep: each model at three spacings and two steps, the finest last
// (it is the model's reference).
const std::vector<std::pair<std::string, std::string>> kSweepModels = {{"passive_solid", ""},
                                                                       {"equation_of_motion", "rk4"}};
std::vector<RunSpec> sweepSpecs(const std::string& model, const std::string& scheme) {
  std::vector<RunSpec> v;
  for (double l0 : {0.02, 0.01, 0.005})
    for (double f : {1.0, 0.5})
      v.push_back({model + "_l0_" + std::to_string(int(std::lround(l0 * 1000))) + "mm_dt" + (f < 1 ? "half" : "full"),
                   model, scheme, l0, 0.1 * l0 * f});
  return v;
}

struct RunResult {
  RunSpec spec;
  analysis::Series roll;  // theta [rad] against time
  RunSummary summary;
};

std::vector<std::string> overridesOf(const RunSpec& r, double duration) {
  std::vector<std::string> sets = {"body.barge.model=" + r.model, "time.end_time=" + std::to_string(duration),
                                   "domain.l0=" + std::to_string(r.l0), "time.dt=" + std::to_string(r.dt)};
  if (!r.scheme.empty()) sets.push_back("body.barge.integrator.scheme=" + r.scheme);
  return sets;
}

RunResult runOne(const std::string& scene, const RunSpec& r, double duration, const std::string& out) {
  RunResult res{r, {}, {}};
  RunControl ctl;
  ctl.command_line = "compare_bodies run " + r.name;
  ctl.overrides = overridesOf(r, duration);  // so that the checkpoint of an interrupted run resumes with mps2d
  const auto d = readScene(scene, ctl.overrides);
  ctl.stop = &g_stop;
  ctl.on_step = [&](const Simulation& sim, const StepReport& st) {
    res.roll.t.push_back(st.time);
    res.roll.y.push_back(sim.bodies().front()->state().angle);
  };
  std::fprintf(stderr, "running %-24s l0 = %.3f m, dt = %.1e s ...\n", r.name.c_str(), r.l0, r.dt);
  try {
    res.summary = runScene(d, out + "/" + r.name, ctl);
  } catch (const InputError&) {
    throw;  // bad input is the whole comparison's: exit 2
  } catch (const std::exception& e) {
    // Interrupted while building, memory, a file that cannot be written: a
    // failed row like a diverged run, under --jobs 1 and in a child alike.
    res.summary.completed = false;
    res.summary.failure = e.what();
  }
  if (!res.summary.completed) std::fprintf(stderr, "  FAILED: %s\n", res.summary.failure.c_str());
  return res;
}

// A child's result, beside its run's files: the roll history at full
// precision (%.17g reads back to the same double) and the summary's fields
// the tables use.
std::filesystem::path rollFile(const std::string& base, const RunSpec& r) {
  return std::filesystem::path(base) / r.name / "compare_bodies_roll.csv";
}
std::filesystem::path resultFile(const std::string& base, const RunSpec& r) {
  return std::filesystem::path(base) / r.name / "compare_bodies_run.txt";
}

void writeChildResult(const RunResult& res, const std::string& base) {
  std::filesystem::create_directories(std::filesystem::path(base) / res.spec.name);
  {
    std::ofstream f(rollFile(base, res.spec));
    f << "time,theta\n";
    for (std::size_t k = 0; k < res.roll.t.size(); ++k)
      f << bench::exact(res.roll.t[k]) << ',' << bench::exact(res.roll.y[k]) << '\n';
    if (!f) throw std::runtime_error("cannot write " + rollFile(base, res.spec).string());
  }
  bench::writeKeyValues(resultFile(base, res.spec), {{"completed", res.summary.completed ? "1" : "0"},
                                                     {"particles", std::to_string(res.summary.particles)},
                                                     {"steps", std::to_string(res.summary.steps)},
                                                     {"wall_seconds", bench::exact(res.summary.wall_seconds)},
                                                     {"failure", res.summary.failure}});
}

// A child that ended without its result (killed, or failed before its run),
// or that failed after writing it, counts as a failed run, with the reason
// and its log named.
RunResult readChildResult(const RunSpec& r, const std::string& base, const std::filesystem::path& log, bool started,
                          bool exited_ok) {
  RunResult res{r, {}, {}};
  if (!started) {
    res.summary.failure = "interrupted before the run started";
    return res;
  }
  bench::KeyValues kv;
  bench::readKeyValues(resultFile(base, r), kv);
  // A result cut short (the child killed while writing it) lacks the last keys.
  for (const char* key : {"completed", "particles", "steps", "wall_seconds", "failure"})
    if (!kv.count(key)) {
      res.summary.failure = "the run's process ended without a whole result; see " + log.string();
      return res;
    }
  res.summary.completed = kv["completed"] == "1";
  res.summary.particles = std::strtoull(kv["particles"].c_str(), nullptr, 10);
  res.summary.steps = std::strtol(kv["steps"].c_str(), nullptr, 10);
  res.summary.wall_seconds = std::strtod(kv["wall_seconds"].c_str(), nullptr);
  res.summary.failure = kv["failure"];
  if (res.summary.completed && !exited_ok) {
    res.summary.completed = false;
    res.summary.failure = "the run's process failed after its run; see " + log.string();
  }
  std::ifstream roll(rollFile(base, r));
  std::string line;
  std::getline(roll, line);  // header
  while (std::getline(roll, line)) {
    const auto comma = line.find(',');
    if (comma == std::string::npos) break;
    res.roll.t.push_back(std::strtod(line.c_str(), nullptr));
    res.roll.y.push_back(std::strtod(line.c_str() + comma + 1, nullptr));
  }
  return res;
}

// The runs of one table, in order: in this process one after another
// (jobs 1), or as child processes of this program, jobs at a time.
std::vector<RunResult> runAll(const Plan& plan, int jobs, const std::vector<RunSpec>& specs, double duration,
                              const std::string& base) {
  std::vector<RunResult> runs;
  if (jobs <= 1) {
    for (const auto& s : specs) {
      if (!g_stop) {
        runs.push_back(runOne(plan.scene, s, duration, base));
        continue;
      }
      runs.push_back({s, {}, {}});  // after SIGINT or SIGTERM no more runs start
      runs.back().summary.failure = "interrupted before the run started";
    }
    return runs;
  }
  const int threads = plan.threads > 0 ? plan.threads : 1;
  std::vector<std::vector<std::string>> args;
  std::vector<std::filesystem::path> logs;
  for (const auto& s : specs) {
    std::filesystem::create_directories(std::filesystem::path(base) / s.name);
    std::filesystem::remove(rollFile(base, s));  // a result left by an earlier run must not be read
    std::filesystem::remove(resultFile(base, s));
    args.push_back({bench::selfExecutable(), "--child", s.name, "--scene", plan.scene, "--out", plan.out,
                    "--duration", bench::exact(plan.duration), "--sweep-duration", bench::exact(plan.sweep_duration),
                    "--threads", std::to_string(threads)});
    logs.push_back(std::filesystem::path(base) / s.name / "log.txt");
  }
  std::fprintf(stderr, "compare_bodies: %zu run(s), %d at a time, %d thread(s) each (logs in %s/<run>/log.txt)\n",
               specs.size(), jobs, threads, base.c_str());
  std::vector<bool> started(specs.size(), false), exited_ok(specs.size(), false);
  bench::runChildren(
      args, logs, jobs,
      [&](std::size_t k, pid_t) {
        started[k] = true;
        std::fprintf(stderr, "running %-24s l0 = %.3f m, dt = %.1e s ...\n", specs[k].name.c_str(), specs[k].l0,
                     specs[k].dt);
      },
      [&](std::size_t k, bool ok) {
        exited_ok[k] = ok;
        std::fprintf(stderr, "  %-24s %s\n", specs[k].name.c_str(), ok ? "done" : "FAILED");
      },
      &g_stop);
  for (std::size_t k = 0; k < specs.size(); ++k) {
    runs.push_back(readChildResult(specs[k], base, logs[k], started[k], exited_ok[k]));
    if (!runs.back().summary.completed)
      std::fprintf(stderr, "  %s FAILED: %s\n", specs[k].name.c_str(), runs.back().summary.failure.c_str());
  }
  return runs;
}

// --child NAME: one run of either table, its result written for the parent.
int runChild(const Plan& plan, const std::string& name) {
  for (const auto& s : kComparison)
    if (s.name == name) {
      const auto res = runOne(plan.scene, s, plan.duration, plan.out);
      writeChildResult(res, plan.out);
      return res.summary.completed ? 0 : 1;
    }
  for (const auto& [model, scheme] : kSweepModels)
    for (const auto& s : sweepSpecs(model, scheme))
      if (s.name == name) {
        const auto res = runOne(plan.scene, s, plan.sweep_duration, plan.out + "/sweep");
        writeChildResult(res, plan.out + "/sweep");
        return res.summary.completed ? 0 : 1;
      }
  throw InputError("<command line>: --child " + name + ": no run of that name");
}

double particleStepsPerSecond(const RunSummary& s) {
  return s.wall_seconds > 0 ? double(s.particles) * double(s.steps) / s.wall_seconds : 0.0;
}

// A run that reached its end time, with a roll history to analyse.
bool reachedEnd(const RunResult& r, double duration) {
  return r.summary.completed && r.roll.t.size() >= 2 && r.roll.t.back() >= duration - 1e-6;
}

// Fig. 10 figures: window [t_from, end], resampled every h. Returns the
// number of failed runs (their rows say "failed"; with the reference failed
// the others get no lag or difference).
int summarize(const std::vector<RunResult>& runs, double t_from, double duration, const std::string& out) {
  const double h = 0.005, forcing = 1.0;
  const auto& ref = runs.front();
  const bool have_ref = reachedEnd(ref, duration);
  const auto ref_y = have_ref ? analysis::resample(ref.roll, t_from, duration, h) : std::vector<double>{};
  int failed = 0;
  std::ofstream csv(out + "/summary.csv");
  if (!csv) throw std::runtime_error("cannot write " + out + "/summary.csv");
  csv.precision(17);  // every digit: two runs' tables compare number for number
  csv << "run,model,integrator,particles,steps,wall_s,particle_steps_per_s,roll_period_s,roll_amplitude_deg,"
         "modulation_index,lag_vs_" << ref.spec.name << "_s,rms_diff_vs_" << ref.spec.name << "_deg\n";
  std::printf("\nRoll of the barge in the oscillating tank, t in [%.0f, %.0f] s (forcing period %.1f s)\n", t_from,
              duration, forcing);
  std::printf("%-24s %9s %8s %9s %10s %9s %10s %10s %10s\n", "run", "particles", "wall s", "p-steps/s", "period s",
              "ampl deg", "modulation", "lag s", "rms d deg");
  for (const auto& r : runs) {
    if (!reachedEnd(r, duration)) {
      std::printf("%-24s FAILED: %s\n", r.spec.name.c_str(), r.summary.failure.c_str());
      csv << r.spec.name << "," << r.spec.model << "," << r.spec.scheme << ",failed\n";
      ++failed;
      continue;
    }
    const auto y = analysis::resample(r.roll, t_from, duration, h);
    const double period = analysis::dominantPeriod(y, h, 0.3, 5.0);
    const auto amps = analysis::amplitudesPerPeriod(y, h, forcing);
    const double amp = analysis::settledAmplitude(amps);
    const double mod = analysis::modulationIndex(amps);
    const double lag = have_ref ? analysis::phaseLag(ref_y, y, h, 0.5) : NAN;
    const double rms = have_ref ? analysis::rmsDifference(ref_y, y) : NAN;
    const double deg = 180.0 / M_PI;
    std::printf("%-24s %9zu %8.1f %9.3g %10.3f %9.3f %10.3f %10.3f %10.3f\n", r.spec.name.c_str(), r.summary.particles,
                r.summary.wall_seconds, particleStepsPerSecond(r.summary), period, amp * deg, mod, lag, rms * deg);
    csv << r.spec.name << "," << r.spec.model << "," << r.spec.scheme << "," << r.summary.particles << ","
        << r.summary.steps << "," << r.summary.wall_seconds << "," << particleStepsPerSecond(r.summary) << ","
        << period << "," << amp * deg << "," << mod << "," << lag << "," << rms * deg << "\n";
  }
  std::printf("(lag and rms difference against %s%s; period from the Fourier peak of the roll)\n",
              ref.spec.name.c_str(), have_ref ? "" : ", which failed: none");
  if (!csv) throw std::runtime_error("cannot write " + out + "/summary.csv");
  return failed;
}

// Error against run time: RMS roll difference against the finest run of the
// same model (work-precision diagram).
int sweep(const Plan& plan) {
  const double duration = plan.sweep_duration;
  const std::string& out = plan.out;
  std::ofstream csv(out + "/sweep.csv");
  if (!csv) throw std::runtime_error("cannot write " + out + "/sweep.csv");
  int failed = 0;
  csv << "model,integrator,l0,dt,particles,steps,wall_s,particle_steps_per_s,rms_error_deg\n";
  std::printf("\nError against run time (%.0f s of the oscillating tank; error = RMS roll difference against the "
              "finest run of the same model)\n",
              duration);
  std::printf("%-20s %7s %9s %9s %9s %11s %12s\n", "model", "l0 m", "dt s", "particles", "wall s", "p-steps/s",
              "error deg");
  for (const auto& [model, scheme] : kSweepModels) {
    const auto runs = runAll(plan, plan.sweep_jobs, sweepSpecs(model, scheme), duration, out + "/sweep");
    const auto& finest = runs.back();
    const double h = 0.005;
    const bool have_ref = reachedEnd(finest, duration);
    const auto ref = have_ref ? analysis::resample(finest.roll, 1.0, duration, h) : std::vector<double>{};
    for (const auto& r : runs) {
      const bool ok = reachedEnd(r, duration);
      if (!ok) ++failed;
      const double err = ok && have_ref
                             ? analysis::rmsDifference(ref, analysis::resample(r.roll, 1.0, duration, h)) * 180 / M_PI
                             : NAN;
      std::printf("%-20s %7.3f %9.1e %9zu %9.1f %11.3g %12.4f%s\n", model.c_str(), r.spec.l0, r.spec.dt,
                  r.summary.particles, r.summary.wall_seconds, particleStepsPerSecond(r.summary), err,
                  ok ? (&r == &finest ? " (reference)" : "") : (&r == &finest ? " (reference) FAILED" : " FAILED"));
      csv << model << "," << scheme << "," << r.spec.l0 << "," << r.spec.dt << "," << r.summary.particles << ","
          << r.summary.steps << "," << r.summary.wall_seconds << "," << particleStepsPerSecond(r.summary) << ",";
      if (ok)
        csv << err << "\n";
      else
        csv << "failed\n";
    }
  }
  return failed;
}

}  // namespace

int main(int argc, char** argv) {
  mps2d::preferPassiveOpenMpWaiting(argv);  // before any OpenMP region; see app/wait_policy.hpp
  Plan plan;
  plan.scene = std::string(MPS2D_SOURCE_DIR) + "/data/oscillating_tank.ini";
  plan.out = "results/compare";
  int jobs = 0;
  std::string child;
  po::options_description desc("compare_bodies: passively moving solid vs equations of motion in the oscillating tank");
  desc.add_options()("help,h", "this help")(
      "scene", po::value(&plan.scene), "scene file (default data/oscillating_tank.ini)")(
      "out,o", po::value(&plan.out), "output folder (default results/compare)")(
      "duration", po::value(&plan.duration), "simulated time of each comparison run [s] (default 10)")(
      "threads", po::value(&plan.threads), "OpenMP threads of each run (default: all cores with --jobs 1, else 1)")(
      "jobs", po::value(&jobs),
      "runs at a time, each in a child process of its own (default: for the comparison the cores divided by "
      "--threads, so one per core; for the sweep 1, since its wall times are what it measures; 1: one after another "
      "in this process). The oscillating tank's 3,362 particles run faster on one thread than on two; wall s is "
      "each run's own, with the others running beside it")(
      "child", po::value(&child), "(used by --jobs) run only the named run and write its result for the parent")(
      "sweep", "also run the error-against-run-time sweep (l0 = 0.02, 0.01, 0.005 m; two time steps each)")(
      "sweep-only", "run only the sweep")(
      "sweep-duration", po::value(&plan.sweep_duration), "simulated time of each sweep run [s] (default 4)");
  po::variables_map vm;
  if (const auto stop = mps2d::bench::parseOptions("compare_bodies", argc, argv, desc, vm)) return *stop;
  const int cores = omp_get_max_threads();  // before --threads changes it (OMP_NUM_THREADS counts)
  return mps2d::bench::exitCodeOf("compare_bodies", [&]() -> int {
    if (plan.threads < 0 || plan.threads > 1024)
      throw InputError("<command line>: --threads " + std::to_string(plan.threads) + ": must be 1 .. 1024");
    if (vm.count("jobs") && (jobs < 1 || jobs > 1024))
      throw InputError("<command line>: --jobs " + std::to_string(jobs) + ": must be 1 .. 1024");
    plan.jobs = vm.count("jobs") ? jobs : std::max(1, cores / std::max(1, plan.threads));
    plan.sweep_jobs = vm.count("jobs") ? jobs : 1;
    std::signal(SIGINT, onStopSignal);
    std::signal(SIGTERM, onStopSignal);
    if (plan.threads > 0) omp_set_num_threads(plan.threads);
    if (!child.empty()) return runChild(plan, child);
    // Every run's scene is read before anything is written: bad input gets
    // exit 2 and leaves no output folder behind.
    const bool comparison = !vm.count("sweep-only"), sweeping = vm.count("sweep") || vm.count("sweep-only");
    if (comparison)
      for (const auto& s : kComparison) readScene(plan.scene, overridesOf(s, plan.duration));
    if (sweeping)
      for (const auto& [model, scheme] : kSweepModels)
        for (const auto& s : sweepSpecs(model, scheme)) readScene(plan.scene, overridesOf(s, plan.sweep_duration));
    std::filesystem::create_directories(plan.out);  // summary.csv and sweep.csv are opened before any run
    int failed = 0;
    if (comparison) {
      const auto runs = runAll(plan, plan.jobs, kComparison, plan.duration, plan.out);
      failed += summarize(runs, std::min(2.0, 0.2 * plan.duration), plan.duration, plan.out);
    }
    if (sweeping) failed += sweep(plan);
    std::printf("\nper-run output under %s/<run>/ ; plots: /usr/bin/python3 scripts/plot_comparison.py %s\n",
                plan.out.c_str(), plan.out.c_str());
    if (failed > 0) {
      // The tables are written, failed rows marked; the exit code says the comparison is incomplete.
      std::fprintf(stderr, "compare_bodies: %d run(s) failed (the tables mark them; each run's reason is above)\n",
                   failed);
      return 1;
    }
    return 0;
  });
}
