#pragma once
// Checkpoints of a whole run (mps2d run; mps2d run --resume OUTDIR): the
// Simulation's state (Simulation::saveState) plus the run loop's own state
// and the identity of the run, in OUTDIR/STEM.checkpoint (core/checkpoint.hpp).
//
// A run is resumed only by the same program build, on the same scene with
// the same resolved options, at the same OpenMP thread count: then the
// resumed run is bit-identical to one that was never stopped. Anything else
// is refused (InputError, exit 2) with a message that says what differs.
// The output.checkpoint_* options may differ: they only say when
// checkpoints are written, never change a result.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/checkpoint.hpp"
#include "core/sampling.hpp"
#include "core/simulation.hpp"
#include "scene.hpp"

namespace mps2d {

class RunWriter;

/// What the run loop carries from step to step besides the Simulation.
struct RunLoopState {
  double next_snapshot = 0.0;      ///< next snapshot time (accumulated: stored exactly)
  long cg_iterations = 0;          ///< summed over the run
  double wall_seconds = 0.0;       ///< spent in earlier segments of the run
  std::uint64_t series_rows = 0;   ///< rows in the output when the checkpoint was taken
  std::uint64_t snapshots = 0;     ///< snapshots in the output when the checkpoint was taken
  std::string resume_log;          ///< one line per resume, the HDF5 attribute `resumed`
};

/// "mps2d VERSION (COMPILER)": the build a checkpoint must come from.
std::string programBuild();

/// OUTDIR/STEM.checkpoint.
std::filesystem::path checkpointPath(const std::filesystem::path& outdir, const std::string& stem);

/// The one *.checkpoint file in a directory (or the file itself, if `where`
/// is a file). Throws InputError if there is none or more than one.
std::filesystem::path findCheckpoint(const std::filesystem::path& where);

/// The scene a checkpoint was written for, for `mps2d run --resume OUTDIR`
/// without a scene file: its text, the path it was read from and the
/// --set overrides of the original command line.
struct StoredScene {
  std::string path, text;
  std::vector<std::string> overrides;
};
StoredScene readStoredScene(const std::filesystem::path& checkpoint);

/// --set overrides with one entry per key: a key given again replaces the
/// earlier value (on the command line, and a resume's --set over the
/// overrides stored in the checkpoint), in the place of its first mention.
/// Entries without '=' are kept for the scene's parser to refuse.
std::vector<std::string> lastOverrideWins(const std::vector<std::string>& sets);

/// The scene of `mps2d run [SCENE] --resume WHERE [-o OUTDIR] [--set ...]`:
/// SCENE read with `sets` if given, else the scene stored in the checkpoint
/// with its original overrides followed by `sets` (which then become the
/// run's overrides). WHERE is the output directory or its checkpoint file;
/// `outdir` is set to it (an -o naming another directory is refused).
/// Throws InputError.
SceneDescription resumeScene(const std::string& scene_file, const std::filesystem::path& where,
                             std::vector<std::string>& sets, std::string& outdir);

class RunCheckpointer {
 public:
  /// `overrides`: the run's --set strings (stored so that a resume can
  /// rebuild the scene without the file).
  RunCheckpointer(const SceneDescription& d, const std::filesystem::path& outdir, std::vector<std::string> overrides);

  const std::filesystem::path& path() const { return path_; }

  /// Reads this run's checkpoint and checks that it belongs to this build,
  /// scene, options and thread count. Throws InputError (exit 2) naming the
  /// file and what differs, or why the file cannot be used.
  Checkpoint load() const;
  /// Restores the Simulation (built from the same scene) and the datums of
  /// the gauges with a zeroing time, and returns the loop state, with this
  /// resume appended to resume_log.
  RunLoopState restore(const Checkpoint& c, Simulation& sim, std::vector<WaveGauge>& gauges,
                       const std::string& command_line);

  /// True when an interval (simulated or wall-clock) has passed since the
  /// last checkpoint; never changes the steps, only when a checkpoint is taken.
  bool due(double sim_time, double wall_now) const;
  /// Flushes `out`, records its row and snapshot counts in `s` and writes
  /// the checkpoint atomically. s.wall_seconds is the time of the earlier
  /// segments; the checkpoint adds this segment's. Each gauge with a zeroing
  /// time (gauge.NAME.zero_at) writes "run.gauge.NAME.datum" [m] and
  /// "run.gauge.NAME.zeroed" (1: the datum has been measured, 0: it is
  /// still the level of t = 0): a datum measured before the checkpoint
  /// cannot be measured again after a resume.
  void write(const Simulation& sim, const std::vector<WaveGauge>& gauges, RunWriter& out, RunLoopState& s,
             double wall_now);
  /// Removes the checkpoint (the run completed; nothing is left to resume).
  void remove() const;

 private:
  std::filesystem::path path_;
  std::string scene_path_, scene_text_, options_;
  std::vector<std::string> overrides_;
  double interval_, wall_interval_;
  double next_sim_ = 0.0, next_wall_ = 0.0, wall_start_ = 0.0;
};

}  // namespace mps2d
