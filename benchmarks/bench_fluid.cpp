// bench_fluid: wall time of the MPS fluid step (Simulation::step, no output)
// on dam-break scenes at several OpenMP thread counts. It measures and
// prints; it asserts nothing, so it is not a test.
//
// Every run builds the scene afresh (not timed), takes --warmup untimed
// steps, then times --steps steps. Runs are interleaved (repeat 1 at every
// thread count, then repeat 2, ...) so a change in the load of a shared
// machine spreads over all thread counts; the table gives medians.
//
//   bench_fluid                                  large dam break, 1 and 2 threads, 200 steps, 3 repeats
//   bench_fluid --steps 2 --repeats 1 --threads 1   smoke run (a few seconds)
//   bench_fluid --scene A.ini --scene B.ini ...  several scenes: also fits time per step ~ N^p
//   bench_fluid --solver cg_jacobi --solver cg_amg  pressure solvers side by side (interleaved)
//   bench_fluid --l0 0.02 --l0 0.01 --l0 0.005 --steps 5 --repeats 1
//                                                one scene at several spacings: fits cost and
//                                                iterations per step against particle count
//   bench_fluid --baseline a7a026d               also builds that commit's bench_fluid (Release, in a
//                                                temporary folder) and runs it in turn with this build;
//                                                prints the ratio of the median wall times
//
// The CG% column is the whole pressure solve; setup% is the part of it spent
// on the preconditioner set-up or the factorisation.
#include <omp.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "app/scene.hpp"
#include "config/cli.hpp"
#include "benchmarks/machine_ceilings.hpp"
#include "analysis/pressure_analysis.hpp"
#include "app/wait_policy.hpp"

namespace {

using namespace mps2d;

struct Sample {
  double wall = 0, cpu = 0, sim_time = 0;
  long cg_iterations = 0;
  PhaseTimes phases;  ///< of the timed steps only
  double setup = 0;   ///< preconditioner set-up / factorisation, inside phases.cg
  std::size_t matrix_rows = 0, matrix_nonzeros = 0;  ///< the last step's pressure matrix
};

struct Row {
  std::string scene;
  std::string solver;  ///< solver.linear_solver, "(scene)" for the scene's own, or "baseline <commit>"
  int threads = 0;
  std::size_t particles = 0;
  int steps = 0;
  std::vector<Sample> samples;
};

using mps2d::analysis::median;

double cpuSeconds() { return double(std::clock()) / CLOCKS_PER_SEC; }  // all threads of the process

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return in ? a + " " + b + " " + c : "n/a";
}

Sample runOnce(const SceneDescription& d, int warmup, int steps, std::size_t& particles) {
  BuiltScene built = buildScene(d);
  Simulation& sim = *built.sim;
  particles = sim.particles().size();
  for (int i = 0; i < warmup; ++i) sim.step();
  const PhaseTimes p0 = sim.phaseTimes();
  const double t0 = sim.time(), c0 = cpuSeconds(), w0 = omp_get_wtime();
  Sample s;
  for (int i = 0; i < steps; ++i) {
    const StepReport r = sim.step();
    s.cg_iterations += r.pressure.iterations;
    s.setup += r.pressure.setup_seconds;
  }
  s.wall = omp_get_wtime() - w0;
  s.cpu = cpuSeconds() - c0;
  s.sim_time = sim.time() - t0;
  s.matrix_rows = static_cast<std::size_t>(sim.pressureSolver().matrix().rows());
  s.matrix_nonzeros = static_cast<std::size_t>(sim.pressureSolver().matrix().nonZeros());
  const PhaseTimes& p1 = sim.phaseTimes();
  s.phases = {p1.neighbors - p0.neighbors, p1.assembly - p0.assembly, p1.cg - p0.cg, p1.other - p0.other};
  return s;
}

struct Summary {
  double wall, rate, wall_per_sim, wall_per_sim_kp, cpu_per_wall, cg_per_step;
  double share[4];  ///< neighbours, assembly, CG, rest (= wall - the other three) of the median run [%]
  double setup_share;  ///< set-up part of CG% [%]
};

