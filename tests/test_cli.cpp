// The mps2d command line (app/main.cpp), run as a real process: usage, exit
// codes (0 success, 1 the run failed, 2 bad input), error messages on stderr,
// and the run files (output/output.hpp: STEM.h5 with root attribute `status`,
// STEM.xdmf, STEM_series.csv with a row for t = 0 and one per step when
// series_every = 1).
//
// Each test runs the binary MPS2D_BINARY with std::system in a fresh temporary
// directory (removed afterwards; set MPS2D_TEST_KEEP_OUTPUT=1 to keep it),
// stdout and stderr redirected to files there.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "h5_support.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

std::string dataPath(const std::string& f) { return std::string(MPS2D_SOURCE_DIR) + "/data/" + f; }

using mps2d::testing::has;
std::string readText(const fs::path& p) { return mps2d::testing::readBytes(p); }
std::string quote(const std::string& s) { return mps2d::testing::shellQuote(s); }

struct Result {
  int code = -1;
  std::string out, err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto t = std::chrono::steady_clock::now().time_since_epoch().count();
    dir_ = fs::temp_directory_path() /
           ("mps2d_test_cli_" + std::to_string(::getpid()) + "_" + std::to_string(t) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (std::getenv("MPS2D_TEST_KEEP_OUTPUT")) {
      std::printf("  kept %s\n", dir_.c_str());
      return;
    }
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// Runs `mps2d ARGS` in the temp directory (args are passed through the shell
  /// unquoted, so quote them with quote() where needed).
  Result run(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = "cd " + quote(dir_.string()) + " && " + quote(MPS2D_BINARY) + " " + args + " >" +
                            quote(out.string()) + " 2>" + quote(err.string()) + " </dev/null";
    const int st = std::system(cmd.c_str());
    Result r;
    r.code = (st != -1 && WIFEXITED(st)) ? WEXITSTATUS(st) : -1;
    r.out = readText(out);
    r.err = readText(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }

  fs::path dir_;
};


/// The root attribute `name` of an HDF5 file (variable-length string).
/// Empty on failure.
std::string rootStringAttribute(const fs::path& file, const std::string& name) {
  return mps2d::h5test::stringAttribute(file, "/", name);
}

/// Number of steps from the summary line "completed: N steps to t = ...".
long stepsFromSummary(const std::string& out) {
  std::smatch m;
  const std::regex re("(completed|FAILED): ([0-9]+) steps to t = ([0-9.eE+-]+) s");
  if (!std::regex_search(out, m, re)) return -1;
  return std::stol(m[2].str());
}

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream o(p);
  o << text;
}

}  // namespace

TEST_F(CliTest, HelpExitsZeroAndPrintsUsage) {
  const auto r = run("--help");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "usage")) << r.out;
  EXPECT_TRUE(has(r.out, "mps2d run")) << r.out;
  EXPECT_TRUE(has(r.out, "mps2d options")) << r.out;
}

TEST_F(CliTest, VersionExitsZero) {
  const auto r = run("--version");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "mps2d ")) << r.out;
}

TEST_F(CliTest, NoArgumentsExitsTwoWithUsage) {
  const auto r = run("");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "usage")) << r.err;
}

TEST_F(CliTest, UnknownCommandExitsTwo) {
  const auto r = run("frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "frobnicate")) << r.err;
}

TEST_F(CliTest, OptionsListsEveryKey) {
  const auto r = run("options");
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* k : {"solver.kernel", "solver.cg_max_iterations", "domain.l0", "time.end_time", "output.stem",
                        "tank.NAME.width", "water.NAME.height"})
    EXPECT_TRUE(has(r.out, k)) << k << " not in\n" << r.out;
}

TEST_F(CliTest, BadKeyExitsTwoNamesFileKeyValueAndWritesNothing) {
  const std::string text = readText(dataPath("dambreak_ko1996.ini"));
  ASSERT_FALSE(text.empty());
  // An unknown key in [solver].
  writeFile(dir_ / "bad.ini", text + "\n[solver]\nkernal = linear\n");
  auto r = run("run bad.ini -o outdir -q");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "bad.ini")) << r.err;
  EXPECT_TRUE(has(r.err, "solver.kernal")) << r.err;
  EXPECT_TRUE(has(r.err, "linear")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "outdir"));
  // Without -o the default directory out/bad must not appear either.
  r = run("run bad.ini -q");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));

  // A bad value from --set, and a malformed --set.
  r = run("run " + quote(dataPath("dambreak_ko1996.ini")) + " --set solver.kernel=gauss -o outdir -q");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "solver.kernel")) << r.err;
  EXPECT_TRUE(has(r.err, "gauss")) << r.err;
  r = run("run " + quote(dataPath("dambreak_ko1996.ini")) + " --set foo -o outdir -q");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "<command line>")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "outdir"));
}

