// mps2d command line: run a scene, list every option.
// Exit codes: 0 success, 1 the run failed (diverged, did not converge,
// interrupted), 2 bad input. Bad input is refused before any work: the
// command line, the scene (scene.cpp) and the output folder are checked
// before a particle is made, so a refused run leaves nothing behind.
#include <omp.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <thread>

#include "app/run_checkpoint.hpp"
#include "app/runner.hpp"
#include "app/scene.hpp"
#include "mps2d/version.hpp"
#include "wait_policy.hpp"

namespace {

namespace fs = std::filesystem;
namespace po = boost::program_options;

std::atomic<bool> g_stop{false};  // the one piece of process state: a signal handler can reach nothing else
extern "C" void onSignal(int) { g_stop.store(true); }

const char* kUsage =
    "mps2d: 2-D MPS solver for free-surface flow around floating bodies\n"
    "\n"
    "usage:\n"
    "  mps2d run SCENE.ini [-o OUTDIR] [--set section.key=value ...] [--threads N] [--quiet]\n"
    "  mps2d run [SCENE.ini] --resume OUTDIR [--threads N] [--quiet]   continue a stopped run from its checkpoint\n"
    "  mps2d run --help     the options of run\n"
    "  mps2d options        every option of every scene component, with default, unit and description\n"
    "  mps2d --help | --version\n"
    "\n"
    "exit codes: 0 success, 1 the run failed (diverged, CG did not converge, interrupted), 2 bad input\n";

const char* kRunUsage =
    "usage: mps2d run SCENE.ini [-o OUTDIR] [--set section.key=value ...] [--threads N] [--quiet]\n"
    "       mps2d run [SCENE.ini] --resume OUTDIR [--threads N] [--quiet]\n"
    "\n"
    "Runs the scene and writes OUTDIR/STEM.h5, STEM.xdmf and STEM_series.csv (STEM is output.stem).\n"
    "exit codes: 0 success, 1 the run failed (diverged, CG did not converge, interrupted), 2 bad input\n";

/// More threads than this is a typing error, not a machine (libgomp crashes
/// near 100000); the bound leaves room for oversubscription tests.
int maxThreads() { return std::max(1024, 4 * static_cast<int>(std::thread::hardware_concurrency())); }

/// Refuses an output folder that cannot be made or written: a path through a
/// regular file, a folder where files cannot be created (/proc, read-only),
/// run files that exist as folders. Probes by creating and removing a
/// temporary entry, so nothing is left behind.
void checkOutputFolder(const fs::path& outdir, const std::string& stem) {
  const std::string name = outdir.string();
  std::error_code ec;
  fs::path dir = fs::absolute(outdir, ec);
  if (ec) throw mps2d::InputError("-o " + name + ": not a usable path: " + ec.message());
  fs::path existing = dir;
  while (!fs::exists(existing, ec) && existing.has_relative_path()) existing = existing.parent_path();
  if (!fs::is_directory(existing, ec)) {
    if (existing == dir) throw mps2d::InputError("-o " + name + ": exists and is not a folder");
    throw mps2d::InputError("-o " + name + ": " + existing.string() + " is a file, not a folder; the output folder cannot be made under it");
  }
  // The probe: a folder where the output folder is to be made, a file where it exists.
  std::string probe = (existing / ".mps2d-probe-XXXXXX").string();
  const bool made = existing == dir ? [&] {
    const int fd = ::mkstemp(probe.data());
    if (fd < 0) return false;
    ::close(fd);
    ::unlink(probe.c_str());
    return true;
  }() : [&] {
    if (!::mkdtemp(probe.data())) return false;
    ::rmdir(probe.c_str());
    return true;
  }();
  if (!made)
    throw mps2d::InputError("-o " + name + ": cannot " + (existing == dir ? "write files in " : "make a folder in ") +
                            existing.string() + ": " + std::strerror(errno));
  if (existing != dir) return;
  for (const char* suffix : {".h5", ".xdmf", "_series.csv"}) {
    const fs::path f = dir / (stem + suffix);
    if (fs::exists(f, ec) && !fs::is_regular_file(f, ec))
      throw mps2d::InputError("-o " + name + ": " + f.string() + " exists and is not a regular file");
    if (fs::exists(f, ec) && ::access(f.c_str(), W_OK) != 0)
      throw mps2d::InputError("-o " + name + ": " + f.string() + " exists and cannot be overwritten: " +
                              std::strerror(errno));
  }
}

struct RunArgs {
  std::string scene, outdir;
  std::vector<std::string> sets;
  std::string resume;  ///< OUTDIR (or its checkpoint) to continue; empty: a new run
  int threads = 0;  ///< 0: not given (OMP_NUM_THREADS or all cores)
  bool quiet = false;
};

/// The options of `mps2d run` (the scene is positional and not listed).
void declareRunOptions(po::options_description& visible, po::options_description& hidden, RunArgs& a) {
  visible.add_options()("output,o", po::value<std::string>(&a.outdir), "output folder (default: out/<scene name>)")(
      "resume", po::value<std::string>(&a.resume), "continue the run in OUTDIR from its checkpoint")(
      "set", po::value<std::vector<std::string>>(&a.sets)->composing(),
      "override a scene key, section.key=value (repeatable)")(
      "threads", po::value<int>(&a.threads), "OpenMP threads, 1 or more (default: OMP_NUM_THREADS or all cores)")(
      "quiet,q", po::bool_switch(&a.quiet), "no progress on stderr (on a terminal one line rewritten each second; otherwise a line every 5 %)")("help,h", "this help");
  hidden.add_options()("scene", po::value<std::string>(&a.scene), "scene file (optional with --resume)");
}

/// Throws InputError for a thread count outside 1 .. maxThreads().
void checkThreads(const RunArgs& a, bool given) {
  const int hi = maxThreads();
  if (given && (a.threads < 1 || a.threads > hi))
    throw mps2d::InputError("<command line>: --threads = " + std::to_string(a.threads) + ": must lie in [1, " +
                            std::to_string(hi) + "] (leave it out for OMP_NUM_THREADS or all cores)");
  if (!given && omp_get_max_threads() > hi)
    throw mps2d::InputError("OMP_NUM_THREADS = " + std::to_string(omp_get_max_threads()) + ": must lie in [1, " +
                            std::to_string(hi) + "]");
}

int runCommand(int argc, char** argv) {
  RunArgs a;
  po::options_description visible("options"), hidden, all;
  declareRunOptions(visible, hidden, a);
  all.add(visible).add(hidden);
  po::positional_options_description pos;
  pos.add("scene", 1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(pos).run(), vm);
    if (vm.count("help")) {
      std::cout << kRunUsage << "\n" << visible;
      return 0;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "mps2d run: <command line>: " << e.what() << "\n" << kRunUsage << "\n" << visible;
    return 2;
  }
  if (a.scene.empty() && a.resume.empty()) {
    std::cerr << "mps2d run: <command line>: the scene file is required (or --resume OUTDIR)\n" << kRunUsage;
    return 2;
  }
  std::string cmd;
  for (int i = 0; i < argc; ++i) cmd += (i ? " " : "") + std::string(argv[i]);
  // From here a signal stops the work: building the scene polls it, and so
  // does the run loop.
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    checkThreads(a, vm.count("threads") > 0);
    if (vm.count("threads")) omp_set_num_threads(a.threads);
    const auto d = a.resume.empty() ? mps2d::readScene(a.scene, a.sets)
                                    : mps2d::resumeScene(a.scene, a.resume, a.sets, a.outdir);
    for (const auto& w : d.warnings) std::cerr << "mps2d: warning: " << w << "\n";
    if (a.outdir.empty()) a.outdir = "out/" + fs::path(a.scene).stem().string();
    checkOutputFolder(a.outdir, d.output.stem);
    mps2d::RunControl ctl;
    ctl.progress = !a.quiet;
    ctl.stop = &g_stop;
    ctl.command_line = "mps2d " + cmd;
    ctl.overrides = a.sets;
    ctl.resume = !a.resume.empty();
    const auto s = mps2d::runScene(d, a.outdir, ctl);
    std::printf("%s: %ld steps to t = %.6g s, %zu particles, %.2f s wall (%.3g particle-steps/s), %ld CG iterations "
                "(%s)\n",
                s.completed ? "completed" : "FAILED", s.steps, s.sim_time, s.particles, s.wall_seconds,
                s.wall_seconds > 0 ? double(s.particles) * double(s.steps) / s.wall_seconds : 0.0, s.cg_iterations,
                s.linear_solver.empty() ? "no pressure solve" : s.linear_solver.c_str());
    std::printf("output: %s\n        %s\n        %s\n", s.h5.c_str(), s.xdmf.c_str(), s.csv.c_str());
    if (!s.courant_warning.empty())
      std::cerr << "mps2d: warning: " << s.courant_warning << " (largest " << s.fixed_step_courant << " l0 per step)\n";
    if (!s.completed) {
      std::cerr << "mps2d: run failed " << s.failure << "\n"
                << "mps2d: results up to the failure are kept in " << s.h5 << "\n";
      return 1;
    }
    return 0;
  } catch (const mps2d::InputError& e) {
    std::cerr << "mps2d: bad input: " << e.what() << "\n";
    return 2;
  } catch (const mps2d::BuildInterrupted& e) {
    std::cerr << "mps2d: " << e.what() << "; nothing was written\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "mps2d: error: " << e.what() << "\n";
    return 1;
  }
}

