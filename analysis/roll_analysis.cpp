#include "roll_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace mps2d::analysis {

std::vector<double> resample(const Series& s, double t0, double t1, double h) {
  if (s.t.size() < 2) throw std::invalid_argument("resample: fewer than two samples");
  std::vector<double> out;
  std::size_t k = 1;
  for (double t = t0; t <= t1 + 1e-12; t += h) {
    while (k + 1 < s.t.size() && s.t[k] < t) ++k;
    const double a = (t - s.t[k - 1]) / (s.t[k] - s.t[k - 1]);
    out.push_back(s.y[k - 1] + std::clamp(a, 0.0, 1.0) * (s.y[k] - s.y[k - 1]));
  }
  return out;
}

namespace {
double dftAmplitude(const std::vector<double>& y, double mean, double h, double f) {
  double c = 0.0, s = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double ph = 2.0 * M_PI * f * h * double(i);
    c += (y[i] - mean) * std::cos(ph);
    s += (y[i] - mean) * std::sin(ph);
  }
  return std::hypot(c, s);
}
}  // namespace

double dominantPeriod(const std::vector<double>& y, double h, double pmin, double pmax) {
  const double mean = std::accumulate(y.begin(), y.end(), 0.0) / double(y.size());
  // Frequencies on a grid 20x finer than the record's resolution 1/(N h).
  const double df = 1.0 / (20.0 * h * double(y.size()));
  std::vector<double> f, a;
  for (double x = 1.0 / pmax; x <= 1.0 / pmin; x += df) {
    f.push_back(x);
    a.push_back(dftAmplitude(y, mean, h, x));
  }
  const auto k = static_cast<std::size_t>(std::max_element(a.begin(), a.end()) - a.begin());
  double fk = f[k];
  if (k > 0 && k + 1 < a.size()) {
    const double den = a[k - 1] - 2.0 * a[k] + a[k + 1];
    if (den < 0.0) fk += 0.5 * df * (a[k - 1] - a[k + 1]) / den;
  }
  return 1.0 / fk;
}

std::vector<double> amplitudesPerPeriod(const std::vector<double>& y, double h, double period) {
  const auto n = static_cast<std::size_t>(std::lround(period / h));
  std::vector<double> out;
  for (std::size_t s = 0; s + n <= y.size(); s += n) {
    const auto [lo, hi] = std::minmax_element(y.begin() + long(s), y.begin() + long(s + n));
    out.push_back(0.5 * (*hi - *lo));
  }
  return out;
}

double settledAmplitude(const std::vector<double>& amplitudes, std::size_t last) {
  const std::size_t k = std::min(last, amplitudes.size());
  if (k == 0) return 0.0;
  return std::accumulate(amplitudes.end() - long(k), amplitudes.end(), 0.0) / double(k);
}

double modulationIndex(const std::vector<double>& amplitudes) {
  if (amplitudes.empty()) return 0.0;
  const auto [lo, hi] = std::minmax_element(amplitudes.begin(), amplitudes.end());
  return *hi + *lo > 0.0 ? (*hi - *lo) / (*hi + *lo) : 0.0;
}

double phaseLag(const std::vector<double>& a, const std::vector<double>& b, double h, double max_lag) {
  const std::size_t n = std::min(a.size(), b.size());
  const long m = std::lround(max_lag / h);
  const double ma = std::accumulate(a.begin(), a.begin() + long(n), 0.0) / double(n);
  const double mb = std::accumulate(b.begin(), b.begin() + long(n), 0.0) / double(n);
  double best = -1e300;
  long best_k = 0;
  for (long k = -m; k <= m; ++k) {
    double s = 0.0;
    long cnt = 0;
    for (long i = 0; i < long(n); ++i) {
      const long j = i + k;
      if (j < 0 || j >= long(n)) continue;
      s += (a[std::size_t(i)] - ma) * (b[std::size_t(j)] - mb);
      ++cnt;
    }
    if (cnt > 0 && s / double(cnt) > best) best = s / double(cnt), best_k = k;
  }
  return double(best_k) * h;
}

double rmsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return n ? std::sqrt(s / double(n)) : 0.0;
}

}  // namespace mps2d::analysis
