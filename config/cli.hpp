#pragma once
// The command-line plumbing every study and benchmark program shares: reading the
// options, --help, and turning the work's errors into exit codes, every
// message starting with the program's name:
//   0  done, or --help printed;
//   1  the work failed (a run diverged, a file could not be written);
//   2  bad input: an unknown or malformed option, or an InputError naming
//      the file, key and value.
#include <boost/program_options.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include "config/options.hpp"  // InputError

namespace mps2d::bench {

/// Reads argv into vm. An exit code when the program should stop at once (0
/// after printing --help, 2 after a bad option, with the message and the
/// usage on stderr); nothing when it should go on.
inline std::optional<int> parseOptions(const char* program, int argc, char** argv,
                                       const boost::program_options::options_description& desc,
                                       boost::program_options::variables_map& vm) {
  namespace po = boost::program_options;
  try {
    po::store(po::parse_command_line(argc, argv, desc), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << program << ": <command line>: " << e.what() << "\n" << desc;
    return 2;
  }
  if (vm.count("help")) {
    std::cout << desc;
    return 0;
  }
  return std::nullopt;
}

/// work()'s exit code; 2 if it throws an InputError, 1 if it throws anything
/// else, with the message on stderr.
template <class Work>
int exitCodeOf(const char* program, Work&& work) {
  try {
    return work();
  } catch (const InputError& e) {
    std::cerr << program << ": bad input: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return 1;
  }
}

/// x with `digits` significant digits (tables, key=value files).
inline std::string num(double x, int digits = 12) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}
/// x as text that reads back to the same double (%.17g): what a parent
/// passes to its child processes and a child writes for its parent.
inline std::string exact(double x) { return num(x, 17); }

}  // namespace mps2d::bench