// The bytes one product y = A x moves at least: each nonzero's value and
// column (12 bytes), each row's offset, x_i gathered once and y_i written.
double spmvBytes(const Sample& s) { return 12.0 * double(s.matrix_nonzeros) + 20.0 * double(s.matrix_rows); }

Summary summarise(const Row& r) {
  std::vector<double> wall, sim, cpu, cg;
  for (const auto& s : r.samples) {
    wall.push_back(s.wall);
    sim.push_back(s.sim_time);
    cpu.push_back(s.cpu / s.wall);
    cg.push_back(double(s.cg_iterations) / r.steps);
  }
  Summary m{};
  m.wall = median(wall);
  m.rate = double(r.particles) * r.steps / m.wall;
  m.wall_per_sim = m.wall / median(sim);
  m.wall_per_sim_kp = m.wall_per_sim / (double(r.particles) / 1000.0);
  m.cpu_per_wall = median(cpu);
  m.cg_per_step = median(cg);
  // Phase shares of the median run (the lower middle one for an even count),
  // so that one run slowed down by a busy machine does not skew them.
  std::vector<const Sample*> order;
  for (const auto& s : r.samples) order.push_back(&s);
  std::sort(order.begin(), order.end(), [](const Sample* a, const Sample* b) { return a->wall < b->wall; });
  const Sample& mid = *order[(order.size() - 1) / 2];
  const PhaseTimes& p = mid.phases;
  const double ph[4] = {p.neighbors, p.assembly, p.cg, mid.wall - p.neighbors - p.assembly - p.cg};
  for (int k = 0; k < 4; ++k) m.share[k] = 100.0 * ph[k] / mid.wall;
  m.setup_share = 100.0 * mid.setup / mid.wall;
  return m;
}

// Least-squares slope of log y against log x.
double logSlope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += std::log(x[i]) / double(n);
    my += std::log(y[i]) / double(n);
  }
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
  }
  return sxx > 0 ? sxy / sxx : NAN;
}

void printFits(const std::vector<Row>& rows) {
  std::map<std::pair<std::string, int>, std::vector<const Row*>> by_threads;
  for (const auto& r : rows) by_threads[{r.solver, r.threads}].push_back(&r);
  for (const auto& [key, rs] : by_threads) {
    const int threads = key.second;
    if (rs.size() < 2) continue;
    std::vector<double> n, per_step, cg_its, per_it, phase[4];
    for (const Row* r : rs) {
      const Summary m = summarise(*r);
      n.push_back(double(r->particles));
      per_step.push_back(m.wall / r->steps);
      cg_its.push_back(m.cg_per_step);
      per_it.push_back(m.cg_per_step > 0 ? m.wall / r->steps * m.share[2] / 100.0 / m.cg_per_step : NAN);
      for (int k = 0; k < 4; ++k) phase[k].push_back(m.wall / r->steps * m.share[k] / 100.0);
    }
    std::printf("\nscaling over %zu scenes, solver %s, %d thread(s), least-squares fit of log y = p log N + c:\n",
                rs.size(), key.first.c_str(), threads);
    std::printf("  wall s per step       p = %.2f\n", logSlope(n, per_step));
    const char* names[4] = {"neighbour search", "assembly", "CG", "rest"};
    for (int k = 0; k < 4; ++k) std::printf("    %-19s p = %.2f\n", names[k], logSlope(n, phase[k]));
    std::printf("  CG iterations/step    p = %.2f\n", logSlope(n, cg_its));
    std::printf("  CG s per iteration    p = %.2f\n", logSlope(n, per_it));
  }
}

