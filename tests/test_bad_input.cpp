// Bad input: every kind of input that cannot make a meaningful run
// is refused with exit code 2 and a message that names it (file, key and
// value, or section and numbers), before any work; nothing is left behind.
//
// The table kCases runs the real binary (MPS2D_BINARY) once per case in a
// fresh temporary folder holding only the case's scene, and checks the exit
// code, the message (stderr, or stdout for --help) and that the folder's
// contents are unchanged afterwards (no output folder, no stray file) and
// that an -o target outside it was not made. References: the contracts in
// app/scene.hpp (readScene, checkGeometry), config/options.hpp (requireFinite,
// getWholeSpacings) and app/main.cpp (threads, output folder, help).
//
// MPS2D_BAD_INPUT_TABLE=FILE writes the markdown table (input, exit code,
// message) of every case as the binary answered it.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/scene.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace mps2d;

namespace {

std::string dataPath(const std::string& f) { return std::string(MPS2D_SOURCE_DIR) + "/data/" + f; }

using mps2d::testing::has;
std::string readText(const fs::path& p) { return mps2d::testing::readBytes(p); }
std::string quote(const std::string& s) { return mps2d::testing::shellQuote(s); }

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; !from.empty() && (at = s.find(from, at)) != std::string::npos; at += to.size())
    s.replace(at, from.size(), to);
  return s;
}

/// A fresh temporary folder, removed at the end.
struct TempDir {
  fs::path path;
  TempDir() {
    static std::atomic<int> counter{0};
    const auto t = std::chrono::steady_clock::now().time_since_epoch().count();
    path = fs::temp_directory_path() / ("mps2d_test_bad_input_" + std::to_string(::getpid()) + "_" +
                                        std::to_string(t) + "_" + std::to_string(counter++));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path / "ro", fs::perms::owner_all, ec);
    fs::remove_all(path, ec);
  }
};

/// Every entry under `dir` (recursively), for "nothing was left behind".
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec))
    out.insert(fs::relative(it->path(), dir).string());
  return out;
}

struct Result {
  int code = -1;
  std::string out, err;
};

