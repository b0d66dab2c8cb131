#pragma once
// Runs work N at a time as child processes of the same program (flume_sweep
// --jobs, compare_bodies --jobs). Each child is this executable started again
// with its own arguments, its standard output and error going to a log file;
// separate processes keep HDF5 (not thread-safe in Debian's build) and each
// run's OpenMP team apart, and a small scene runs faster on one thread than
// on two (docs/benchmarks.md), so two at a time use both cores.
#include <sys/types.h>

#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mps2d::bench {

/// This program's own executable (/proc/self/exe).
std::string selfExecutable();

/// Starts args[0] with args, its standard output and error to `log` (made or
/// truncated). Throws std::runtime_error if it cannot be started.
pid_t spawnChild(std::vector<std::string> args, const std::filesystem::path& log);

/// Runs one child per entry of `args` (each the full argument list, argv[0]
/// first), at most `jobs` at a time, each writing to `logs[k]` (made or
/// truncated). `started(k, pid)` is called as child k starts and `done(k, ok)`
/// as it ends (ok: it exited 0). With `stop` (set by the caller's SIGINT or
/// SIGTERM handler), once it is set no child is started and the running ones
/// get SIGTERM, so that each can end its run cleanly; this returns when they
/// have ended. Throws std::runtime_error if a child cannot be started.
void runChildren(const std::vector<std::vector<std::string>>& args, const std::vector<std::filesystem::path>& logs,
                 int jobs, const std::function<void(std::size_t, pid_t)>& started,
                 const std::function<void(std::size_t, bool)>& done, const std::atomic<bool>* stop = nullptr);

/// The case indices of `--cases LIST` (comma-separated) among `count` cases;
/// all of them, in order, when LIST is empty. Throws InputError naming
/// --cases and the bad entry, or --case K when K is not below `count`.
std::vector<int> parseCaseList(const std::string& list, int count);

/// The files a parent and its children pass results in: one key=value a line,
/// a value's newlines written as spaces.
using KeyValues = std::map<std::string, std::string>;
/// A value of `kv` as a number (NaN when absent or empty) and as text (empty
/// when absent).
double kvNumber(const KeyValues& kv, const std::string& key);
std::string kvText(const KeyValues& kv, const std::string& key);
/// Writes `kv` to `p` (made or truncated). Throws std::runtime_error if it
/// cannot be written.
void writeKeyValues(const std::filesystem::path& p, const KeyValues& kv);
/// Adds the pairs of `p` to `kv`; false if `p` cannot be read. A line
/// without '=' (one cut short) is skipped.
bool readKeyValues(const std::filesystem::path& p, KeyValues& kv);

}  // namespace mps2d::bench