TEST_F(CliTest, BadCommandLineExitsTwo) {
  auto r = run("run");  // no scene
  EXPECT_EQ(r.code, 2);
  r = run("run does_not_exist.ini -o outdir -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "does_not_exist.ini")) << r.err;
  r = run("run " + quote(dataPath("dambreak_ko1996.ini")) + " --threads -1 -o outdir -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--threads")) << r.err;
  r = run("run " + quote(dataPath("dambreak_ko1996.ini")) + " --no-such-flag -o outdir");
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "outdir"));
}

// Reference: output.hpp (file names from output.stem = dambreak, CSV header
// = the series column names starting with "time", status attribute) and
// runner.cpp (series_every = 1: one CSV row per step; the run ends exactly at
// end_time). 0.01 s of the coarse dam break is about 10 steps (< 1 s).
TEST_F(CliTest, RunWritesTheRunFiles) {
  const auto r = run("run " + quote(dataPath("dambreak_ko1996.ini")) +
                     " --set time.end_time=0.01 -o results --threads 2 -q");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const fs::path out = dir_ / "results";
  EXPECT_TRUE(fs::is_regular_file(out / "dambreak.h5"));
  EXPECT_TRUE(fs::is_regular_file(out / "dambreak.xdmf"));
  ASSERT_TRUE(fs::is_regular_file(out / "dambreak_series.csv"));
  const long steps = stepsFromSummary(r.out);
  ASSERT_GT(steps, 0) << r.out;
  std::printf("  %ld steps\n", steps);

  std::ifstream csv(out / "dambreak_series.csv");
  std::string header, line, last;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("time", 0), 0u) << header;
  long rows = 0;
  while (std::getline(csv, line))
    if (!line.empty()) {
      ++rows;
      last = line;
    }
  EXPECT_EQ(rows, steps + 1);  // the initial state (t = 0), then one row per step
  // The last row is at end_time (relative 1e-9: CSV digits).
  ASSERT_FALSE(last.empty());
  EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), 0.01, 1e-11);

  EXPECT_EQ(rootStringAttribute(out / "dambreak.h5", "status"), "completed");
  // The XDMF refers to the h5 by its bare name.
  EXPECT_TRUE(has(readText(out / "dambreak.xdmf"), "dambreak.h5"));
}

// A failing run (one CG iteration cannot converge): exit 1, the h5 is kept
// and says why, and stderr names the reason.
TEST_F(CliTest, FailedRunExitsOneAndKeepsTheFile) {
  const auto r = run("run " + quote(dataPath("dambreak_ko1996.ini")) +
                     " --set time.end_time=0.01 --set solver.cg_max_iterations=1 -o failed --threads 2 -q");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  const fs::path h5 = dir_ / "failed" / "dambreak.h5";
  ASSERT_TRUE(fs::is_regular_file(h5));
  const std::string status = rootStringAttribute(h5, "status");
  EXPECT_EQ(status.rfind("failed:", 0), 0u) << status;
  EXPECT_TRUE(has(status, "did not converge")) << status;
  EXPECT_TRUE(has(r.err, "run failed")) << r.err;
  EXPECT_TRUE(has(r.err, "did not converge")) << r.err;
  EXPECT_TRUE(has(r.err, "solver.cg_max_iterations")) << r.err;
  EXPECT_TRUE(has(r.err, "dambreak.h5")) << r.err;
}

// Progress in a batch log: with stderr not a terminal, a run
// prints a whole line at every 5 % of its simulated interval (time, rate,
// ETA), 19 lines for a run from 0 to the end; --quiet prints none.
// Reference: the Progress class in app/runner.cpp.
TEST_F(CliTest, ProgressLinesWhenNotATerminalAndNoneWhenQuiet) {
  const std::string args = "run " + quote(dataPath("dambreak_ko1996.ini")) + " --set time.end_time=0.02 --threads 1";
  const auto r = run(args + " -o loud");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::istringstream lines(r.err);
  std::string line;
  std::vector<std::string> progress;
  while (std::getline(lines, line))
    if (line.rfind("mps2d: ", 0) == 0 && has(line, " %  t = ")) progress.push_back(line);
  ASSERT_EQ(progress.size(), 19u) << r.err;
  EXPECT_TRUE(has(progress.front(), "  5 %")) << progress.front();
  EXPECT_TRUE(has(progress.back(), " 95 %")) << progress.back();
  for (const auto& l : progress) {
    EXPECT_TRUE(has(l, "/ 0.02 s")) << l;
    EXPECT_TRUE(has(l, "particle-steps/s")) << l;
    EXPECT_TRUE(has(l, "ETA")) << l;
  }
  const auto q = run(args + " -o quiet --quiet");
  ASSERT_EQ(q.code, 0) << q.out << q.err;
  EXPECT_FALSE(has(q.err, " %  t = ")) << q.err;
}
