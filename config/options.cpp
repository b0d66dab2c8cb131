#include "options.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <limits>
#include <numeric>
#include <type_traits>
#include <typeinfo>

namespace mps2d {

std::string getChoice(const po::variables_map& vm, const OptionSource& src, const std::string& prefix,
                      const std::string& key, const std::vector<std::string>& names) {
  const auto v = getOption<std::string>(vm, prefix, key);
  if (std::find(names.begin(), names.end(), v) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    badValue(src, joinKey(prefix, key), v, "unknown name; valid names are: " + list);
  }
  return v;
}

double getWholeSpacings(const po::variables_map& vm, const OptionSource& src, const std::string& prefix,
                        const std::string& key, double l0) {
  return checkWholeSpacings(src, prefix, key, getOption<double>(vm, prefix, key), l0);
}

double checkWholeSpacings(const OptionSource& src, const std::string& prefix, const std::string& key, double v,
                          double l0) {
  if (!std::isfinite(v) || !(v > 0.0)) badValue(src, joinKey(prefix, key), v, "must be a positive length");
  const double k = v / l0;
  // Below one spacing no lattice point fits (k would round to 0 particles).
  if (k < 1.0 - 1e-6) {
    std::ostringstream why;
    why << "is shorter than one particle spacing (domain.l0 = " << l0 << " m): no particle fits";
    badValue(src, joinKey(prefix, key), v, why.str());
  }
  if (std::abs(k - std::round(k)) > 1e-6 * std::max(1.0, k)) {
    std::ostringstream why;
    why << "is not a whole number of particle spacings (domain.l0 = " << l0 << " m)";
    if (!src.lattice_hint.empty()) why << "; " << src.lattice_hint;
    badValue(src, joinKey(prefix, key), v, why.str());
  }
  return v;
}

void requireFinite(const po::variables_map& vm, const OptionSource& src) {
  for (const auto& [key, value] : vm) {
    const auto* v = boost::any_cast<double>(&value.value());
    if (v && !std::isfinite(*v)) badValue(src, key, *v, "must be a finite number");
  }
}

namespace {

std::string doubleText(double v) {
  char buf[64];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v || std::isnan(v)) break;
  }
  return buf;
}

template <class T>
bool scalarText(const boost::any& a, std::string& out) {
  const T* p = boost::any_cast<T>(&a);
  if (!p) return false;
  if constexpr (std::is_same_v<T, double> || std::is_same_v<T, float>) out = doubleText(static_cast<double>(*p));
  else if constexpr (std::is_same_v<T, bool>) out = *p ? "true" : "false";
  else if constexpr (std::is_same_v<T, std::string>) out = *p;
  else out = std::to_string(*p);
  return true;
}

template <class T>
bool vectorText(const boost::any& a, std::string& out) {
  const auto* p = boost::any_cast<std::vector<T>>(&a);
  if (!p) return false;
  out.clear();
  for (const T& v : *p) {
    std::string one;
    scalarText<T>(boost::any(v), one);
    out += (out.empty() ? "" : ", ") + one;
  }
  return true;
}

template <class... T>
bool anyOf(const boost::any& a, std::string& out) {
  return (scalarText<T>(a, out) || ...) || (vectorText<T>(a, out) || ...);
}

}  // namespace

std::string optionValueText(const boost::any& value) {
  std::string out;
  if (anyOf<double, float, int, long, long long, unsigned, unsigned long, unsigned long long, short, unsigned short,
            bool, std::string>(value, out))
    return out;
  throw std::logic_error(std::string("optionValueText: an option of C++ type '") + value.type().name() +
                         "' has no text form; add the type to optionValueText (config/options.cpp)");
}

std::string conversionError(const po::options_description& desc, const std::string& file, const std::string& key,
                            const std::string& value) {
  std::string why = "is not a valid value";
  const po::option_description* o = desc.find_nothrow(key, false);
  const auto* typed = o ? dynamic_cast<const po::typed_value_base*>(o->semantic().get()) : nullptr;
  if (typed) {
    const std::type_info& t = typed->value_type();
    if (t == typeid(double)) {
      // strtod tells a number out of the range of a double (1e400) from text
      // that is no number at all.
      errno = 0;
      char* end = nullptr;
      std::strtod(value.c_str(), &end);
      const bool numeric = !value.empty() && end && *end == '\0';
      why = numeric && errno == ERANGE ? "is not a finite number: it is outside the range of a double (about 1.8e308)"
                                       : "is not a number";
    } else if (t == typeid(int)) {
      std::ostringstream s;
      s << "is not an integer written in digits (such as 1000) in [" << std::numeric_limits<int>::min() << ", "
        << std::numeric_limits<int>::max() << "]";
      why = s.str();
    } else if (t == typeid(long)) {
      std::ostringstream s;
      s << "is not an integer written in digits (such as 1000) in [" << std::numeric_limits<long>::min() << ", "
        << std::numeric_limits<long>::max() << "]";
      why = s.str();
    } else if (t == typeid(bool)) {
      why = "is not a boolean (true, false, 1, 0, yes, no, on, off)";
    }
  }
  return file + ": key '" + key + "' = '" + value + "': " + why;
}

std::string latticeHint(const std::vector<double>& sizes, double l0) {
  long long g = 0;  // greatest common divisor of the sizes in micrometres
  bool all_fit = true;
  for (const double v : sizes) {
    if (!(v > 0.0) || !std::isfinite(v) || v > 1e6) return {};
    g = std::gcd(g, std::llround(v * 1e6));
    const double k = v / l0;
    all_fit = all_fit && std::abs(k - std::round(k)) <= 1e-6 * std::max(1.0, k);
  }
  if (all_fit || g == 0 || !(l0 > 0.0)) return {};
  const double G = static_cast<double>(g) * 1e-6;
  const double n = std::ceil(G / l0 - 1e-9);  // G / n <= l0 < G / (n - 1)
  std::ostringstream s;
  s << "every size of this scene is a whole number of " << G << " m, so l0 = " << G
    << " m / n fits them all: the nearest to " << l0 << " m are " << G / n << " m";
  if (n > 1.0) s << " and " << G / (n - 1.0) << " m";
  return s.str();
}

}  // namespace mps2d
