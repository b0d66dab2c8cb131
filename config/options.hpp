#pragma once
// Component options. Each component (domain, fluid, solver, a wall group, a
// body, an integrator, output) declares its own keys under its own prefix,
// each with a default (or required), a unit and a one-line description. The
// scene reader then parses strictly: unknown keys are errors.
#include <boost/program_options.hpp>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mps2d {

namespace po = boost::program_options;

/// Error in the user's input (scene file, command line). The message names the
/// file, key and value; the program exits with code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline std::string joinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

inline std::string describe(const std::string& desc, const std::string& unit) {
  return unit.empty() ? desc : desc + " [" + unit + "]";
}

/// Declares `prefix.key` with a default value.
template <class T>
void addOption(po::options_description& d, const std::string& prefix, const std::string& key,
               const T& def, const std::string& unit, const std::string& desc) {
  std::ostringstream s;
  s << def;
  d.add_options()(joinKey(prefix, key).c_str(), po::value<T>()->default_value(def, s.str()),
                  describe(desc, unit).c_str());
}

/// Declares `prefix.key` that the scene must give.
template <class T>
void addRequired(po::options_description& d, const std::string& prefix, const std::string& key,
                 const std::string& unit, const std::string& desc) {
  d.add_options()(joinKey(prefix, key).c_str(), po::value<T>()->required(),
                  describe(desc + " (required)", unit).c_str());
}

template <class T>
T getOption(const po::variables_map& vm, const std::string& prefix, const std::string& key) {
  const std::string k = joinKey(prefix, key);
  auto it = vm.find(k);
  if (it == vm.end()) throw InputError("missing option '" + k + "'");
  return it->second.as<T>();
}

/// Where the options came from, for error messages.
struct OptionSource {
  std::string file;  ///< scene file path, or "<command line>"
  /// Keys whose value came from the command line (--set), which take
  /// precedence over the file: their errors name "<command line>".
  std::vector<std::string> command_line_keys = {};
  /// Said after an off-lattice size (getWholeSpacings): which spacings fit
  /// every size of the scene (latticeHint).
  std::string lattice_hint = {};
  const std::string& fileOf(const std::string& key) const {
    static const std::string cli = "<command line>";
    for (const auto& k : command_line_keys)
      if (k == key) return cli;
    return file;
  }
};

/// Throws InputError "FILE: key 'k' = 'v': why" — every semantic check on a
/// value goes through this so the user always sees file, key and value.
template <class T>
[[noreturn]] void badValue(const OptionSource& src, const std::string& key, const T& value,
                           const std::string& why) {
  std::ostringstream s;
  s << src.fileOf(key) << ": key '" << key << "' = '" << value << "': " << why;
  throw InputError(s.str());
}

/// Reads `prefix.key` and checks it lies in [lo, hi].
template <class T>
T getInRange(const po::variables_map& vm, const OptionSource& src, const std::string& prefix,
             const std::string& key, T lo, T hi) {
  const T v = getOption<T>(vm, prefix, key);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream why;
    why << "must lie in [" << lo << ", " << hi << "]";
    badValue(src, joinKey(prefix, key), v, why.str());
  }
  return v;
}

/// Reads a length `prefix.key` that must be finite, at least one particle
/// spacing l0 and a whole number of them (geometry is laid on the l0 lattice).
double getWholeSpacings(const po::variables_map& vm, const OptionSource& src, const std::string& prefix,
                        const std::string& key, double l0);
/// Same check on a value already read (`v`, the value of prefix.key).
double checkWholeSpacings(const OptionSource& src, const std::string& prefix, const std::string& key, double v,
                          double l0);

/// How to change a scene's resolution: the sizes `sizes` (the values of the
/// keys that must be whole numbers of l0) are all whole numbers of their
/// greatest common divisor G (to 1e-6 m), so l0 = G / n fits every one; the
/// sentence names G and the two such spacings nearest to `l0`. Empty when
/// `l0` already fits every size or there are none.
std::string latticeHint(const std::vector<double>& sizes, double l0);

/// Every floating-point value in `vm` (every declared double key, defaults
/// included) must be finite: a nan or inf anywhere is bad input at read time,
/// not a blow-up at step 1. Throws InputError naming the file, key and value.
void requireFinite(const po::variables_map& vm, const OptionSource& src);

/// A readable message for a value Boost could not convert to the key's type
/// (e.g. "1e400" for a double, "2.5" for an integer): "FILE: key 'k' = 'v':
/// is not ...". `desc` gives the key's type.
std::string conversionError(const po::options_description& desc, const std::string& file, const std::string& key,
                            const std::string& value);

/// The text of an option's value as the run records it (HDF5 `options`,
/// checkpoints): a double with the fewest significant digits, at least 6
/// (so 0.1 is "0.1"), that read back give the same double; integers of
/// every width and signedness; bool as true/false; strings as they are;
/// vectors of those as their elements joined by ", ". Throws
/// std::logic_error naming the C++ type for any other type, so a key of a
/// new type cannot be recorded as an unreadable placeholder.
std::string optionValueText(const boost::any& value);

/// Reads `prefix.key` and checks it is one of `names`.
std::string getChoice(const po::variables_map& vm, const OptionSource& src, const std::string& prefix,
                      const std::string& key, const std::vector<std::string>& names);

}  // namespace mps2d