/// Runs `PREFIX mps2d ARGS` in `dir`, stdout and stderr to files outside it.
Result runIn(const fs::path& dir, const std::string& prefix, const std::string& args) {
  const fs::path out = dir.string() + ".stdout", err = dir.string() + ".stderr";
  const std::string cmd = "cd " + quote(dir.string()) + " && " + prefix + " " + quote(MPS2D_BINARY) + " " + args +
                          " >" + quote(out.string()) + " 2>" + quote(err.string()) + " </dev/null";
  const int st = std::system(cmd.c_str());
  Result r;
  r.code = (st != -1 && WIFEXITED(st)) ? WEXITSTATUS(st) : -1;
  r.out = readText(out);
  r.err = readText(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

// ---- The scenes the cases start from

const std::string kStill = readText(dataPath("still_water.ini"));  // tank 0.7 x 0.5, water 0.7 x 0.3, l0 0.01
const std::string kTank = readText(dataPath("oscillating_tank.ini"));  // + barge 0.3 x 0.1 at (0.35, 0.30)
// Tank [-0.4, 12] x [0, 1.4], paddle [-0.16, 0] (S = 0.117 m), water 12 x 0.82, absorber [9.5, 12].
const std::string kFlume = readText(dataPath("flume.ini"));

const char* kBlockA = "\n[block.a]\nx = 0.1\ny = 0\nwidth = 0.1\nheight = 0.1\n";
const char* kBodyB2 = "\n[body.b2]\nmodel = passive_solid\nx = 0.4\ny = 0.3\nwidth = 0.1\nheight = 0.1\ndensity = 500\n";

/// Runs as an unprivileged user when the tests run as root (who may write
/// anywhere), so that permission cases test permissions.
std::string unprivileged() { return ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups" : ""; }

struct Case {
  const char* cls;
  const char* what;
  std::string scene;   ///< written to scene.ini in the folder (empty: none)
  std::string args;    ///< after "mps2d"; {data} is the data folder
  int code;
  std::vector<std::string> message;  ///< substrings of stderr (stdout when code is 0)
  std::string prefix = "";           ///< before the binary (environment, setpriv)
  std::string setup = "";            ///< shell run in the folder first (the folder listing is taken after it)
  std::string outside = "";          ///< an -o target outside the folder that must not appear
};

const std::string R = "run scene.ini -q -o out ";  // the usual command
std::string set(const std::string& kv) { return "--set " + quote(kv) + " "; }

std::vector<Case> cases() {
  const std::string eom = set("body.barge.model=equation_of_motion");
  return {
      // -- Geometry that makes no sense
      {"geometry", "water past the right wall", kStill, R + set("water.body.x=0.1"), 2,
       {"scene.ini", "[water.body]", "not inside [tank.main]", "past the right wall at x = 0.7 m"}},
      {"geometry", "water wider than the tank", kStill, R + set("water.body.width=0.8"), 2,
       {"[water.body]", "x = 0.8 m, past the right wall"}},
      {"geometry", "water past the left wall", kStill, R + set("water.body.x=-0.05"), 2,
       {"[water.body]", "past the left wall at x = 0 m"}},
      {"geometry", "water below the floor", kStill, R + set("water.body.y=-0.05"), 2,
       {"[water.body]", "y = -0.05 m, below the floor at y = 0 m"}},
      {"geometry", "water entirely outside the tank", kStill, R + set("water.body.x=2"), 2,
       {"[water.body] (x 2 .. 2.7 m", "not inside [tank.main]"}},
      {"geometry", "water higher than the open tank's walls", kStill, R + set("water.body.height=0.6"), 2,
       {"[water.body]", "above the top of the walls at y = 0.5 m"}},
      {"geometry", "water higher than a closed tank's lid", kStill,
       R + set("tank.main.open_top=false") + set("water.body.height=0.6"), 2, {"[water.body]", "above the lid"}},
      {"geometry", "body below the floor", kTank, R + set("body.barge.y=0.02"), 2,
       {"[body.barge]", "below the floor at y = 0 m"}},
      {"geometry", "body into the right wall", kTank, R + set("body.barge.x=0.6"), 2,
       {"[body.barge]", "past the right wall at x = 0.7 m"}},
      {"geometry", "turned body into the left wall", kTank, R + set("body.barge.x=0.12") + set("body.barge.angle=30"),
       2, {"[body.barge]", "turned 30 deg", "past the left wall"}},
      {"geometry", "body above the walls", kTank, R + set("body.barge.y=0.96"), 2,
       {"[body.barge]", "above the top of the walls at y = 1 m"}},
      {"geometry", "bodies overlapping", kTank + kBodyB2, R, 2, {"[body.b2]", "overlaps [body.barge]"}},
      {"range", "two sections making one series column", replaceAll(kTank, "[body.barge]", "[body.gauge]") + "\n[gauge.x]\nx = 0.1\n",
       R, 2, {"[body.gauge] and [gauge.x] both make the series column 'gauge_x'"}},
      {"geometry", "body overlapping a block", kTank + "\n[block.a]\nx = 0.3\ny = 0.2\nwidth = 0.1\nheight = 0.1\n", R,
       2, {"[body.barge]", "overlaps [block.a]"}},
      {"geometry", "block in the left wall", kStill + "\n[block.a]\nx = -0.02\ny = 0\nwidth = 0.1\nheight = 0.1\n", R, 2,
       {"[block.a] (x -0.02 .. 0.08 m", "overlaps the left wall of [tank.main] (x -0.04 .. 0 m"}},
      {"geometry", "block through the floor", kStill + "\n[block.a]\nx = 0.2\ny = -0.02\nwidth = 0.1\nheight = 0.1\n", R,
       2, {"[block.a]", "overlaps the floor of [tank.main]"}},
      {"geometry", "blocks overlapping", kStill + kBlockA + "\n[block.b]\nx = 0.15\ny = 0\nwidth = 0.1\nheight = 0.1\n",
       R, 2, {"[block.b]", "overlaps [block.a]"}},
      {"geometry", "tanks overlapping",
       kStill + "\n[tank.second]\nx = 0.72\ny = 0\nwidth = 0.5\nheight = 0.5\n", R, 2,
       {"wall of [tank.second]", "overlaps the right wall of [tank.main]"}},
      {"geometry", "water inside a block", kStill + "\n[block.a]\nx = 0\ny = 0\nwidth = 0.7\nheight = 0.4\n", R, 2,
       {"[water.body]", "lies entirely inside [block.a]", "no water particle"}},
      {"geometry", "water inside a body", kTank + "\n[water.small]\nx = 0.3\ny = 0.27\nwidth = 0.05\nheight = 0.05\n", R,
       2, {"[water.small]", "lies entirely inside [body.barge]"}},
      {"geometry", "water covered by two blocks",
       kStill + "\n[block.a]\nx = 0\ny = 0\nwidth = 0.35\nheight = 0.4\n[block.b]\nx = 0.35\ny = 0\nwidth = 0.35\nheight = 0.4\n",
       R, 2, {"entirely covered by solids"}},
      {"geometry", "l0 as large as the tank (one particle)", kStill,
       R + set("domain.l0=0.1") + set("tank.main.width=0.1") + set("water.body.width=0.1") +
           set("water.body.height=0.1"),
       2, {"tank.main.width", "'0.1'", "at least 2 particle spacings"}},
      {"geometry", "l0 larger than the tank", kStill, R + set("domain.l0=1"), 2,
       {"tank.main.width", "'0.7'", "shorter than one particle spacing"}},
      {"geometry", "water one particle high", kStill, R + set("water.body.height=0.01"), 2,
       {"water.body.height", "at least 2 particle spacings"}},
      {"geometry", "water thinner than l0 (no particle)", kStill, R + set("water.body.width=0.004"), 2,
       {"water.body.width", "'0.004'", "shorter than one particle spacing"}},
      {"geometry", "body thinner than l0", kTank, R + set("body.barge.height=0.005"), 2,
       {"body.barge.height", "shorter than one particle spacing"}},
      {"geometry", "size not a whole number of l0", kStill, R + set("water.body.width=0.705"), 2,
       {"water.body.width", "'0.705'", "not a whole number of particle spacings"}},
      {"geometry", "coordinates 1e12 m (particles collapse)", kStill,
       R + set("tank.main.x=1e12") + set("water.body.x=1e12"), 2,
       {"tank.main.x", "1e+12", "more than 1e9 particle spacings", "double precision"}},
      {"geometry", "water at y = 1e8 m", kStill, R + set("water.body.y=1e8"), 2, {"water.body.y", "1e9 particle spacings"}},
      {"geometry", "body at x = -1e8 m", kTank, R + set("body.barge.x=-1e8"), 2, {"body.barge.x", "1e9 particle spacings"}},
      {"geometry", "tank amplitude 1e9 m", kStill,
       R + set("tank.main.motion=sinusoidal") + set("tank.main.amplitude=1e9"), 2,
       {"tank.main.amplitude", "1e9 particle spacings"}},
      {"geometry", "no water section", "[domain]\nl0 = 0.01\n[time]\nend_time = 0.1\n[tank.main]\nwidth = 0.2\nheight = 0.2\n",
       R, 2, {"no [water.NAME] section"}},

      // -- Non-finite numbers, in the file and on the command line, in any double key
      {"non-finite", "gravity nan (--set)", kStill, R + set("domain.gravity_y=nan"), 2,
       {"<command line>", "domain.gravity_y", "'nan'", "must be a finite number"}},
      {"non-finite", "gravity inf (in the file)", replaceAll(kStill, "[domain]\n", "[domain]\ngravity_x = inf\n"), R, 2,
       {"scene.ini", "domain.gravity_x", "'inf'", "must be a finite number"}},
      {"non-finite", "gravity -inf", kStill, R + set("domain.gravity_y=-inf"), 2, {"domain.gravity_y", "'-inf'"}},
      {"non-finite", "gravity NaN (capitals)", kStill, R + set("domain.gravity_y=NaN"), 2, {"domain.gravity_y", "finite"}},
      {"non-finite", "gravity 1e400", kStill, R + set("domain.gravity_y=1e400"), 2,
       {"domain.gravity_y", "'1e400'", "outside the range of a double"}},
      {"non-finite", "l0 nan", kStill, R + set("domain.l0=nan"), 2, {"domain.l0", "finite"}},
      {"non-finite", "water position nan", kStill, R + set("water.body.x=nan"), 2, {"water.body.x", "'nan'", "finite"}},
      {"non-finite", "water height inf", kStill, R + set("water.body.height=inf"), 2, {"water.body.height", "finite"}},
      {"non-finite", "tank position inf", kStill, R + set("tank.main.x=inf"), 2, {"tank.main.x", "finite"}},
      {"non-finite", "tank amplitude nan", kTank, R + set("tank.main.amplitude=nan"), 2, {"tank.main.amplitude", "finite"}},
      {"non-finite", "tank period inf", kTank, R + set("tank.main.period=inf"), 2, {"tank.main.period", "finite"}},
      {"non-finite", "body angle nan", kTank, R + set("body.barge.angle=nan"), 2, {"body.barge.angle", "finite"}},
      {"non-finite", "body density inf", kTank, R + set("body.barge.density=inf"), 2, {"body.barge.density", "finite"}},
      {"non-finite", "body velocity -inf", kTank, R + set("body.barge.vx=-inf"), 2, {"body.barge.vx", "finite"}},
      {"non-finite", "hinge nan", kTank, R + set("body.barge.hinge_x=nan") + set("body.barge.hinge_y=0.3"), 2,
       {"body.barge.hinge_x", "finite"}},
      {"non-finite", "integrator rtol nan", kTank, R + eom + set("body.barge.integrator.rtol=nan"), 2,
       {"body.barge.integrator.rtol", "finite"}},
      {"non-finite", "viscosity nan", kStill, R + set("fluid.viscosity=nan"), 2, {"fluid.viscosity", "finite"}},
      {"non-finite", "dt inf", kStill, R + set("time.dt=inf"), 2, {"time.dt", "finite"}},
      {"non-finite", "beta nan", kStill, R + set("solver.beta=nan"), 2, {"solver.beta", "finite"}},
      {"non-finite", "snapshot interval 1e999", kStill, R + set("output.snapshot_interval=1e999"), 2,
       {"output.snapshot_interval", "outside the range of a double"}},
      {"non-finite", "integer key written 1e3", kStill, R + set("solver.cg_max_iterations=1e3"), 2,
       {"solver.cg_max_iterations", "'1e3'", "integer written in digits"}},
      {"non-finite", "spring stiffness nan", kTank, R + set("body.barge.springs=0 0 0 0 nan 1"), 2,
       {"body.barge.springs", "six numbers"}},

      // -- Values outside a key's range
      {"range", "negative l0", kStill, R + set("domain.l0=-0.01"), 2, {"domain.l0", "'-0.01'", "must lie in"}},
      {"range", "dt = 0", kStill, R + set("time.dt=0"), 2, {"time.dt", "'0'", "must lie in"}},
      {"range", "end_time = 0", kStill, R + set("time.end_time=0"), 2, {"time.end_time", "must lie in"}},
      {"range", "end_time < 0", kStill, R + set("time.end_time=-1"), 2, {"time.end_time", "'-1'"}},
      {"range", "density 0", kStill, R + set("fluid.density=0"), 2, {"fluid.density", "must lie in"}},
      {"range", "body density -500", kTank, R + set("body.barge.density=-500"), 2, {"body.barge.density", "positive"}},
      {"range", "courant 0", kStill, R + set("time.courant=0"), 2, {"time.courant", "must lie in"}},
      {"range", "negative viscosity", kStill, R + set("fluid.viscosity=-1e-6"), 2, {"fluid.viscosity", "must lie in"}},
      {"range", "snapshot_interval < 0", kStill, R + set("output.snapshot_interval=-0.1"), 2,
       {"output.snapshot_interval", "must lie in"}},
      {"range", "series_every 0", kStill, R + set("output.series_every=0"), 2, {"output.series_every", "must lie in"}},
      {"range", "beta 0", kStill, R + set("solver.beta=0"), 2, {"solver.beta", "must lie in"}},
      {"range", "beta 1.5", kStill, R + set("solver.beta=1.5"), 2, {"solver.beta", "must lie in"}},
      {"range", "dt_min above dt (adaptive)", kStill, R + set("time.adaptive=true") + set("time.dt_min=0.01"), 2,
       {"time.dt_min", "must be below time.dt"}},
      {"range", "wall_layers 0", kStill, R + set("tank.main.wall_layers=0"), 2, {"tank.main.wall_layers", "must lie in"}},
      {"range", "unknown kernel", kStill, R + set("solver.kernel=gauss"), 2, {"solver.kernel", "gauss", "valid names"}},
      {"range", "unknown reference lattice", kStill, R + set("solver.reference_lattice=hex"), 2,
       {"solver.reference_lattice", "hex", "valid names"}},
      {"range", "unknown free-surface pressure", kStill, R + set("solver.free_surface_pressure=solve"), 2,
       {"solver.free_surface_pressure", "solve", "dirichlet"}},
      {"range", "unknown body model", kTank, R + set("body.barge.model=magic"), 2, {"body.barge.model", "magic"}},
      {"range", "unknown key", kStill + "\n[solver]\nkernal = linear\n", R, 2, {"scene.ini", "solver.kernal", "linear"}},
      {"range", "missing required key", replaceAll(kStill, "l0 = 0.01", ""), R, 2, {"domain.l0"}},
      {"range", "boolean 'maybe'", kStill, R + set("time.adaptive=maybe"), 2, {"time.adaptive", "maybe"}},
      {"range", "stem with a slash", kStill, R + set("output.stem=a/b"), 2, {"output.stem", "plain file name"}},

      // -- Resources
      {"resources", "l0 = 1e-5 m in a 0.7 m tank", kStill, R + set("domain.l0=1e-5"), 2,
       {"about 2.1e+09 particles", "[water.body] 2.1e+09", "GB of memory", "domain.max_particles = 5000000"}},
      {"resources", "a tank 100 km wide", kStill, R + set("tank.main.width=1e5"), 2,
       {"about 4e+07 particles", "[tank.main] 4e+07", "domain.max_particles"}},
      {"resources", "domain.max_particles below the scene's", kStill, R + set("domain.max_particles=1000"), 2,
       {"about 2.81e+03 particles", "domain.max_particles = 1000"}},
      {"resources", "more than the machine's memory", kStill,
       R + set("domain.l0=1e-5") + set("domain.max_particles=2147483647"), 2, {"7.35e+03 GB of memory", "this machine has"}},
      {"resources", "domain.max_particles 0", kStill, R + set("domain.max_particles=0"), 2,
       {"domain.max_particles", "must lie in"}},
      {"resources", "--threads 0", kStill, R + "--threads 0", 2, {"--threads = 0", "must lie in [1, "}},
      {"resources", "--threads -1", kStill, R + "--threads -1", 2, {"--threads = -1"}},
      {"resources", "--threads 50000", kStill, R + "--threads 50000", 2, {"--threads = 50000", "must lie in"}},
      {"resources", "--threads 100000", kStill, R + "--threads 100000", 2, {"--threads = 100000", "must lie in"}},
      {"resources", "--threads abc", kStill, R + "--threads abc", 2, {"abc"}},
      {"resources", "OMP_NUM_THREADS=100000", kStill, R, 2, {"OMP_NUM_THREADS = 100000"}, "OMP_NUM_THREADS=100000"},
      {"resources", "OMP_NUM_THREADS=abc", kStill, R, 2, {"OMP_NUM_THREADS = 'abc'", "not a thread count", "--threads N"},
       "OMP_NUM_THREADS=abc"},
      {"resources", "OMP_NUM_THREADS=0", kStill, R, 2, {"OMP_NUM_THREADS = '0'", "not a thread count"},
       "OMP_NUM_THREADS=0"},
      {"resources", "OMP_NUM_THREADS=-3", kStill, R, 2, {"OMP_NUM_THREADS = '-3'"}, "OMP_NUM_THREADS=-3"},
      {"resources", "OMP_NUM_THREADS=2,x", kStill, R, 2, {"OMP_NUM_THREADS = '2,x'"}, "OMP_NUM_THREADS=2,x"},

      // -- Files
      {"files", "a directory as the scene", "", "run . -q -o out", 2, {"is a directory, not a scene file"}},
      {"files", "a missing scene", "", "run missing.ini -q -o out", 2, {"missing.ini", "no such scene file"}},
      {"files", "a device as the scene", "", "run /dev/zero -q -o out", 2, {"/dev/zero", "not a regular file"}},
      {"files", "a scene that cannot be read (EIO)", "", "run /proc/self/mem -q -o out", 2, {"cannot read the scene file"}},
      {"files", "a scene without read permission", kStill, R, 2, {"scene.ini", "cannot open the scene file"},
       unprivileged(), "chmod 000 scene.ini"},
      {"files", "a UTF-8 byte-order mark", "\xEF\xBB\xBF" + kStill, R, 2, {"scene.ini", "byte-order mark"}},
      {"files", "a NUL byte", kStill + std::string("\nx = 1\0\n", 8), R, 2, {"scene.ini", "NUL byte at line", "text file"}},
      {"files", "an empty scene", "\n\n", R, 2, {"scene.ini", "empty"}},
      {"files", "-o under a regular file", kStill, "run scene.ini -q -o scene.ini/sub", 2,
       {"scene.ini is a file, not a folder"}},
      {"files", "-o is a regular file", kStill, "run scene.ini -q -o scene.ini", 2, {"exists and is not a folder"}},
      {"files", "-o /proc/foo", kStill, "run scene.ini -q -o /proc/mps2d_test_out", 2, {"cannot make a folder in /proc"},
       "", "", "/proc/mps2d_test_out"},
      {"files", "-o /sys/foo", kStill, "run scene.ini -q -o /sys/mps2d_test_out", 2, {"cannot make a folder in /sys"}, "",
       "", "/sys/mps2d_test_out"},
      {"files", "-o in a read-only folder", kStill, "run scene.ini -q -o ro/out", 2, {"cannot make a folder in", "ro"},
       unprivileged(), "mkdir ro && chmod 555 ro"},
      {"files", "-o a read-only folder", kStill, "run scene.ini -q -o ro", 2, {"cannot write files in", "ro"},
       unprivileged(), "mkdir ro && chmod 555 ro"},
      {"files", "-o where STEM.h5 is a folder", kStill, "run scene.ini -q -o o2", 2,
       {"still_water.h5 exists and is not a regular file"}, "", "mkdir -p o2/still_water.h5"},
      {"files", "-o ''", kStill, "run scene.ini -q -o ''", 2, {"-o ''", "must be named"}},
      {"files", "-o a dangling symbolic link", kStill, "run scene.ini -q -o link", 2,
       {"-o link", "is a symbolic link to nowhere", "which does not exist"}, "", "ln -s nowhere link"},
      {"files", "-o through a dangling symbolic link", kStill, "run scene.ini -q -o link/sub", 2,
       {"link is a symbolic link to nowhere", "does not exist"}, "", "ln -s nowhere link"},
      {"files", "an output folder name of 300 characters", kStill, "run scene.ini -q -o " + std::string(300, 'd'), 2,
       {"characters, past the file system's limit of 255"}},
      {"files", "an output path of 5025 characters", kStill,
       "run scene.ini -q -o " + [] {
         std::string p;  // past PATH_MAX whatever the temporary folder's own path
         for (int i = 0; i < 25; ++i) p += std::string(200, 'd') + "/";
         return p;
       }(),
       2, {"the path of the run's files would be", "past the system's limit of 4095"}},
      {"files", "output.stem = .", kStill, R + set("output.stem=."), 2, {"output.stem = '.'", "not a usable file name"}},
      {"files", "output.stem = ..", kStill, R + set("output.stem=.."), 2, {"output.stem = '..'"}},
      {"files", "output.stem of 250 characters", kStill, R + set("output.stem=" + std::string(250, 's')), 2,
       {"output.stem: 250 characters, too long", "at most 243"}},
      {"files", "--overwrite with --resume", kStill, "run scene.ini -q --resume out --overwrite", 2,
       {"--overwrite and --resume contradict each other"}},
      {"files", "--set with a newline", kStill, R + "--set \"$(printf 'domain.l0=0.01\\n[x]')\"", 2,
       {"must be a single line"}},
      {"files", "--set without '='", kStill, R + "--set foo", 2, {"<command line>", "expected section.key=value"}},

      // -- The command line
      {"cli", "run --help", "", "run --help", 0, {"usage: mps2d run", "--threads", "--set"}},
      {"cli", "run -h", "", "run -h", 0, {"usage: mps2d run"}},
      {"cli", "run SCENE --help (help wins)", kStill, "run scene.ini --help", 0, {"usage: mps2d run"}},
      {"cli", "options --help", "", "options --help", 0, {"usage: mps2d options"}},
      {"cli", "options with an argument", "", "options extra", 2, {"unexpected argument 'extra'"}},
      {"cli", "unknown command", "", "frobnicate", 2, {"unknown command 'frobnicate'", "usage"}},
      {"cli", "no command", "", "", 2, {"usage"}},
      {"cli", "run without a scene", "", "run -q", 2, {"scene", "usage: mps2d run"}},
      {"cli", "run with an unknown flag", kStill, R + "--no-such-flag", 2, {"no-such-flag"}},
      {"cli", "run with two scenes", kStill, "run scene.ini scene.ini -q -o out", 2, {"too many positional"}},

      // -- Physically impossible scenes (app/scene_rules.cpp; the cases just
      // inside each rule are in tests/test_scene_rules.cpp)
      {"impossible", "paddle stroke into the wall behind it", kFlume, R + set("tank.main.x=-0.2"), 2,
       {"scene.ini", "wavemaker.paddle.x", "past the left wall of [tank.main] at x = -0.2 m",
        "computed stroke is S = 0.117", "x >= -0.1415 m"}},
      {"impossible", "paddle stroke through the water", kFlume, R + set("water.flume.width=0.04"), 2,
       {"wavemaker.paddle.x", "through the water to the far side of [water.flume]"}},
      {"impossible", "wavemaker depth not the water's", kFlume, R + set("wavemaker.paddle.depth=1.02"), 2,
       {"wavemaker.paddle.depth", "'1.02'", "not the still-water depth", "h = 0.82 m"}},
      {"impossible", "wave as high as the water is deep", kFlume, R + set("wavemaker.paddle.wave_height=0.9"), 2,
       {"wavemaker.paddle.wave_height", "'0.9'", "at least as high as the water is deep (h = 0.82 m)"}},
      {"impossible", "wave far past breaking", kFlume, R + set("wavemaker.paddle.wave_height=0.6"), 2,
       {"wavemaker.paddle.wave_height", "times the breaking height", "Miche", "0.78 h"}},
      {"impossible", "absorber longer than the flume", kFlume, R + set("absorber.end.length=13"), 2,
       {"absorber.end.length", "'13'", "longer than the flume"}},
      {"impossible", "absorber over the paddle", kFlume, R + set("absorber.end.length=12"), 2,
       {"absorber.end.length", "covers the paddle of [wavemaker.paddle]"}},
      {"impossible", "absorber outside the water", kFlume,
       R + set("absorber.end.x_end=-0.3") + set("absorber.end.rises_towards=-x") + set("absorber.end.length=0.1"), 2,
       {"absorber.end.x_end", "overlaps no [water.NAME] section"}},
      {"impossible", "gauge outside the tank", kFlume, R + set("gauge.g4.x=13"), 2,
       {"gauge.g4.x", "'13'", "lies in no tank"}},
      {"impossible", "probe under the bed", kFlume, R + set("probe.bed5.y=-0.1"), 2,
       {"probe.bed5.y", "lies in no tank's inner box", "0 Pa"}},
      {"impossible", "probe inside a body", kTank + "\n[probe.p]\nx = 0.35\ny = 0.3\n", R, 2,
       {"scene.ini", "probe.p.x", "lies inside [body.barge]"}},
      {"impossible", "hinge with a 141 m arm", kTank, R + set("body.barge.hinge_x=0.35") + set("body.barge.hinge_y=141.3"),
       2, {"body.barge.hinge_y", "'141.3'", "141 m from the body's centre", "lies in no tank"}},
      {"impossible", "hinge and lock_rotation", kTank,
       R + set("body.barge.hinge_x=0.35") + set("body.barge.hinge_y=0") + set("body.barge.lock_rotation=true"), 2,
       {"body.barge.lock_rotation", "a hinged body can only rotate"}},
      {"impossible", "mooring anchored inside the body", kTank, R + set("body.barge.moorings=0.35 0.3 0 -0.05 100 0.1"),
       2, {"body.barge.moorings", "line 1's anchor (0.35, 0.3) m lies inside the body"}},
      {"impossible", "spring of zero stiffness", kTank, R + set("body.barge.springs=0.35 0 0 -0.05 0 0.2"), 2,
       {"body.barge.springs", "stiffness 0"}},
      {"impossible", "body of 1 kg/m^3 in water", kTank, R + set("body.barge.density=1"), 2,
       {"body.barge.density", "'1'", "fluid.density = 1000", "below 0.005"}},
      {"impossible", "section name with a space", kStill + "\n[gauge.my gauge]\nx = 0.3\n", R, 2,
       {"scene.ini", "[gauge.my gauge]", "letters, digits, '_' and '-'", "gauge_my gauge"}},
      {"impossible", "section name with a ',' by --set", kStill, R + set("gauge.a,b.x=0.3"), 2,
       {"<command line>", "[gauge.a,b]", "letters, digits"}},
      {"impossible", "'#' in a --set value", kStill, R + set("output.stem=a#b"), 2,
       {"<command line>", "output.stem=a#b", "holds '#'", "cut the value to 'a'"}},
      {"impossible", "--set of a section the scene does not have", kTank, R + set("body.barg.x=0.3"), 2,
       {"<command line>", "names the section [body.barg]", "its [body.NAME] sections: [body.barge]"}},
      {"impossible", "a key of the other body model", kTank, R + set("body.barge.integrator.scheme=rk4"), 2,
       {"body.barge.integrator.scheme", "belongs to model equation_of_motion; this body's model is passive_solid"}},
  };
}

std::string firstLine(const std::string& s) {
  const auto nl = s.find('\n');
  return nl == std::string::npos ? s : s.substr(0, nl);
}

std::string cell(std::string s) {
  s = replaceAll(s, "|", "\\|");
  return replaceAll(s, "\n", " ");
}

}  // namespace

TEST(BadInput, EveryCaseExitsWithItsCodeNamesItAndLeavesNothing) {
  const auto all = cases();
  ASSERT_GE(all.size(), 60u);
  std::ostringstream table;
  table << "| class | input | exit | message |\n|---|---|---|---|\n";
  for (const auto& c : all) {
    SCOPED_TRACE(std::string(c.cls) + ": " + c.what);
    TempDir dir;
    if (!c.scene.empty()) {
      std::ofstream o(dir.path / "scene.ini", std::ios::binary);
      o << c.scene;
    }
    if (!c.setup.empty()) {
      ASSERT_EQ(std::system(("cd " + quote(dir.path.string()) + " && " + c.setup).c_str()), 0) << c.setup;
    }
    const auto before = listing(dir.path);
    const std::string args = replaceAll(c.args, "{data}", quote(std::string(MPS2D_SOURCE_DIR) + "/data"));
    const Result r = runIn(dir.path, c.prefix, args);
    const std::string& msg = c.code == 0 ? r.out : r.err;
    EXPECT_EQ(r.code, c.code) << "stdout:\n" << r.out << "stderr:\n" << r.err;
    for (const auto& m : c.message) EXPECT_TRUE(has(msg, m)) << "'" << m << "' not in:\n" << msg;
    EXPECT_EQ(listing(dir.path), before) << "the run left files behind";
    if (!c.outside.empty()) {
      EXPECT_FALSE(fs::exists(c.outside)) << c.outside;
    }
    // Bad input is reported once, on one line that starts with the verdict.
    if (c.code == 2 && !c.scene.empty() && has(c.args, "scene.ini")) {
      EXPECT_TRUE(has(r.err, "bad input") || has(r.err, "mps2d run:")) << r.err;
    }

    std::string input = (c.prefix.empty() ? "" : c.prefix + " ") + "mps2d " + args;
    if (!c.setup.empty()) input = "(" + c.setup + ") " + input;
    std::string shown = firstLine(replaceAll(msg, dir.path.string() + "/", ""));
    table << "| " << c.cls << " | " << cell(std::string(c.what) + ": `" + input + "`") << " | " << r.code << " | "
          << cell(shown) << " |\n";
  }
  if (const char* f = std::getenv("MPS2D_BAD_INPUT_TABLE")) {
    std::ofstream o(f);
    o << table.str();
    std::printf("  table of %zu cases written to %s\n", all.size(), f);
  }
}

// Every double key a scene can hold (here: the oscillating tank with an
// equation-of-motion body and a hinge, so body and integrator keys are in)
// is refused as nan, inf and -inf, naming the key: requireFinite sees every
// key, not a chosen few.
TEST(BadInput, EveryDoubleKeyRefusesNonFiniteValues) {
  const std::vector<std::string> base = {"body.barge.model=equation_of_motion", "body.barge.hinge_x=0.35",
                                         "body.barge.hinge_y=0.3"};
  const auto d = readScene(dataPath("oscillating_tank.ini"), base);
  std::size_t keys = 0;
  for (const auto& [key, value] : d.vm) {
    if (!boost::any_cast<double>(&value.value())) continue;
    ++keys;
    for (const char* bad : {"nan", "inf", "-inf"}) {
      auto o = base;
      o.erase(std::remove_if(o.begin(), o.end(), [&](const std::string& kv) { return kv.rfind(key + "=", 0) == 0; }),
              o.end());
      o.push_back(key + "=" + bad);
      std::string msg;
      try {
        readScene(dataPath("oscillating_tank.ini"), o);
      } catch (const InputError& e) {
        msg = e.what();
      }
      EXPECT_TRUE(has(msg, "'" + key + "'") && has(msg, "finite")) << key << " = " << bad << ": '" << msg << "'";
    }
  }
  std::printf("  %zu double keys checked\n", keys);
  EXPECT_GE(keys, 40u);
}

// The estimate counts every solid exactly and bounds the water from above
// (solids carve it). still_water.ini: tank (70 + 8) x (50 + 4) - 70 x 50 =
// 712 solid, water 70 x 30 = 2100, none carved. oscillating_tank.ini: tank
// (70 + 8) x (100 + 4) - 7000 = 1112, barge 30 x 10 = 300, water 2100 less
// the points under the barge.
TEST(BadInput, ParticleEstimateMatchesTheBuiltScene) {
  {
    const auto d = readScene(dataPath("still_water.ini"));
    const auto e = estimateParticles(d);
    EXPECT_EQ(e.total, 2812.0);
    EXPECT_EQ(e.bytes, 2812.0 * kBytesPerParticle);
    EXPECT_EQ(double(buildScene(d).sim->particles().size()), e.total);
  }
  {
    const auto d = readScene(dataPath("oscillating_tank.ini"));
    const auto e = estimateParticles(d);
    ASSERT_EQ(e.parts.size(), 3u);
    EXPECT_EQ(e.parts[0].second, 1112.0);  // tank.main
    EXPECT_EQ(e.parts[1].second, 300.0);   // body.barge
    EXPECT_EQ(e.parts[2].second, 2100.0);  // water.main
    const auto b = buildScene(d);
    const auto& p = b.sim->particles();
    EXPECT_EQ(double(p.size() - p.count(Kind::Fluid)), 1412.0);
    EXPECT_LT(double(p.count(Kind::Fluid)), 2100.0);
  }
}

// Every shipped scene passes the new checks and still builds (the checks
// must not refuse what the project itself ships), with the bodies of
// data/bodies_test appended to still water as the float tests do.
TEST(BadInput, ShippedScenesPassTheChecks) {
  for (const char* f : {"still_water.ini", "dambreak_ko1996.ini", "dambreak_ko1996_fine.ini", "dambreak_large.ini",
                        "oscillating_tank.ini"}) {
    SCOPED_TRACE(f);
    EXPECT_NO_THROW(buildScene(readScene(dataPath(f))));
  }
  for (const char* m : {"passive_solid", "equation_of_motion"}) {
    SCOPED_TRACE(m);
    const std::string text = readText(dataPath("still_water.ini")) + "\n" +
                             readText(dataPath(std::string("bodies_test/barge_") + m + ".ini"));
    EXPECT_NO_THROW(buildScene(parseScene(text, "still water + barge")));
  }
  EXPECT_NO_THROW(buildScene(readScene(dataPath("oscillating_tank.ini"), {"body.barge.model=equation_of_motion"})));
}

// A stop request (the flag SIGINT sets) makes buildScene throw
// BuildInterrupted instead of building.
TEST(BadInput, BuildStopsWhenAsked) {
  const auto d = readScene(dataPath("still_water.ini"));
  std::atomic<bool> stop{true};
  EXPECT_THROW(buildScene(d, &stop), BuildInterrupted);
  stop = false;
  EXPECT_NO_THROW(buildScene(d, &stop));
}

// Whether process `pid` has a handler for SIGINT: the SigCgt mask of
// /proc/PID/status (Linux), bit SIGINT - 1.
static bool catchesSigint(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1u;
  return false;
}

// SIGINT while a large scene is being built (about 550,000 particles: still
// water at l0 = 0.625 mm, which takes over two seconds to build here, and
// which the memory check estimates at 1.9 GB) stops the binary within 2 s
// with exit 1, says so, and writes nothing.
// SIGINT, SIGTERM and SIGHUP alike (a Ctrl-C, a job's time limit, a closed
// terminal) stop the build at once, and the output folder it made goes again.
TEST(BadInput, SignalDuringBuildStopsPromptlyAndWritesNothing) {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    SCOPED_TRACE(::strsignal(sig));
    TempDir dir;
    const fs::path out = dir.path / "out", err = dir.path / "stderr.txt";
    const std::string scene = dataPath("still_water.ini");
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      std::freopen(err.c_str(), "w", stderr);
      std::freopen("/dev/null", "w", stdout);
      ::setenv("OMP_WAIT_POLICY", "passive", 1);  // no re-exec (app/wait_policy): one image, one handler
      ::execl(MPS2D_BINARY, MPS2D_BINARY, "run", scene.c_str(), "--set", "domain.l0=0.000625", "-q", "--threads", "1",
              "-o", out.c_str(), static_cast<char*>(nullptr));
      std::_Exit(127);
    }
    // Signal once the binary catches SIGINT (its handler is installed before
    // the scene is read), not after a fixed delay: on a loaded machine the
    // start-up alone can outlast any fixed delay, and SIGINT would then kill it.
    const auto start = std::chrono::steady_clock::now();
    while (!catchesSigint(pid)) {
      if (std::chrono::steady_clock::now() - start > std::chrono::seconds(30)) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, nullptr, 0);
        FAIL() << "the binary did not install its SIGINT handler within 30 s";
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // into the build
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(::kill(pid, sig), 0);
    int st = 0;
    pid_t w = 0;
    while ((w = ::waitpid(pid, &st, WNOHANG)) == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (w == 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &st, 0);
      FAIL() << "still running 30 s after the signal";
    }
    std::printf("  stopped %.3f s after %s\n", waited, ::strsignal(sig));
    ASSERT_TRUE(WIFEXITED(st));
    EXPECT_EQ(WEXITSTATUS(st), 1);
    EXPECT_LT(waited, 2.0);
    EXPECT_TRUE(has(readText(err), "interrupted while building the scene")) << readText(err);
    EXPECT_FALSE(fs::exists(out));
  }
}

