#pragma once
// Runs a built scene to its end time, writing the run's HDF5, XDMF and CSV.
#include <atomic>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "scene.hpp"

namespace mps2d {

struct RunControl {
  bool progress = false;                   ///< progress line on stderr
  const std::atomic<bool>* stop = nullptr; ///< set (e.g. by SIGINT) to stop after the current step
  /// The signal that set `stop` (SIGINT, SIGTERM, SIGHUP), for the message
  /// and the status; null or 0: a stop asked for by the caller.
  const std::atomic<int>* stop_signal = nullptr;
  /// Gives reserved disk space back (app/output_folder.hpp) when writing the
  /// results fails, so the run can still flush, checkpoint and record its
  /// end; may be empty. Returns false if nothing was reserved any more.
  std::function<bool()> release_reserve;
  std::string command_line;
  /// The --set overrides of the command line (stored in checkpoints).
  std::vector<std::string> overrides;
  /// Continue the run in outdir from its checkpoint (app/run_checkpoint.hpp)
  /// instead of starting it.
  bool resume = false;
  /// Called after every step (benchmarks, tests); may be empty.
  std::function<void(const Simulation&, const StepReport&)> on_step;
};

struct RunSummary {
  bool completed = false;
  /// Stopped by ctl.stop (a signal): the run is resumable from its
  /// checkpoint; `failure` says when, by what, and how to continue.
  bool interrupted = false;
  std::string failure;  ///< empty when completed
  /// A failed run (not an interrupted one): the check that stopped it, the
  /// simulated time and the step that failed, as the SimulationError (or,
  /// for results that could not be written, OutputWrite) carried them; the
  /// run file's failure_check, failure_time and failure_step say the same.
  std::optional<FailureCheck> failure_check;
  double failure_time = std::numeric_limits<double>::quiet_NaN();
  long failure_step = -1;
  long steps = 0;
  double sim_time = 0.0;
  double wall_seconds = 0.0;
  long cg_iterations = 0;
  std::size_t particles = 0;
  std::string linear_solver;  ///< the pressure solve in use (what "auto" picked)
  PhaseTimes phases;
  std::filesystem::path h5, xdmf, csv;
  /// With a fixed step (time.adaptive = false): the largest u_max dt / l0 of
  /// the run (u_max over every moving particle, Simulation::fastestSpeed),
  /// and, when it exceeded time.courant, a warning saying when and by how much.
  double fixed_step_courant = 0.0;
  std::string courant_warning;
};

/// Builds and runs; every result written up to a failure is kept and the
/// file's `status` attribute says how the run ended: "completed",
/// "interrupted: ..." or "failed: ...". When the results themselves cannot
/// be written (a full disk), the run stops, gives back ctl.release_reserve's
/// space, flushes what it has and writes a checkpoint if it can, and says so
/// in `failure`; it never ends with the status "running". Writes the checkpoint
/// OUTDIR/STEM.checkpoint at the output.checkpoint_* intervals and when
/// ctl.stop is set, and removes it when the run completes. With ctl.resume
/// it continues from that checkpoint, appending to the run's files; a
/// checkpoint that does not fit the scene throws InputError before any work.
RunSummary runScene(const SceneDescription& d, const std::filesystem::path& outdir, const RunControl& ctl);

}  // namespace mps2d
