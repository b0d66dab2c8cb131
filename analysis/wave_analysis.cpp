#include "wave_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace mps2d::analysis {

namespace {

using cplx = std::complex<double>;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// Solves the symmetric positive-definite system G x = r (G row-major n x n)
// by Cholesky; false when G is not positive definite.
bool solveSpd(std::vector<double> G, std::vector<double>& r, std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) {
    double d = G[j * n + j];
    for (std::size_t k = 0; k < j; ++k) d -= G[j * n + k] * G[j * n + k];
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    G[j * n + j] = d;
    for (std::size_t i = j + 1; i < n; ++i) {
      double s = G[i * n + j];
      for (std::size_t k = 0; k < j; ++k) s -= G[i * n + k] * G[j * n + k];
      G[i * n + j] = s / d;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {  // L y = r
    double s = r[i];
    for (std::size_t k = 0; k < i; ++k) s -= G[i * n + k] * r[k];
    r[i] = s / G[i * n + i];
  }
  for (std::size_t i = n; i-- > 0;) {  // L^T x = y
    double s = r[i];
    for (std::size_t k = i + 1; k < n; ++k) s -= G[k * n + i] * r[k];
    r[i] = s / G[i * n + i];
  }
  return true;
}

// Least-squares fit of c0 + sum_{n=1..M} (a_n cos n w t + b_n sin n w t) to
// samples [first, last) of s. Returns the coefficients (c0, a1, b1, a2, ...)
// and, in explained, x . A^T y (the explained sum of squares). Empty when the
// normal matrix is singular.
std::vector<double> leastSquaresHarmonics(const UniformSeries& s, std::size_t first,
                                          std::size_t last, double w, std::size_t M,
                                          double* explained = nullptr) {
  const std::size_t p = 2 * M + 1;
  std::vector<double> G(p * p, 0.0), r(p, 0.0), row(p);
  // e^{i w t} by rotation from sample to sample, recomputed exactly every
  // 64 samples (the rounding of the recurrence stays below 1e-14), and
  // e^{i n w t} as its powers: a tenth of the cost of cos/sin per term.
  const cplx step = std::polar(1.0, w * s.dt);
  cplx e1 = 1.0;
  for (std::size_t i = first; i < last; ++i) {
    e1 = (i - first) % 64 == 0 ? std::polar(1.0, w * s.time(i)) : e1 * step;
    row[0] = 1.0;
    cplx en = e1;
    for (std::size_t n = 1; n <= M; ++n, en *= e1) {
      row[2 * n - 1] = en.real();
      row[2 * n] = en.imag();
    }
    for (std::size_t a = 0; a < p; ++a) {
      r[a] += row[a] * s.y[i];
      for (std::size_t b = 0; b <= a; ++b) G[a * p + b] += row[a] * row[b];
    }
  }
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t b = a + 1; b < p; ++b) G[a * p + b] = G[b * p + a];
  const std::vector<double> rhs = r;
  if (!solveSpd(G, r, p)) return {};
  if (explained) {
    double e = 0.0;
    for (std::size_t a = 0; a < p; ++a) e += r[a] * rhs[a];
    *explained = e;
  }
  return r;
}

// Value at the vertex of the parabola through samples j-1, j, j+1 (j an
// extreme among them); the sample itself at the record's ends.
double refinedExtreme(const std::vector<double>& y, std::size_t j, double level) {
  if (j == 0 || j + 1 >= y.size()) return y[j] - level;
  const double ym = y[j - 1], y0 = y[j], yp = y[j + 1];
  const double den = ym - 2.0 * y0 + yp;
  if (den == 0.0) return y0 - level;
  return y0 - (yp - ym) * (yp - ym) / (8.0 * den) - level;
}

// Least squares over the gauges of z_j = A e^{-i ka x_j} + B e^{-i kb x_j}:
// two progressive components of wavenumbers ka and kb (> 0 travelling in
// +x, < 0 in -x), with the complex amplitudes A, B at x = 0 (the phase
// convention of the header). With the unit columns a_j = e^{-i ka x_j},
// b_j = e^{-i kb x_j} the normal equations are
//   [N G; conj G N] (A, B) = (sum conj(a_j) z_j, sum conj(b_j) z_j),
//   G = sum conj(a_j) b_j,
// solved in closed form (det = N^2 - |G|^2 > 0 unless every a_j / b_j is
// the same). |G| / N is the conditioning: 1 when the gauges cannot tell
// the two apart. Exact for two gauges (residual 0); Goda & Suzuki (1976)
// and Mansard & Funke (1980) are the case kb = -ka, the bound and free
// harmonics the case ka = n k, kb = k(n omega). The callers check the
// conditioning against their own limit.
struct TwoWaves {
  cplx a, b;                  // A and B
  double conditioning = 0.0;  // |G| / N
  double residual = 0.0;      // RMS of z_j - A a_j - B b_j
};
TwoWaves twoWavenumbers(const std::vector<double>& x, const std::vector<cplx>& z, double ka, double kb) {
  const double N = double(x.size());
  cplx G = 0.0, ra = 0.0, rb = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const cplx ea = std::polar(1.0, -ka * x[j]), eb = std::polar(1.0, -kb * x[j]);
    G += std::conj(ea) * eb;
    ra += std::conj(ea) * z[j];
    rb += std::conj(eb) * z[j];
  }
  const double det = N * N - std::norm(G);
  TwoWaves out;
  out.a = (N * ra - G * rb) / det;
  out.b = (N * rb - std::conj(G) * ra) / det;
  out.conditioning = std::abs(G) / N;
  double res = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j)
    res += std::norm(z[j] - out.a * std::polar(1.0, -ka * x[j]) - out.b * std::polar(1.0, -kb * x[j]));
  out.residual = std::sqrt(res / N);
  return out;
}

