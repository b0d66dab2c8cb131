// libFuzzer target on the scene reader and validator: what `mps2d run`
// does with a scene before it writes anything (parseScene, then buildScene).
//
// The requirement is: no crash, no hang, no exit other than 0 or 2.
// app/main.cpp maps mps2d::InputError to exit 2 and any other exception to
// exit 1, so here an InputError is an accepted outcome and every other
// exception aborts (libFuzzer then saves the input as a crash). Hangs are
// caught by libFuzzer's -timeout, memory blow-ups by -rss_limit_mb /
// -malloc_limit_mb, memory errors and undefined behaviour by ASan/UBSan.
//
// Input format: the bytes are the scene text. If a line "#--set" occurs, the
// lines after it are `--set section.key=value` overrides (the same path as
// the command line), so the fuzzer also reaches the override reader.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "app/scene.hpp"

namespace {

// Only scenes up to this many particles are built (buildScene makes the
// particles, the neighbour lists and n0). A resource check in parseScene is
// to refuse scenes beyond what the machine can hold; until it does, this
// bound keeps the fuzzer from spending minutes, or all memory, on one
// l0 = 1e-5 scene. It is small because building dominates the cost of an
// input: under the sanitizers a 3,000-particle scene takes about 1 s to
// build and 18,000 particles about 1.6 s, against well under 1 ms to parse;
// at a bound of 20,000 the fuzzer ran ~100 inputs/s, too slow for a
// million. Set by MPS2D_FUZZ_MAX_BUILD (fuzz/CMakeLists.txt).
#ifndef MPS2D_FUZZ_MAX_BUILD
#define MPS2D_FUZZ_MAX_BUILD 2000
#endif
constexpr double kMaxBuildParticles = MPS2D_FUZZ_MAX_BUILD;

double number(const mps2d::po::variables_map& vm, const std::string& key, double fallback) {
  auto it = vm.find(key);
  if (it == vm.end() || it->second.empty()) return fallback;
  if (auto p = boost::any_cast<double>(&it->second.value())) return *p;
  if (auto p = boost::any_cast<int>(&it->second.value())) return *p;
  return fallback;
}

// An upper bound on the particles buildScene makes, in double arithmetic so
// that absurd sizes give inf rather than overflow. Every count is the
// bounding box of its lattice.
double particleBound(const mps2d::SceneDescription& d) {
  const auto& vm = d.vm;
  const double l0 = d.sim.l0;
  auto cells = [&](const std::string& pre) {
    return std::abs(number(vm, pre + ".width", 0) / l0) + 1.0;
  };
  auto rows = [&](const std::string& pre) {
    return std::abs(number(vm, pre + ".height", 0) / l0) + 1.0;
  };
  double n = 0.0;
  for (const auto& t : d.tanks) {
    const std::string pre = "tank." + t;
    double dummies = number(vm, pre + ".dummy_layers", 0);
    if (dummies == 0) dummies = std::floor(d.sim.re_n + 1e-9);
    const double layers = std::abs(number(vm, pre + ".wall_layers", 1)) + std::abs(dummies);
    n += (cells(pre) + 2 * layers) * (rows(pre) + 2 * layers);
  }
  for (const auto& b : d.blocks) n += cells("block." + b) * rows("block." + b);
  for (const auto& w : d.waters) n += cells("water." + w) * rows("water." + w);
  // A rotated body's lattice may need up to sqrt(2) more points per side.
  for (const auto& b : d.bodies) n += 2.0 * (cells("body." + b) + 2) * (rows("body." + b) + 2);
  return std::isfinite(n) ? n : HUGE_VAL;
}

[[noreturn]] void fail(const char* what, const std::string& why) {
  std::fprintf(stderr, "fuzz_scene: %s (mps2d would exit 1, not 2): %s\n", what, why.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  const std::string marker = "#--set\n";
  const auto at = text.rfind(marker, 0) == 0 ? 0 : text.find("\n" + marker);
  if (at != std::string::npos) {
    std::string rest = text.substr(at + marker.size() + (at == 0 ? 0 : 1));
    text.resize(at);
    std::size_t b = 0;
    while (b <= rest.size()) {
      auto e = rest.find('\n', b);
      if (e == std::string::npos) e = rest.size();
      if (e > b) overrides.push_back(rest.substr(b, e - b));
      b = e + 1;
    }
  }
  try {
    const mps2d::SceneDescription d = mps2d::parseScene(text, "fuzz.ini", overrides);
    (void)d.resolvedOptions();  // written to the HDF5 file of every run
    if (particleBound(d) < kMaxBuildParticles) (void)mps2d::buildScene(d);
  } catch (const mps2d::InputError&) {
    return 0;  // exit 2: bad input, refused with a message
  } catch (const std::exception& e) {
    fail("exception other than InputError", e.what());
  }
  return 0;
}