void printTable(std::ostream& out, const std::vector<Row>& rows, bool csv) {
  const char* head[] = {"scene",         "solver",           "threads",      "particles",    "steps",
                        "wall_s",        "particle_steps_per_s", "wall_s_per_sim_s", "wall_s_per_sim_s_per_1000_particles",
                        "speedup",       "cpu_per_wall",     "neighbours_%", "assembly_%",   "cg_%",
                        "setup_%",       "rest_%",           "cg_it_per_step"};
  char buf[640];
  if (csv) {
    for (std::size_t k = 0; k < std::size(head); ++k) out << (k ? "," : "") << head[k];
    out << "\n";
  } else {
    std::snprintf(buf, sizeof buf, "%-22s %-16s %3s %9s %5s %9s %12s %9s %8s %7s %7s %6s %6s %6s %6s %6s %8s\n",
                  "scene", "solver", "thr", "particles", "steps", "wall [s]", "part-st/s", "wall/sim", "w/s/kp",
                  "speedup", "cpu/wall", "neigh%", "assem%", "CG%", "setup%", "rest%", "CG it/st");
    out << buf;
  }
  std::map<std::string, double> base;  // median wall of each scene and solver's first thread count
  for (const auto& r : rows) {
    const Summary m = summarise(r);
    const double b = base.emplace(r.scene + "|" + r.solver, m.wall).first->second;
    const char* fmt = csv ? "%s,%s,%d,%zu,%d,%.4g,%.4g,%.4g,%.4g,%.3f,%.2f,%.1f,%.1f,%.1f,%.1f,%.1f,%.2f\n"
                          : "%-22s %-16s %3d %9zu %5d %9.3f %12.4g %9.4g %8.4g %7.3f %7.2f %6.1f %6.1f %6.1f %6.1f "
                            "%6.1f %8.2f\n";
    std::snprintf(buf, sizeof buf, fmt, r.scene.c_str(), r.solver.c_str(), r.threads, r.particles, r.steps, m.wall,
                  m.rate, m.wall_per_sim, m.wall_per_sim_kp, b / m.wall, m.cpu_per_wall, m.share[0], m.share[1],
                  m.share[2], m.setup_share, m.share[3], m.cg_per_step);
    out << buf;
  }
}

// ---- the baseline: an older commit's bench_fluid, built and run beside this one ----