// Incident (+x, e^{-i k x}) and reflected (-x, e^{+i k x}) waves.
WaveSeparation separate(const std::vector<double>& x, const std::vector<cplx>& z, double k) {
  const TwoWaves f = twoWavenumbers(x, z, k, -k);
  WaveSeparation out;
  out.incident = f.a;
  out.reflected = f.b;
  out.incident_amplitude = std::abs(out.incident);
  out.reflected_amplitude = std::abs(out.reflected);
  out.reflection_coefficient = out.reflected_amplitude / out.incident_amplitude;
  out.conditioning = f.conditioning;
  out.residual = f.residual;
  out.wavenumber = k;
  return out;
}

void checkLayout(const char* where, const std::vector<double>& x, double k) {
  if (!(std::isfinite(k) && k > 0.0)) fail(where, "k must be finite and > 0, got " + num(k));
  const double q = separationConditioning(x, k);
  if (q > separationConditioningLimit()) {
    const double L = 2.0 * M_PI / k;
    std::ostringstream m;
    m << "gauge layout singular for L = " << L << " m: q = |mean exp(2ikx)| = " << q
      << " > " << separationConditioningLimit() << " (spacings in wavelengths:";
    for (std::size_t j = 1; j < x.size(); ++j) m << ' ' << (x[j] - x[0]) / L;
    m << "; two gauges need spacing/L mod 1/2 in [0.05, 0.45], Goda & Suzuki 1976)";
    fail(where, m.str());
  }
}

}  // namespace

SampleRange windowSamples(const UniformSeries& s, double ta, double tb) {
  if (!(std::isfinite(s.dt) && s.dt > 0.0)) fail("windowSamples", "dt must be > 0, got " + num(s.dt));
  if (!(ta < tb)) fail("windowSamples", "empty window [" + num(ta) + ", " + num(tb) + "]");
  if (s.y.size() < 2) fail("windowSamples", "fewer than two samples");
  const double tol = 1e-9;
  const double end = s.time(s.y.size() - 1);
  if (ta < s.t0 - tol * s.dt || tb > end + tol * s.dt)
    fail("windowSamples", "window [" + num(ta) + ", " + num(tb) + "] s outside the record [" +
                              num(s.t0) + ", " + num(end) + "] s");
  SampleRange r;
  r.first = std::size_t(std::max(0.0, std::ceil((ta - s.t0) / s.dt - tol)));
  r.last = std::min(s.y.size(), std::size_t(std::floor((tb - s.t0) / s.dt + tol)) + 1);
  if (r.last < r.first + 2) fail("windowSamples", "fewer than two samples in the window");
  return r;
}

std::optional<double> windowEndBefore(double ta, double tb, double t_stop, double period, double min_periods) {
  if (!(std::isfinite(period) && period > 0.0)) fail("windowEndBefore", "period must be > 0, got " + num(period));
  if (!(std::isfinite(min_periods) && min_periods > 0.0))
    fail("windowEndBefore", "min_periods must be > 0, got " + num(min_periods));
  if (!(ta < tb)) fail("windowEndBefore", "empty window [" + num(ta) + ", " + num(tb) + "]");
  if (!std::isfinite(t_stop)) fail("windowEndBefore", "stop time must be finite, got " + num(t_stop));
  const double end = std::min(tb, t_stop - period);
  if (end - ta < min_periods * period) return std::nullopt;
  return end;
}

