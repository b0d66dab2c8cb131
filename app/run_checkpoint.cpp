#include "run_checkpoint.hpp"

#include <omp.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <system_error>

#include "config/options.hpp"
#include "output/output.hpp"
#include "mps2d/version.hpp"

namespace mps2d {

namespace fs = std::filesystem;

namespace {

// Options that only schedule checkpoints, or only silence a plausibility
// warning ([checks], app/scene_rules.hpp): they change nothing computed, so
// they may change between segments (and a checkpoint written before [checks]
// existed still resumes).
bool schedulesCheckpoints(const std::string& key) {
  return key.rfind("output.checkpoint_", 0) == 0 || key.rfind("checks.", 0) == 0;
}

std::map<std::string, std::string> optionMap(const std::string& text) {
  std::map<std::string, std::string> m;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find(" = ");
    const std::string k = eq == std::string::npos ? line : line.substr(0, eq);
    if (k.empty() || schedulesCheckpoints(k)) continue;
    m[k] = eq == std::string::npos ? std::string() : line.substr(eq + 3);
  }
  return m;
}

std::string optionsText(const SceneDescription& d) {
  std::string out;
  for (const auto& [k, v] : optionMap(d.resolvedOptions())) out += k + " = " + v + "\n";
  return out;
}

std::string joinLines(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  std::string line;
  while (std::getline(in, line)) v.push_back(line);
  return v;
}

/// "line N: 'a' here, 'b' in the checkpoint".
std::string firstDifference(const std::string& now, const std::string& then) {
  const auto a = splitLines(now), b = splitLines(then);
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string x = i < a.size() ? a[i] : "<end of file>", y = i < b.size() ? b[i] : "<end of file>";
    if (x != y) return "line " + std::to_string(i + 1) + ": '" + x + "' now, '" + y + "' in the checkpoint";
  }
  return "line endings";
}

std::string optionDifferences(const std::string& now, const std::string& then) {
  const auto a = optionMap(now), b = optionMap(then);
  std::ostringstream s;
  int shown = 0;
  auto add = [&](const std::string& k, const std::string& x, const std::string& y) {
    if (shown++ < 5) s << (shown > 1 ? "; " : "") << k << " = " << x << " now, " << y << " in the checkpoint";
  };
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    if (it == b.end()) add(k, v, "<not set>");
    else if (it->second != v) add(k, v, it->second);
  }
  for (const auto& [k, v] : b)
    if (!a.count(k)) add(k, "<not set>", v);
  if (shown > 5) s << "; and " << (shown - 5) << " more";
  return s.str();
}

}  // namespace

std::string programBuild() {
  std::string s = std::string("mps2d ") + kVersion;
#ifdef __VERSION__
  s += std::string(" (") +
#if defined(__clang__)
       "clang "
#elif defined(__GNUC__)
       "gcc "
#endif
       + __VERSION__ + ")";
#endif
  return s;
}

fs::path checkpointPath(const fs::path& outdir, const std::string& stem) {
  return (outdir.empty() ? fs::path(".") : outdir) / (stem + ".checkpoint");
}

fs::path findCheckpoint(const fs::path& where) {
  std::error_code ec;
  if (fs::is_regular_file(where, ec)) return where;
  if (!fs::is_directory(where, ec))
    throw InputError("--resume " + where.string() + ": no such output directory or checkpoint file");
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(where, ec))
    if (e.path().extension() == ".checkpoint" && e.is_regular_file(ec)) found.push_back(e.path());
  if (found.empty())
    throw InputError("--resume " + where.string() +
                     ": no checkpoint (*.checkpoint) in the directory: the run completed (its checkpoint is removed "
                     "then), or it never wrote one");
  if (found.size() > 1) {
    std::string names;
    for (const auto& f : found) names += " " + f.filename().string();
    throw InputError("--resume " + where.string() + ": several checkpoints (" + names.substr(1) +
                     "): give the scene file too, or the checkpoint file itself");
  }
  return found.front();
}