std::string shellQuote(const std::string& a) {
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int runCommand(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return st == -1 ? -1 : (WIFEXITED(st) ? WEXITSTATUS(st) : 128);
}

std::string firstLineOf(const std::string& cmd) {
  std::string line;
  if (FILE* f = popen(cmd.c_str(), "r")) {
    char b[256];
    if (std::fgets(b, sizeof b, f)) line = b;
    pclose(f);
  }
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return line;
}

/// Builds `commit`'s bench_fluid (git archive of this source tree's
/// repository into DIR/src, CMake Release in DIR/build) unless DIR already
/// holds it; returns the binary's path. Throws with the log's path on failure.
std::filesystem::path buildBaseline(const std::string& commit, std::filesystem::path dir, std::string& sha) {
  namespace fs = std::filesystem;
  const std::string repo = MPS2D_SOURCE_DIR;
  sha = firstLineOf("git -C " + shellQuote(repo) + " rev-parse --verify --quiet " + shellQuote(commit + "^{commit}"));
  if (sha.size() != 40) throw std::runtime_error("--baseline: '" + commit + "' is not a commit of " + repo);
  if (dir.empty()) dir = fs::temp_directory_path() / ("mps2d-baseline-" + sha.substr(0, 12));
  const fs::path bin = dir / "build" / "benchmarks" / "bench_fluid", log = dir / "build.log";
  if (fs::exists(bin)) {
    std::fprintf(stderr, "# baseline %s: reusing %s\n", sha.substr(0, 12).c_str(), bin.c_str());
    return bin;
  }
  fs::create_directories(dir / "src");
  const bool ccache = runCommand("command -v ccache >/dev/null 2>&1") == 0;
  const std::string q = shellQuote((dir / "src").string()), b = shellQuote((dir / "build").string());
  const std::string cmd = "{ git -C " + shellQuote(repo) + " archive " + sha + " | tar -x -C " + q + " && cmake -S " +
                          q + " -B " + b + " -DCMAKE_BUILD_TYPE=Release" +
                          (ccache ? " -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache" : "") +
                          " && cmake --build " + b + " --target bench_fluid -j2; } > " + shellQuote(log.string()) +
                          " 2>&1";
  std::fprintf(stderr, "# baseline %s: building bench_fluid in %s (log %s)\n", sha.substr(0, 12).c_str(),
               dir.c_str(), log.c_str());
  if (runCommand(cmd) != 0 || !fs::exists(bin))
    throw std::runtime_error("--baseline: building " + sha + " failed; see " + log.string());
  return bin;
}

/// One run of the baseline binary (one repeat, one thread count); its CSV row becomes a Sample.
Sample runBaseline(const std::filesystem::path& bin, const std::string& scene, const std::vector<std::string>& sets,
                   int warmup, int steps, int threads, std::size_t& particles) {
  const std::filesystem::path csv =
      std::filesystem::temp_directory_path() / ("bench_fluid_baseline_" + std::to_string(::getpid()) + ".csv");
  std::string cmd = shellQuote(bin.string()) + " --scene " + shellQuote(scene) + " --steps " + std::to_string(steps) +
                    " --warmup " + std::to_string(warmup) + " --repeats 1 --threads " + std::to_string(threads) +
                    " --csv " + shellQuote(csv.string());
  for (const auto& s : sets) cmd += " --set " + shellQuote(s);
  const std::string log = csv.string() + ".log";
  if (runCommand(cmd + " > " + shellQuote(log) + " 2>&1") != 0)
    throw std::runtime_error("baseline run failed: " + cmd + " (output in " + log + ")");
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  auto split = [](const std::string& t) {
    std::vector<std::string> f;
    std::stringstream ss(t);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    return f;
  };
  const auto h = split(header), v = split(line);
  auto field = [&](const std::string& name) {
    for (std::size_t k = 0; k < h.size() && k < v.size(); ++k)
      if (h[k] == name) return std::stod(v[k]);
    throw std::runtime_error("baseline CSV " + csv.string() + " has no column " + name);
  };
  Sample s;
  particles = static_cast<std::size_t>(field("particles"));
  s.wall = field("wall_s");
  s.cpu = field("cpu_per_wall") * s.wall;
  s.sim_time = s.wall / field("wall_s_per_sim_s");
  s.cg_iterations = std::lround(field("cg_it_per_step") * steps);
  s.phases.neighbors = field("neighbours_%") / 100.0 * s.wall;
  s.phases.assembly = field("assembly_%") / 100.0 * s.wall;
  s.phases.cg = field("cg_%") / 100.0 * s.wall;
  s.phases.other = s.wall - s.phases.neighbors - s.phases.assembly - s.phases.cg;
  std::filesystem::remove(csv);
  std::filesystem::remove(log);
  return s;
}

/// For each row of this build, the baseline row of the same scene and thread
/// count: the ratio of the median walls, and the median of the per-repeat ratios.
void printBaselineRatios(const std::vector<Row>& rows) {
  bool any = false;
  for (const auto& b : rows) {
    if (b.solver.rfind("baseline", 0) != 0) continue;
    for (const auto& r : rows) {
      if (r.scene != b.scene || r.threads != b.threads || &r == &b || r.solver.rfind("baseline", 0) == 0) continue;
      if (!any) std::printf("\nspeed against the baseline (baseline wall / this wall; > 1 is faster):\n");
      any = true;
      std::vector<double> bw, tw, pair, bc, tc;
      for (std::size_t k = 0; k < r.samples.size() && k < b.samples.size(); ++k) {
        bw.push_back(b.samples[k].wall);
        tw.push_back(r.samples[k].wall);
        pair.push_back(b.samples[k].wall / r.samples[k].wall);
        bc.push_back(b.samples[k].cpu);
        tc.push_back(r.samples[k].cpu);
      }
      // On a shared machine the process CPU time is the steadier measure of
      // work at one thread (at more, spinning OpenMP threads inflate it).
      std::printf("  %-22s %-16s %d thread(s): ratio of medians %.3f (%.3f s / %.3f s), median of paired ratios "
                  "%.3f over %zu pairs; CPU seconds: ratio of medians %.3f (%.3f / %.3f)\n",
                  r.scene.c_str(), r.solver.c_str(), r.threads, median(bw) / median(tw), median(bw), median(tw),
                  median(pair), pair.size(), median(bc) / median(tc), median(bc), median(tc));
    }
  }
}

double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // kB on Linux
}

}  // namespace