ZeroCrossingStats zeroUpCrossing(const UniformSeries& s, double ta, double tb, double hysteresis) {
  if (!(std::isfinite(hysteresis) && hysteresis >= 0.0))
    fail("zeroUpCrossing", "hysteresis must be >= 0, got " + num(hysteresis));
  const auto w = windowSamples(s, ta, tb);
  ZeroCrossingStats out;
  double mean = 0.0, ss = 0.0;
  for (std::size_t i = w.first; i < w.last; ++i) mean += s.y[i];
  mean /= double(w.last - w.first);
  for (std::size_t i = w.first; i < w.last; ++i) ss += (s.y[i] - mean) * (s.y[i] - mean);
  out.mean_level = mean;
  const double eps = hysteresis * std::sqrt(ss / double(w.last - w.first));

  bool armed = s.y[w.first] - mean < -eps, started = false;
  double t_prev = 0.0;
  std::size_t jhi = w.first, jlo = w.first;
  for (std::size_t i = w.first + 1; i < w.last; ++i) {
    const double y0 = s.y[i - 1] - mean, y1 = s.y[i] - mean;
    if (armed && y0 <= 0.0 && y1 > 0.0) {
      const double tc = s.time(i - 1) + s.dt * (-y0) / (y1 - y0);
      if (started) {
        out.heights.push_back(refinedExtreme(s.y, jhi, mean) - refinedExtreme(s.y, jlo, mean));
        out.periods.push_back(tc - t_prev);
      }
      started = true;
      t_prev = tc;
      armed = false;
      jhi = jlo = i;
      continue;
    }
    if (y1 < -eps) armed = true;
    if (started) {
      if (s.y[i] > s.y[jhi]) jhi = i;
      if (s.y[i] < s.y[jlo]) jlo = i;
    }
  }
  out.waves = out.heights.size();
  if (out.waves == 0)
    fail("zeroUpCrossing", "fewer than two up-crossings in [" + num(ta) + ", " + num(tb) + "] s");
  for (std::size_t n = 0; n < out.waves; ++n) {
    out.mean_height += out.heights[n];
    out.mean_period += out.periods[n];
  }
  out.mean_height /= double(out.waves);
  out.mean_period /= double(out.waves);
  return out;
}

double HarmonicFit::amplitude(std::size_t n) const {
  if (n < 1 || n > z.size()) fail("HarmonicFit::amplitude", "no harmonic " + std::to_string(n));
  return std::abs(z[n - 1]);
}

double HarmonicFit::phase(std::size_t n) const {
  if (n < 1 || n > z.size()) fail("HarmonicFit::phase", "no harmonic " + std::to_string(n));
  return std::arg(z[n - 1]);
}

HarmonicFit fitHarmonics(const UniformSeries& s, double period, double ta, double tb,
                         std::size_t harmonics) {
  if (!(std::isfinite(period) && period > 0.0))
    fail("fitHarmonics", "period must be > 0, got " + num(period));
  if (harmonics < 1) fail("fitHarmonics", "harmonics must be >= 1");
  windowSamples(s, ta, tb);  // validates the window against the record
  if (period / s.dt <= double(2 * harmonics + 1))
    fail("fitHarmonics", "period " + num(period) + " s holds too few samples (dt = " + num(s.dt) +
                             " s) for " + std::to_string(harmonics) + " harmonics");
  const double m = std::floor((tb - ta) / period + 1e-9);
  if (m < 1.0)
    fail("fitHarmonics", "window [" + num(ta) + ", " + num(tb) + "] s is shorter than the period " +
                             num(period) + " s");
  HarmonicFit out;
  out.period = period;
  out.periods = std::size_t(m);
  out.t_start = ta;
  out.t_end = ta + m * period;
  const double tol = 1e-9;
  const std::size_t first = std::size_t(std::max(0.0, std::ceil((ta - s.t0) / s.dt - tol)));
  const std::size_t last =
      std::min(s.y.size(), std::size_t(std::max(0.0, std::ceil((out.t_end - s.t0) / s.dt - tol))));
  const double w = 2.0 * M_PI / period;
  const auto c = leastSquaresHarmonics(s, first, last, w, harmonics);
  if (c.empty()) fail("fitHarmonics", "singular least-squares system");
  out.mean = c[0];
  for (std::size_t n = 1; n <= harmonics; ++n) out.z.emplace_back(c[2 * n - 1], -c[2 * n]);
  double res = 0.0;
  for (std::size_t i = first; i < last; ++i) {
    const double t = s.time(i);
    double f = c[0];
    for (std::size_t n = 1; n <= harmonics; ++n)
      f += c[2 * n - 1] * std::cos(double(n) * w * t) + c[2 * n] * std::sin(double(n) * w * t);
    res += (s.y[i] - f) * (s.y[i] - f);
  }
  out.residual_rms = std::sqrt(res / double(last - first));
  return out;
}