StoredScene readStoredScene(const fs::path& checkpoint) {
  try {
    const Checkpoint c = Checkpoint::read(checkpoint);
    StoredScene s;
    s.path = c.getString("run.scene_path");
    s.text = c.getString("run.scene_text");
    s.overrides = splitLines(c.getString("run.overrides"));
    return s;
  } catch (const CheckpointError& e) {
    throw InputError(std::string(e.what()) + ": cannot resume from it");
  }
}

std::vector<std::string> lastOverrideWins(const std::vector<std::string>& sets) {
  std::vector<std::string> out;
  std::map<std::string, std::size_t> at;  // key -> index in out
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) {
      out.push_back(s);
      continue;
    }
    auto key = s.substr(0, eq);
    while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
    const auto [it, fresh] = at.emplace(key, out.size());
    if (fresh)
      out.push_back(s);
    else
      out[it->second] = s;
  }
  return out;
}

SceneDescription resumeScene(const std::string& scene_file, const fs::path& where, std::vector<std::string>& sets,
                             std::string& outdir) {
  std::error_code ec;
  const fs::path dir = fs::is_regular_file(where, ec) ? where.parent_path() : where;
  if (!outdir.empty() && fs::weakly_canonical(outdir, ec) != fs::weakly_canonical(dir, ec))
    throw InputError("<command line>: --resume " + where.string() + " and -o " + outdir +
                     " name different directories: a run is resumed in its own output directory");
  outdir = dir.empty() ? std::string(".") : dir.string();
  if (!scene_file.empty()) {
    const SceneDescription d = readScene(scene_file, sets);
    if (fs::is_regular_file(where, ec) && where.filename() != checkpointPath(dir, d.output.stem).filename())
      throw InputError("--resume " + where.string() + ": the scene's checkpoint is " + d.output.stem + ".checkpoint");
    return d;
  }
  const StoredScene st = readStoredScene(findCheckpoint(where));
  std::vector<std::string> all = st.overrides;
  all.insert(all.end(), sets.begin(), sets.end());
  sets = lastOverrideWins(all);
  return parseScene(st.text, st.path, sets);
}

namespace {

/// "run.gauge.NAME.FIELD": the checkpoint field of a gauge's zeroing.
std::string gaugeKey(const WaveGauge& g, const char* field) { return "run.gauge." + g.name() + "." + field; }

}  // namespace

RunCheckpointer::RunCheckpointer(const SceneDescription& d, const fs::path& outdir, std::vector<std::string> overrides)
    : path_(checkpointPath(outdir, d.output.stem)), scene_path_(d.path), scene_text_(d.text),
      options_(optionsText(d)), overrides_(std::move(overrides)), interval_(d.output.checkpoint_interval),
      wall_interval_(d.output.checkpoint_wall_interval) {
  next_sim_ = interval_;
  wall_start_ = omp_get_wtime();
  next_wall_ = wall_start_ + wall_interval_;
}

Checkpoint RunCheckpointer::load() const {
  Checkpoint c;
  try {
    c = Checkpoint::read(path_);
  } catch (const CheckpointError& e) {
    throw InputError(std::string(e.what()) + ": cannot resume from it");
  }
  auto refuse = [&](const std::string& why) {
    throw InputError("checkpoint '" + path_.string() + "': " + why + "; refusing to resume");
  };
  try {
    const std::string build = c.getString("run.program");
    if (build != programBuild())
      refuse("written by " + build + ", this is " + programBuild() +
             ": another build would not continue the run bit for bit (resume with the build that wrote it, or "
             "start the run again)");
    const std::string text = c.getString("run.scene_text");
    if (text != scene_text_)
      refuse("written for another scene (" + c.getString("run.scene_path") + "); the scene text differs at " +
             firstDifference(scene_text_, text));
    const std::string opts = c.getString("run.options");
    if (opts != options_) refuse("written with other options: " + optionDifferences(options_, opts));
    const auto threads = c.getScalar<std::int64_t>("run.threads");
    if (threads != omp_get_max_threads())
      refuse("written by a run on " + std::to_string(threads) + " OpenMP threads, this one has " +
             std::to_string(omp_get_max_threads()) +
             ": results are bit-reproducible only at a fixed thread count (resume with --threads " +
             std::to_string(threads) + ")");
  } catch (const CheckpointError& e) {
    throw InputError(std::string(e.what()) + ": cannot resume from it");
  }
  return c;
}