// Dummy-to-wall links (SolidBuilder::linkDummies, a cell search) equal the
// plain rule they replace: the nearest wall particle of the dummy's group,
// the first in index order of equally near ones. Scenes: the shipped tank,
// a closed tank with a thick block (inner dummies up to 10 l0 from a wall)
// and a wall layer of 2.
TEST(SceneBuildLinks, DummyLinksMatchTheDirectRule) {
  const std::string closed =
      "[domain]\nl0 = 0.01\n[time]\nend_time = 0.1\n[tank.main]\nwidth = 0.5\nheight = 0.4\nopen_top = false\n"
      "wall_layers = 2\n[block.b]\nx = 0.1\ny = 0.0\nwidth = 0.2\nheight = 0.22\n"
      "[water.body]\nx = 0\ny = 0\nwidth = 0.5\nheight = 0.3\n";
  for (const auto& d : {readScene(dataPath("still_water.ini")), readScene(dataPath("oscillating_tank.ini")),
                        parseScene(closed, "closed.ini")}) {
    SCOPED_TRACE(d.path);
    const auto b = buildScene(d);
    const auto& p = b.sim->particles();
    std::size_t dummies = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != Kind::Dummy) continue;
      ++dummies;
      std::int64_t best = -1;
      double bd = 1e300;
      for (std::size_t w = 0; w < p.size(); ++w) {
        if (p.role[w] != Role::Boundary || p.group[w] != p.group[i]) continue;
        const double dd = (p.pos[w] - p.pos[i]).squaredNorm();
        if (dd < bd - 1e-12 * bd) bd = dd, best = static_cast<std::int64_t>(w);
      }
      ASSERT_EQ(p.boundary_of[i], best) << "dummy " << i;
    }
    EXPECT_GT(dummies, 100u);
  }
}