double dominantWavePeriod(const UniformSeries& s, double ta, double tb, double pmin, double pmax) {
  if (!(pmin > 0.0 && pmin < pmax))
    fail("dominantWavePeriod", "need 0 < pmin < pmax, got " + num(pmin) + ", " + num(pmax));
  const auto w = windowSamples(s, ta, tb);
  const double duration = s.dt * double(w.last - w.first - 1);
  const double fmin = 1.0 / pmax, fmax = std::min(1.0 / pmin, 0.5 / s.dt);
  if (!(fmin < fmax)) fail("dominantWavePeriod", "period range above the Nyquist limit");
  auto power = [&](double f) {
    double e = 0.0;
    if (leastSquaresHarmonics(s, w.first, w.last, 2.0 * M_PI * f, 1, &e).empty()) return 0.0;
    return e;
  };
  const double df = 1.0 / (8.0 * duration);
  double fbest = fmin, pbest = -1.0;
  for (double f = fmin; f <= fmax + 1e-12 * fmax; f += df) {
    const double p = power(f);
    if (p > pbest) pbest = p, fbest = f;
  }
  // Golden section on [fbest - df, fbest + df] within the range.
  double a = std::max(fmin, fbest - df), b = std::min(fmax, fbest + df);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double pc = power(c), pd = power(d);
  for (int it = 0; it < 200 && (b - a) > 1e-13 * b; ++it) {
    if (pc > pd) {
      b = d, d = c, pd = pc;
      c = b - g * (b - a), pc = power(c);
    } else {
      a = c, c = d, pc = pd;
      d = a + g * (b - a), pd = power(d);
    }
  }
  return 2.0 / (a + b);
}

double wavelengthFromPhase(std::complex<double> z1, std::complex<double> z2, double distance,
                           double length_estimate) {
  if (!(std::isfinite(distance) && distance > 0.0))
    fail("wavelengthFromPhase", "distance x2 - x1 must be > 0, got " + num(distance));
  if (!(std::isfinite(length_estimate) && length_estimate > 0.0))
    fail("wavelengthFromPhase", "length estimate must be > 0, got " + num(length_estimate));
  if (std::abs(z1) == 0.0 || std::abs(z2) == 0.0)
    fail("wavelengthFromPhase", "a gauge has no first harmonic");
  const double theta = std::arg(z1 * std::conj(z2));  // k d mod 2 pi
  const double k_est = 2.0 * M_PI / length_estimate;
  const double n = std::round((k_est * distance - theta) / (2.0 * M_PI));
  const double k = (theta + 2.0 * M_PI * n) / distance;
  if (!(k > 0.0))
    fail("wavelengthFromPhase", "phase difference gives k = " + num(k) + " <= 0 (estimate " +
                                    num(length_estimate) + " m too far off?)");
  return 2.0 * M_PI / k;
}

double separationConditioning(const std::vector<double>& x, double k) {
  if (x.empty()) fail("separationConditioning", "no gauges");
  cplx s = 0.0;
  for (double xj : x) s += std::polar(1.0, 2.0 * k * xj);
  return std::abs(s) / double(x.size());
}

double separationConditioningLimit() { return std::cos(0.1 * M_PI); }

WaveSeparation godaSuzuki(double x1, std::complex<double> z1, double x2, std::complex<double> z2,
                          double k) {
  if (x1 == x2) fail("godaSuzuki", "the two gauges are at the same x = " + num(x1));
  const std::vector<double> x = {x1, x2};
  checkLayout("godaSuzuki", x, k);
  return separate(x, {z1, z2}, k);
}

