#include "analysis/pressure_analysis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mps2d::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
}  // namespace

// The windows are Lobovsky et al.'s (2014) reading of their sensor 1: the
// front's arrival, the first impact before t* = 4, the quasi-static level of
// the water piled against the wall afterwards.
ImpactFigures impactFigures(const Series& s) {
  ImpactFigures f;
  f.arrival = kNaN;
  for (std::size_t i = 0; i < s.t.size(); ++i)
    if (s.y[i] > 0.05) {
      f.arrival = s.t[i];
      break;
    }
  double sum = 0;
  long n = 0, low = 0, wet = 0;
  f.peak = -1;
  f.t_peak = kNaN;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    if (s.t[i] < 4.0 && s.y[i] > f.peak) {
      f.peak = s.y[i];
      f.t_peak = s.t[i];
    }
    if (s.t[i] >= 3.5 && s.t[i] <= 5.0) {
      sum += s.y[i];
      ++n;
    }
    if (s.t[i] > f.arrival + 0.1 && s.t[i] <= 6.0) {
      ++wet;
      low += s.y[i] < 0.02 ? 1 : 0;
    }
  }
  f.level = n ? sum / double(n) : kNaN;
  f.low_fraction = wet ? double(low) / double(wet) : kNaN;
  // Running integral C of P* (trapezoids); a window's mean is the difference
  // of C at its ends, over its width, with C linear between samples.
  const std::size_t m = s.t.size();
  std::vector<double> C(m, 0.0);
  for (std::size_t i = 1; i < m; ++i) C[i] = C[i - 1] + 0.5 * (s.y[i] + s.y[i - 1]) * (s.t[i] - s.t[i - 1]);
  auto integralAt = [&](double t) {
    if (m == 0 || t <= s.t[0]) return 0.0;
    if (t >= s.t[m - 1]) return C[m - 1];
    const auto j = static_cast<std::size_t>(std::upper_bound(s.t.begin(), s.t.end(), t) - s.t.begin());
    const double a = (t - s.t[j - 1]) / (s.t[j] - s.t[j - 1]);
    return C[j - 1] + (C[j] - C[j - 1]) * a;
  };
  f.window_peak = kNaN;
  const double last_end = m ? std::min(4.0, s.t[m - 1]) : 0.0;  // windows end by t* = 4 and within the record
  for (std::size_t i = 0; i < m && s.t[i] + kImpactWindow <= last_end; ++i) {
    const double mean = (integralAt(s.t[i] + kImpactWindow) - C[i]) / kImpactWindow;
    if (!(mean <= f.window_peak)) f.window_peak = mean;
  }
  f.impulse = std::isfinite(f.arrival) ? integralAt(f.arrival + kImpulseSpan) - integralAt(f.arrival) : kNaN;
  const double a0 = f.arrival + kImpactWindow, a1 = f.arrival + kAfterImpactEnd;
  f.after_impact = std::isfinite(f.arrival) && m && a1 <= s.t[m - 1]
                       ? (integralAt(a1) - integralAt(a0)) / (kAfterImpactEnd - kImpactWindow)
                       : kNaN;
  return f;
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Series readTwoColumns(const std::string& path) {
  std::ifstream in(path);
  Series r;
  if (!in) return r;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double a = 0, b = 0;
    if (ss >> a >> b) {
      r.t.push_back(a);
      r.y.push_back(b);
    }
  }
  return r;
}

std::vector<double> standingModes(const std::vector<double>& x, const std::vector<double>& eta, double L, int modes) {
  const auto m = static_cast<Eigen::Index>(x.size()), k = static_cast<Eigen::Index>(modes + 1);
  if (x.size() != eta.size() || m <= k || !(L > 0))
    throw std::invalid_argument("standingModes: needs more points than modes + 1, and L > 0");
  Eigen::MatrixXd A(m, k);
  Eigen::VectorXd b(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index n = 0; n < k; ++n) A(i, n) = std::cos(double(n) * kPi * x[std::size_t(i)] / L);
    b(i) = eta[std::size_t(i)];
  }
  const Eigen::VectorXd a = A.colPivHouseholderQr().solve(b);
  return std::vector<double>(a.data(), a.data() + k);
}

