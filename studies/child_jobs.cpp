#include "studies/child_jobs.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

extern char** environ;

#include "config/options.hpp"  // InputError

namespace mps2d::bench {

std::string selfExecutable() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

pid_t spawnChild(std::vector<std::string> args, const std::filesystem::path& log) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log_path = log.string();
  posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args.front().c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + args.front() + ": " + std::strerror(rc));
  return pid;
}

void runChildren(const std::vector<std::vector<std::string>>& args, const std::vector<std::filesystem::path>& logs,
                 int jobs, const std::function<void(std::size_t, pid_t)>& started,
                 const std::function<void(std::size_t, bool)>& done, const std::atomic<bool>* stop) {
  std::map<pid_t, std::size_t> running;
  bool forwarded = false;
  auto stopped = [&] { return stop && stop->load(); };
  // Waits for one child to end. Without `stop` it blocks; with it, it polls
  // every 20 ms so that the flag is seen (std::signal restarts waitpid).
  auto reap = [&] {
    int status = 0;
    pid_t p = 0;
    for (;;) {
      p = waitpid(-1, &status, stop ? WNOHANG : 0);
      if (p < 0 && errno == EINTR) continue;
      if (p < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
      if (p > 0) break;
      if (stopped() && !forwarded) {
        for (const auto& [pid, k] : running) kill(pid, SIGTERM);
        forwarded = true;
      }
      usleep(20000);
    }
    const auto it = running.find(p);
    if (it == running.end()) return;  // not one of ours
    const std::size_t k = it->second;
    running.erase(it);
    done(k, WIFEXITED(status) && WEXITSTATUS(status) == 0);
  };
  std::size_t next = 0;
  while ((next < args.size() && !stopped()) || !running.empty()) {
    if (next < args.size() && int(running.size()) < jobs && !stopped()) {
      pid_t pid = 0;
      try {
        pid = spawnChild(args[next], logs[next]);
      } catch (...) {
        // Leave no child writing into the output after the caller has failed.
        for (const auto& [p, k] : running) kill(p, SIGTERM);
        for (const auto& [p, k] : running) waitpid(p, nullptr, 0);
        throw;
      }
      running[pid] = next;
      started(next, pid);
      ++next;
    } else {
      reap();
    }
  }
}

void writeKeyValues(const std::filesystem::path& p, const KeyValues& kv) {
  std::ofstream f(p);
  for (const auto& [k, v] : kv) {
    std::string s = v;
    std::replace(s.begin(), s.end(), '\n', ' ');
    f << k << "=" << s << "\n";
  }
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

bool readKeyValues(const std::filesystem::path& p, KeyValues& kv) {
  std::ifstream f(p);
  if (!f) return false;
  for (std::string line; std::getline(f, line);) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return true;
}

std::vector<int> parseCaseList(const std::string& list, int count) {
  std::vector<int> v;
  if (list.empty()) {
    for (int k = 0; k < count; ++k) v.push_back(k);
    return v;
  }
  std::stringstream ss(list);
  for (std::string t; std::getline(ss, t, ',');) {
    char* e = nullptr;
    const long k = std::strtol(t.c_str(), &e, 10);
    if (t.empty() || *e != '\0')
      throw InputError("<command line>: --cases '" + list + "': '" + t + "' is not a case index");
    if (k < 0 || k >= count)
      throw InputError("<command line>: --case " + std::to_string(k) + ": no such case (0 .. " +
                       std::to_string(count - 1) + "; see --list)");
    v.push_back(int(k));
  }
  return v;
}

double kvNumber(const KeyValues& kv, const std::string& key) {
  const auto it = kv.find(key);
  return it == kv.end() || it->second.empty() ? std::numeric_limits<double>::quiet_NaN()
                                              : std::strtod(it->second.c_str(), nullptr);
}

std::string kvText(const KeyValues& kv, const std::string& key) {
  const auto it = kv.find(key);
  return it == kv.end() ? std::string() : it->second;
}

}  // namespace mps2d::bench