// --ceilings: the machine's triad bandwidth on a working set of one pressure
// matrix and its fork-join cost, at each thread count; then, per run, the
// CG time per step (set-up excluded) against its lower bound, one
// matrix-vector product per iteration at that bandwidth.
void printCeilings(const std::vector<Row>& rows) {
  std::printf("\nmachine ceilings (--ceilings; medians of 5 rounds of a triad a = b + s c, 24 bytes an element):\n");
  std::printf("%-22s %3s %10s %10s %12s %14s %12s %8s\n", "scene", "thr", "matrix MB", "triad GB/s", "fork-join us",
              "CG ms/step", "bound ms/st", "CG/bound");
  // Each measured once: the bandwidth per (scene, threads), since the
  // working set is the scene's matrix; the fork-join per thread count.
  std::map<std::pair<std::string, int>, double> bandwidth;
  std::map<int, double> fork_join;
  for (const auto& r : rows) {
    if (r.samples.empty() || r.samples.back().matrix_nonzeros == 0) continue;  // the baseline's runs: no matrix
    const double bytes = spmvBytes(r.samples.back());
    omp_set_num_threads(r.threads);
    const auto key = std::make_pair(r.scene, r.threads);
    if (!bandwidth.count(key)) bandwidth[key] = mps2d::bench::triadBandwidth(static_cast<std::size_t>(bytes));
    if (!fork_join.count(r.threads)) fork_join[r.threads] = mps2d::bench::forkJoinMicroseconds();
    const double gbs = bandwidth[key], fj = fork_join[r.threads];
    std::vector<double> cg_ms, bound_ms;
    for (const auto& s : r.samples) {
      cg_ms.push_back((s.phases.cg - s.setup) / r.steps * 1e3);
      bound_ms.push_back(double(s.cg_iterations) / r.steps * spmvBytes(s) / (gbs * 1e9) * 1e3);
    }
    const double cg = median(cg_ms), bound = median(bound_ms);
    std::printf("%-22s %3d %10.2f %10.1f %12.1f %14.2f %12.3f %8.1f\n", r.scene.c_str(), r.threads, bytes / 1e6, gbs, fj,
                cg, bound, bound > 0.0 ? cg / bound : 0.0);
  }
}