DecayFit decayFit(const Series& a, double t0, double cycles) {
  DecayFit f;
  f.period = f.damping_ratio = f.first = f.ratio = kNaN;
  // Zero crossings after t0 (linear interpolation); the half-cycles between
  // successive ones give the extrema.
  std::vector<double> zeros;
  std::vector<bool> up;
  for (std::size_t i = 1; i < a.t.size(); ++i) {
    if (a.t[i] <= t0) continue;
    const double y0 = a.y[i - 1], y1 = a.y[i];
    if ((y0 < 0) != (y1 < 0)) {
      zeros.push_back(a.t[i - 1] + (a.t[i] - a.t[i - 1]) * y0 / (y0 - y1));
      up.push_back(y1 >= 0);
    }
  }
  std::vector<double> ups;
  for (std::size_t z = 0; z < zeros.size(); ++z)
    if (up[z]) ups.push_back(zeros[z]);
  if (ups.size() < 2) return f;
  // The period from the up-crossings inside the analysed cycles.
  const double t_end = ups.front() + cycles * (ups[1] - ups[0]) * 1.02;
  std::size_t last = 1;
  while (last + 1 < ups.size() && ups[last + 1] <= t_end) ++last;
  f.period = (ups[last] - ups.front()) / double(last);
  // Extrema of the half-cycles from the first up-crossing on.
  std::vector<double> te, le;
  std::size_t z0 = 0;
  while (zeros[z0] != ups.front()) ++z0;
  const double t_stop = ups.front() + cycles * f.period;
  for (std::size_t z = z0; z + 1 < zeros.size() && zeros[z + 1] <= t_stop + 0.25 * f.period; ++z) {
    double best = 0, tb = 0;
    for (std::size_t i = 0; i < a.t.size(); ++i)
      if (a.t[i] > zeros[z] && a.t[i] < zeros[z + 1] && std::abs(a.y[i]) > best) best = std::abs(a.y[i]), tb = a.t[i];
    if (best > 0) te.push_back(tb), le.push_back(std::log(best));
  }
  f.extrema = static_cast<int>(te.size());
  if (te.size() < 3) return f;
  double mt = 0, ml = 0;
  for (std::size_t k = 0; k < te.size(); ++k) mt += te[k], ml += le[k];
  mt /= double(te.size());
  ml /= double(te.size());
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < te.size(); ++k) sxy += (te[k] - mt) * (le[k] - ml), sxx += (te[k] - mt) * (te[k] - mt);
  const double slope = sxy / sxx;
  f.damping_ratio = -slope / (2.0 * kPi / f.period);
  f.first = std::exp(le.front());
  f.ratio = std::exp(le.back() - le.front());
  return f;
}

WindowStats windowStats(const Series& s, double t0, double t1, double reference) {
  WindowStats w;
  double sw = 0, s1 = 0, s2 = 0;
  for (std::size_t i = 1; i < s.t.size(); ++i) {
    if (s.t[i] <= t0 || s.t[i] > t1) continue;
    const double dt = s.t[i] - s.t[i - 1];
    sw += dt;
    s1 += dt * s.y[i];
    w.max_dev = std::max(w.max_dev, std::abs(s.y[i] - reference));
    ++w.samples;
  }
  if (!(sw > 0)) {
    w.mean = w.std = w.max_dev = kNaN;
    return w;
  }
  w.mean = s1 / sw;
  for (std::size_t i = 1; i < s.t.size(); ++i)
    if (s.t[i] > t0 && s.t[i] <= t1) s2 += (s.t[i] - s.t[i - 1]) * (s.y[i] - w.mean) * (s.y[i] - w.mean);
  w.std = std::sqrt(s2 / sw);
  return w;
}

Series lowPass(const Series& s, double tau) {
  if (!(tau > 0.0)) throw std::invalid_argument("lowPass: the time constant must be > 0");
  Series z = s;
  for (std::size_t i = 1; i < s.y.size(); ++i)
    z.y[i] = z.y[i - 1] + (1.0 - std::exp(-(s.t[i] - s.t[i - 1]) / tau)) * (s.y[i] - z.y[i - 1]);
  return z;
}

}  // namespace mps2d::analysis
