// libFuzzer target on `mps2d run`'s command line: what the command does with
// its arguments and their --set values before it makes a particle or writes
// a file (parseRunCommandLine, then prepareRun: the thread count,
// contradicting options, the scene with its overrides or a checkpoint's
// stored scene, the output folder's checks).
//
// The requirement: no crash, no hang, and no outcome but a run or a refusal
// (exit 0 or 2). An InputError is a refusal; any other exception aborts, and
// libFuzzer saves the input.
//
// Input format: one argument a line (after "run"); a line "#--scene" ends
// the arguments, and the bytes after it are written to scene.ini in the
// fuzzer's own temporary folder, which an argument "scene.ini" names. Other
// paths (-o, --resume) are taken as given: the checks only probe, with a
// file made and removed at once. The scene reader itself is fuzz_scene's.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/run_command.hpp"

namespace {

constexpr std::size_t kMaxArguments = 64;
constexpr std::size_t kMaxArgumentBytes = 4096;

/// A folder of the fuzzer's own for the scene file. (The working directory
/// stays: libFuzzer reads its corpus by the paths it was given.)
const std::string& scratchFolder() {
  static const std::string dir = [] {
    char name[] = "/tmp/mps2d_fuzz_command_XXXXXX";
    if (!::mkdtemp(name)) {
      std::perror("fuzz_command_line: scratch folder");
      std::abort();
    }
    return std::string(name);
  }();
  return dir;
}

[[noreturn]] void fail(const std::string& why) {
  std::fprintf(stderr, "fuzz_command_line: exception other than InputError (mps2d would exit 1, not 2): %s\n",
               why.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string scene_path = scratchFolder() + "/scene.ini";
  std::string text(reinterpret_cast<const char*>(data), size);
  std::string scene;
  const std::string marker = "#--scene\n";
  const auto at = text.rfind(marker, 0) == 0 ? 0 : text.find("\n" + marker);
  if (at != std::string::npos) {
    scene = text.substr(at + marker.size() + (at == 0 ? 0 : 1));
    text.resize(at);
  }
  {
    std::ofstream f(scene_path, std::ios::binary | std::ios::trunc);
    f << scene;
  }
  std::vector<std::string> args{"run"};
  for (std::size_t b = 0; b <= text.size() && args.size() <= kMaxArguments;) {
    auto e = text.find('\n', b);
    if (e == std::string::npos) e = text.size();
    args.push_back(text.substr(b, std::min(e - b, kMaxArgumentBytes)));
    if (args.back() == "scene.ini") args.back() = scene_path;
    b = e + 1;
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  try {
    mps2d::ParsedRun p = mps2d::parseRunCommandLine(static_cast<int>(args.size()), argv.data());
    if (p.exit_code == 0 || p.exit_code == 2) return 0;  // help, or a usage error
    if (p.exit_code >= 0) fail("parseRunCommandLine answered exit " + std::to_string(p.exit_code));
    (void)mps2d::prepareRun(p);
  } catch (const mps2d::InputError&) {
    return 0;
  } catch (const std::exception& e) {
    fail(e.what());
  }
  return 0;
}