namespace {

/// What the command line asks for.
struct BenchOptions {
  std::vector<std::string> scenes, sets, solvers;
  std::vector<double> spacings;
  std::vector<int> threads;
  int steps = 200, repeats = 3, warmup = 0;
  double dt = 0.0;
  std::string csv, baseline, baseline_dir;
  bool ceilings = false;
};

/// Throws po::error for an option out of its range.
void checkOptions(const BenchOptions& o) {
  if (o.steps < 1 || o.repeats < 1 || o.warmup < 0 || o.dt < 0.0)
    throw boost::program_options::error("--steps and --repeats must be positive, --warmup and --dt not negative");
  for (int t : o.threads)
    if (t < 1) throw boost::program_options::error("--threads must be positive");
  for (double l : o.spacings)
    if (!(l > 0.0)) throw boost::program_options::error("--l0 must be positive");
  for (const auto& n : o.solvers) {
    const auto names = pressureSolverChoices();
    if (std::find(names.begin(), names.end(), n) == names.end()) {
      std::string valid;
      for (const auto& v : names) valid += (valid.empty() ? "" : ", ") + v;
      throw boost::program_options::error("--solver '" + n + "': unknown; valid names are: " + valid);
    }
  }
}

/// A scene at one spacing: every scene at every --l0 (or at its own spacing).
struct BenchCase {
  std::string file, name;
  std::vector<std::string> sets;
};

std::vector<BenchCase> benchCases(const BenchOptions& o) {
  std::vector<BenchCase> cases;
  for (const auto& f : o.scenes) {
    const std::string stem = std::filesystem::path(f).stem().string();
    if (o.spacings.empty()) cases.push_back({f, stem, o.sets});
    for (double l : o.spacings) {
      char v[64];
      std::snprintf(v, sizeof v, "%g", l);
      auto ov = o.sets;
      ov.push_back(std::string("domain.l0=") + v);
      cases.push_back({f, stem + "@" + v, ov});
    }
  }
  return cases;
}

void printHeader(const BenchOptions& o, const std::filesystem::path& baseline_bin, const std::string& baseline_sha) {
  std::printf("# bench_fluid: %d timed steps after %d warm-up, %d repeat(s), threads", o.steps, o.warmup, o.repeats);
  for (int t : o.threads) std::printf(" %d", t);
  std::printf("; omp_get_num_procs() = %d; load average at start %s\n", omp_get_num_procs(), loadAverage().c_str());
  if (o.dt > 0.0)
    std::printf("# fixed dt = %g s in every scene\n", o.dt);
  else
    std::printf("# time step: each scene's own; adaptive dt is fine here, since every run takes the same number "
                "of steps from the same state, so the dt sequence and the work are the same at every thread count\n");
  if (!baseline_bin.empty())
    std::printf("# baseline: commit %s (%s), run in turn with this build, its default pressure solver\n",
                baseline_sha.c_str(), baseline_bin.c_str());
  std::fflush(stdout);
}

/// Times every case at every thread count, the baseline first, then each
/// solver, `repeats` rounds in turn; one row per (case, thread count, solver).
std::vector<Row> timeCases(const BenchOptions& o, const std::vector<BenchCase>& cases,
                           const std::filesystem::path& baseline_bin, const std::string& baseline_sha) {
  std::vector<Row> rows;
  struct Job {
    std::size_t scene, row;  ///< index into cases and rows
    int solver;  ///< index into solvers, -1: the baseline
  };
  std::vector<Job> jobs;
  std::vector<std::vector<SceneDescription>> descs(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i)
    for (const auto& sv : o.solvers) {
      auto ov = cases[i].sets;
      if (!sv.empty()) ov.push_back("solver.linear_solver=" + sv);
      descs[i].push_back(readScene(cases[i].file, ov));
    }
  for (std::size_t i = 0; i < cases.size(); ++i) {
    for (int t : o.threads) {
      if (!baseline_bin.empty()) {
        jobs.push_back({i, rows.size(), -1});
        rows.push_back({cases[i].name, "baseline " + baseline_sha.substr(0, 7), t, 0, o.steps, {}});
      }
      for (std::size_t k = 0; k < o.solvers.size(); ++k) {
        jobs.push_back({i, rows.size(), static_cast<int>(k)});
        rows.push_back({cases[i].name, o.solvers[k].empty() ? descs[i][k].sim.pressure.linear_solver : o.solvers[k], t,
                        0, o.steps, {}});
      }
    }
  }
  // Make each solver once before timing: cg_amg initialises MPI and hypre
  // for the process on first use (about 0.6 s here), a one-time cost.
  // ("auto" may pick cg_amg, so it is initialised for it too.)
  for (const auto& d : descs.front())
    makeLinearSolver(d.sim.pressure.linear_solver == "auto" ? "cg_amg" : d.sim.pressure.linear_solver);
  for (int rep = 0; rep < o.repeats; ++rep)
    for (const Job& j : jobs) {
      Row& row = rows[j.row];
      Sample s;
      if (j.solver < 0) {
        s = runBaseline(baseline_bin, std::filesystem::absolute(cases[j.scene].file).string(), cases[j.scene].sets,
                        o.warmup, o.steps, row.threads, row.particles);
      } else {
        omp_set_num_threads(row.threads);  // Eigen's sparse products follow omp_get_max_threads()
        s = runOnce(descs[j.scene][static_cast<std::size_t>(j.solver)], o.warmup, o.steps, row.particles);
      }
      row.samples.push_back(s);
      std::fprintf(stderr, "  %s, %s, %d thread(s), repeat %d: %.3f s wall, %.2f cpu/wall, %.2f CG it/step\n",
                   row.scene.c_str(), row.solver.c_str(), row.threads, rep + 1, s.wall, s.cpu / s.wall,
                   double(s.cg_iterations) / o.steps);
    }
  return rows;
}

/// The tables, fits, ratios and memory; the CSV if asked. Exit code.
int report(const BenchOptions& o, const std::vector<Row>& rows) {
  std::printf("\n");
  printTable(std::cout, rows, false);
  printFits(rows);
  printBaselineRatios(rows);
  if (o.ceilings) printCeilings(rows);
  std::size_t most = 0;
  for (const auto& r : rows) most = std::max(most, r.particles);
  std::printf("\n# peak resident memory of this process %.1f MiB (%.2f kB per particle of the largest scene)\n",
              peakRssMiB(), most ? peakRssMiB() * 1024.0 / double(most) : 0.0);
  std::printf("# load average at end %s\n", loadAverage().c_str());
  if (!o.csv.empty()) {
    std::ofstream out(o.csv);
    printTable(out, rows, true);
    if (!out) {
      std::cerr << "bench_fluid: cannot write " << o.csv << "\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  mps2d::preferPassiveOpenMpWaiting(argv);  // before any OpenMP region; see app/wait_policy.hpp
  namespace po = boost::program_options;
  BenchOptions o;
  po::options_description desc(
      "bench_fluid: times the MPS fluid step of dam-break scenes at several OpenMP thread counts\n"
      "(each run builds the scene afresh, untimed; then --warmup untimed steps and --steps timed ones)");
  desc.add_options()("help,h", "this help")(
      "scene", po::value(&o.scenes)->composing()->default_value({MPS2D_SOURCE_DIR "/data/dambreak_large.ini"},
                                                               MPS2D_SOURCE_DIR "/data/dambreak_large.ini"),
      "scene file (repeatable; with several, or with several --l0, time per step is also fitted against particle count)")(
      "steps", po::value(&o.steps)->default_value(o.steps), "timed steps per run")(
      "warmup", po::value(&o.warmup)->default_value(o.warmup), "untimed steps before the timed ones")(
      "repeats", po::value(&o.repeats)->default_value(o.repeats), "runs per scene and thread count (medians are shown)")(
      "threads", po::value(&o.threads)->multitoken()->composing()->default_value({1, 2}, "1 2"),
      "OpenMP thread counts; speed-up is relative to the first")(
      "solver", po::value(&o.solvers)->composing(),
      "pressure solver, i.e. --set solver.linear_solver=NAME (repeatable: the solvers take turns); "
      "default: the scene's own")(
      "l0", po::value(&o.spacings)->multitoken()->composing(),
      "run every scene at each of these particle spacings [m] (--set domain.l0=L0); repeatable")(
      "dt", po::value(&o.dt)->default_value(o.dt),
      "fixed time step [s], i.e. --set time.adaptive=false --set time.dt=DT; 0: the scene's own")(
      "set", po::value(&o.sets)->composing(), "scene override section.key=value (repeatable)")(
      "baseline", po::value(&o.baseline),
      "also build this commit's bench_fluid (git archive + CMake Release) and run it on the same scenes, "
      "in turn with this build's runs; prints the ratio of median wall times")(
      "baseline-dir", po::value(&o.baseline_dir),
      "where to build the baseline (default: a folder named after the commit in the temporary directory; "
      "a folder that already holds the binary is reused)")(
      "csv", po::value(&o.csv), "also write the table to this CSV file")(
      "ceilings", po::bool_switch(&o.ceilings),
      "also measure the machine's ceilings at each thread count (triad bandwidth on a working set the size of "
      "the pressure matrix, the cost of a fork-join) and set each run's pressure solve against one sparse "
      "matrix-vector product per CG iteration at that bandwidth");
  po::variables_map vm;
  if (const auto stop = mps2d::bench::parseOptions("bench_fluid", argc, argv, desc, vm)) return *stop;
  try {
    checkOptions(o);
  } catch (const po::error& e) {
    std::cerr << "bench_fluid: <command line>: " << e.what() << "\n" << desc << "\n";
    return 2;
  }
  if (o.dt > 0.0) {
    o.sets.push_back("time.adaptive=false");
    o.sets.push_back("time.dt=" + std::to_string(o.dt));
  }
  if (o.solvers.empty()) o.solvers.push_back("");  // the scene's own
  const std::vector<BenchCase> cases = benchCases(o);

  std::filesystem::path baseline_bin;
  std::string baseline_sha;
  if (!o.baseline.empty()) {
    try {
      baseline_bin = buildBaseline(o.baseline, o.baseline_dir, baseline_sha);
    } catch (const std::exception& e) {
      std::cerr << "bench_fluid: " << e.what() << "\n";
      return 1;
    }
  }
  printHeader(o, baseline_bin, baseline_sha);
  std::vector<Row> rows;
  try {
    rows = timeCases(o, cases, baseline_bin, baseline_sha);
  } catch (const InputError& e) {
    std::cerr << "bench_fluid: bad input: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "bench_fluid: " << e.what() << "\n";
    return 1;
  }
  return report(o, rows);
}