WaveSeparation mansardFunke(const std::vector<double>& x,
                            const std::vector<std::complex<double>>& z, double k) {
  if (x.size() < 3) fail("mansardFunke", "needs three or more gauges, got " + std::to_string(x.size()));
  if (z.size() != x.size())
    fail("mansardFunke", std::to_string(x.size()) + " positions but " + std::to_string(z.size()) +
                             " amplitudes");
  checkLayout("mansardFunke", x, k);
  return separate(x, z, k);
}

WaveSeparation separateIncidentReflected(const std::vector<UniformSeries>& gauges,
                                         const std::vector<double>& x, double period, double k,
                                         double ta, double tb) {
  if (gauges.size() != x.size() || gauges.size() < 2)
    fail("separateIncidentReflected", "needs two or more gauges with one position each, got " +
                                          std::to_string(gauges.size()) + " records and " +
                                          std::to_string(x.size()) + " positions");
  std::vector<cplx> z;
  for (const auto& g : gauges) z.push_back(fitHarmonics(g, period, ta, tb).z[0]);
  if (x.size() == 2) return godaSuzuki(x[0], z[0], x[1], z[1], k);
  return mansardFunke(x, z, k);
}

WaveSeparation separateWithAmplitudeDispersion(const std::vector<UniformSeries>& gauges,
                                               const std::vector<double>& x, double period,
                                               const std::function<double(double)>& wavenumber_of_height,
                                               double ta, double tb) {
  double k = wavenumber_of_height(0.0);
  for (int it = 0; it < 50; ++it) {
    const WaveSeparation s = separateIncidentReflected(gauges, x, period, k, ta, tb);
    const double next = wavenumber_of_height(2.0 * s.incident_amplitude);
    if (std::abs(next - k) <= 1e-10 * k) return s;
    k = next;
  }
  throw std::runtime_error("separateWithAmplitudeDispersion: the wavenumber did not settle in 50 separations (last " +
                           num(k) + " 1/m)");
}

double transmissivity(double output_height, double input_height) {
  if (!(std::isfinite(input_height) && input_height > 0.0))
    fail("transmissivity", "input wave height must be > 0, got " + num(input_height));
  if (!(std::isfinite(output_height) && output_height >= 0.0))
    fail("transmissivity", "output wave height must be >= 0, got " + num(output_height));
  return 100.0 * output_height / input_height;
}

BoundFree separateBoundFree(const std::vector<double>& x, const std::vector<std::complex<double>>& z,
                            double k_bound, double k_free) {
  if (x.size() < 2 || z.size() != x.size())
    fail("separateBoundFree", "needs two or more gauges with one amplitude each, got " + std::to_string(x.size()) +
                                  " positions and " + std::to_string(z.size()) + " amplitudes");
  if (!(std::isfinite(k_bound) && std::isfinite(k_free) && k_bound > 0.0 && k_free > 0.0))
    fail("separateBoundFree", "wavenumbers must be finite and > 0");
  const TwoWaves f = twoWavenumbers(x, z, k_bound, k_free);
  if (f.conditioning > separationConditioningLimit())
    fail("separateBoundFree", "the gauges span too little of the beat length " +
                                  num(2.0 * M_PI / std::abs(k_free - k_bound)) + " m (conditioning " +
                                  num(f.conditioning) + ")");
  BoundFree out;
  out.bound = f.a;
  out.free = f.b;
  out.conditioning = f.conditioning;
  out.residual = f.residual;
  return out;
}

OrbitEllipse orbitEllipse(std::complex<double> X, std::complex<double> Y) {
  const double a = std::norm(X), c = std::norm(Y), b = std::real(X * std::conj(Y));
  const double det = std::real(X) * (-std::imag(Y)) - (-std::imag(X)) * std::real(Y);
  // sigma^2 = (S +- sqrt(S^2 - 4 det^2)) / 2, S = a + c the Frobenius norm^2.
  const double S = a + c, disc = std::sqrt(std::max(0.0, S * S - 4.0 * det * det));
  OrbitEllipse e;
  e.major = std::sqrt(0.5 * (S + disc));
  e.minor = std::sqrt(std::max(0.0, 0.5 * (S - disc)));
  e.ratio = e.major > 0.0 ? e.minor / e.major : 0.0;
  e.angle = 0.5 * std::atan2(2.0 * b, a - c);
  if (e.angle <= -0.5 * M_PI) e.angle += M_PI;
  return e;
}

}  // namespace mps2d::analysis