RunLoopState RunCheckpointer::restore(const Checkpoint& c, Simulation& sim, std::vector<WaveGauge>& gauges,
                                      const std::string& command_line) {
  RunLoopState s;
  try {
    sim.restoreState(c);
    for (auto& g : gauges)
      if (g.zeroes())
        g.restoreZeroing(c.getScalar<double>(gaugeKey(g, "datum")), c.getScalar<std::int8_t>(gaugeKey(g, "zeroed")) != 0);
    s.next_snapshot = c.getScalar<double>("run.next_snapshot");
    s.cg_iterations = static_cast<long>(c.getScalar<std::int64_t>("run.cg_iterations"));
    s.wall_seconds = c.getScalar<double>("run.wall_seconds");
    s.series_rows = c.getScalar<std::uint64_t>("run.series_rows");
    s.snapshots = c.getScalar<std::uint64_t>("run.snapshots");
    s.resume_log = c.getString("run.resume_log");
  } catch (const CheckpointError& e) {
    throw InputError(std::string(e.what()) + ": cannot resume from it");
  }
  char at[64];  // the time as a reader wants it; the step number is the exact record
  std::snprintf(at, sizeof at, "at t = %.9g s (step %ld): ", sim.time(), sim.stepCount());
  s.resume_log += at + command_line + "\n";
  if (interval_ > 0) next_sim_ = interval_ * (std::floor(sim.time() / interval_ * (1 + 1e-12)) + 1.0);
  return s;
}

bool RunCheckpointer::due(double sim_time, double wall_now) const {
  return (interval_ > 0 && sim_time >= next_sim_ * (1 - 1e-12)) || (wall_interval_ > 0 && wall_now >= next_wall_);
}

void RunCheckpointer::write(const Simulation& sim, const std::vector<WaveGauge>& gauges, RunWriter& out,
                            RunLoopState& s, double wall_now) {
  out.flush();  // the output on disk holds at least what the checkpoint says
  s.series_rows = out.seriesRows();
  s.snapshots = out.snapshotCount();
  Checkpoint c;
  c.putString("run.program", programBuild());
  c.putString("run.scene_path", scene_path_);
  c.putString("run.scene_text", scene_text_);
  c.putString("run.options", options_);
  c.putString("run.overrides", joinLines(overrides_));
  c.putScalar<std::int64_t>("run.threads", omp_get_max_threads());
  c.putScalar<double>("run.next_snapshot", s.next_snapshot);
  c.putScalar<std::int64_t>("run.cg_iterations", s.cg_iterations);
  c.putScalar<double>("run.wall_seconds", s.wall_seconds + (wall_now - wall_start_));
  c.putScalar<std::uint64_t>("run.series_rows", s.series_rows);
  c.putScalar<std::uint64_t>("run.snapshots", s.snapshots);
  c.putString("run.resume_log", s.resume_log);
  for (const auto& g : gauges)
    if (g.zeroes()) {
      c.putScalar<double>(gaugeKey(g, "datum"), g.datum());
      c.putScalar<std::int8_t>(gaugeKey(g, "zeroed"), g.zeroed() ? 1 : 0);
    }
  sim.saveState(c);
  c.write(path_);
  while (interval_ > 0 && next_sim_ <= sim.time() * (1 + 1e-12)) next_sim_ += interval_;
  if (wall_interval_ > 0) next_wall_ = wall_now + wall_interval_;
}

void RunCheckpointer::remove() const {
  std::error_code ec;
  fs::remove(path_, ec);
}

}  // namespace mps2d