int optionsCommand(int argc, char** argv) {
  const std::string usage = "usage: mps2d options\n  every option of every scene component, with default, unit and description\n";
  if (argc > 1) {
    const std::string arg = argv[1];
    if (arg == "--help" || arg == "-h") {
      std::cout << usage;
      return 0;
    }
    std::cerr << "mps2d options: <command line>: unexpected argument '" << arg << "'\n" << usage;
    return 2;
  }
  std::cout << mps2d::describeAllOptions();
  return 0;
}

/// The commands; `argv[0]` of each is the command's name.
struct Command {
  const char* name;
  int (*run)(int argc, char** argv);
};
const Command kCommands[] = {{"run", runCommand}, {"options", optionsCommand}};

}  // namespace

int main(int argc, char** argv) {
  mps2d::preferPassiveOpenMpWaiting(argv);  // before any OpenMP region; see app/wait_policy.hpp
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kUsage;
    return 0;
  }
  if (cmd == "--version") {
    std::cout << "mps2d " << mps2d::kVersion << "\n";
    return 0;
  }
  for (const auto& c : kCommands)
    if (cmd == c.name) return c.run(argc - 1, argv + 1);
  std::cerr << "mps2d: unknown command '" << cmd << "'\n" << kUsage;
  return 2;
}
