#include "wave_theory.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mps2d::waves {

namespace {

void requirePositive(const char* what, const char* name, double v) {
  if (!(std::isfinite(v) && v > 0.0)) {
    std::ostringstream m;
    m << what << ": " << name << " must be finite and > 0, got " << v;
    throw std::invalid_argument(m.str());
  }
}

// Solves x tanh x = y for x > 0 (y > 0).
double solveDispersion(double y) {
  // Fenton & McKee (1990): within 1.5 % everywhere, exact in both limits.
  double x = y / std::pow(std::tanh(std::pow(y, 0.75)), 2.0 / 3.0);
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (int it = 0; it < 50; ++it) {
    const double th = std::tanh(x);
    // d/dx (x tanh x) = tanh x + x sech^2 x; 1/cosh^2 underflows to 0 in deep
    // water, where the derivative is 1.
    const double ch = std::cosh(x);
    const double f = x * th - y;
    const double df = th + x / (ch * ch);
    const double dx = f / df;
    x -= dx;
    if (std::abs(dx) <= 4.0 * eps * x) return x;
  }
  std::ostringstream m;
  m << "wavenumber: Newton did not converge for omega^2 h / g = " << y;
  throw std::runtime_error(m.str());
}

}  // namespace

double wavenumber(double period, double depth, double g) {
  requirePositive("wavenumber", "period", period);
  requirePositive("wavenumber", "depth", depth);
  requirePositive("wavenumber", "g", g);
  const double omega = 2.0 * M_PI / period;
  return solveDispersion(omega * omega * depth / g) / depth;
}

double wavelength(double period, double depth, double g) {
  return 2.0 * M_PI / wavenumber(period, depth, g);
}

double stokesThirdOrderWavelength(double height, double period, double depth, double g) {
  requirePositive("stokesThirdOrderWavelength", "height", height);
  const double k_lin = wavenumber(period, depth, g), omega = 2.0 * M_PI / period, a = 0.5 * height;
  // omega(k) = k c(k) grows with k for the waves of interest; the amplitude
  // term raises c, so the root lies below the linear k.
  auto excess = [&](double k) {
    const double S = 1.0 / std::cosh(2.0 * k * depth);
    const double C2 = (2.0 + 7.0 * S * S) / (4.0 * (1.0 - S) * (1.0 - S));
    return k * std::sqrt(g * std::tanh(k * depth) / k) * (1.0 + k * k * a * a * C2) - omega;
  };
  double lo = 0.25 * k_lin, hi = k_lin;
  if (!(excess(lo) < 0.0))
    throw std::invalid_argument("stokesThirdOrderWavelength: no root (the wave is far too steep for Stokes' third order)");
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) < 0.0 ? lo : hi) = mid;
  }
  return 2.0 * M_PI / (0.5 * (lo + hi));
}

double periodFromWavelength(double length, double depth, double g) {
  requirePositive("periodFromWavelength", "length", length);
  requirePositive("periodFromWavelength", "depth", depth);
  requirePositive("periodFromWavelength", "g", g);
  const double k = 2.0 * M_PI / length;
  return 2.0 * M_PI / std::sqrt(g * k * std::tanh(k * depth));
}

double phaseVelocity(double period, double depth, double g) {
  return 2.0 * M_PI / period / wavenumber(period, depth, g);
}

double groupVelocityRatio(double k, double depth) {
  requirePositive("groupVelocityRatio", "k", k);
  requirePositive("groupVelocityRatio", "depth", depth);
  const double x2 = 2.0 * k * depth;
  // sinh overflows to inf in deep water, where the ratio x2/sinh is 0.
  return 0.5 * (1.0 + x2 / std::sinh(x2));
}

double groupVelocity(double period, double depth, double g) {
  const double k = wavenumber(period, depth, g);
  return groupVelocityRatio(k, depth) * 2.0 * M_PI / period / k;
}

double pistonHeightToStroke(double k, double depth) {
  requirePositive("pistonHeightToStroke", "k", k);
  requirePositive("pistonHeightToStroke", "depth", depth);
  const double x = k * depth;
  // 2 (cosh 2x - 1) / (sinh 2x + 2x), numerator and denominator multiplied
  // by 2 exp(-2x): 2 (1 - e^-2x)^2 / (1 - e^-4x + 4x e^-2x). expm1 keeps the
  // shallow-water differences exact, the exponentials cannot overflow.
  const double a = -std::expm1(-2.0 * x);
  const double b = -std::expm1(-4.0 * x);
  return 2.0 * a * a / (b + 4.0 * x * std::exp(-2.0 * x));
}

double pistonStroke(double height, double period, double depth, double g) {
  requirePositive("pistonStroke", "height", height);
  return height / pistonHeightToStroke(wavenumber(period, depth, g), depth);
}

double madsenSecondOrderAmplitude(double height, double period, double depth, double g) {
  requirePositive("madsenSecondOrderAmplitude", "height", height);
  const double k = wavenumber(period, depth, g);
  const double x = k * depth;
  const double m1 = pistonHeightToStroke(k, depth);
  const double sh = std::sinh(x);
  // cosh x / sinh^3 x, written as coth x / sinh^2 x so that it stays finite
  // (tends to 0) in deep water.
  const double c = 1.0 / (std::tanh(x) * sh * sh);
  return height * height / (32.0 * depth) * (3.0 * c - 2.0 / m1);
}

double ursellNumber(double height, double length, double depth) {
  requirePositive("ursellNumber", "height", height);
  requirePositive("ursellNumber", "length", length);
  requirePositive("ursellNumber", "depth", depth);
  return height * length * length / (depth * depth * depth);
}

double madsenUrsellLimit() { return 8.0 * M_PI * M_PI / 3.0; }

double freeSecondHarmonicEstimate(double height, double period, double depth, double g) {
  const double k2 = wavenumber(0.5 * period, depth, g);
  return pistonHeightToStroke(k2, depth) * madsenSecondOrderAmplitude(height, period, depth, g);
}

double stokesSecondHarmonicAmplitude(double height, double period, double depth, double g) {
  requirePositive("stokesSecondHarmonicAmplitude", "height", height);
  const double k = wavenumber(period, depth, g);
  const double a = 0.5 * height;
  const double s = std::tanh(k * depth);
  return k * a * a * (3.0 - s * s) / (4.0 * s * s * s);
}

double rampFactor(double t, double duration) {
  if (!(std::isfinite(duration) && duration >= 0.0))
    throw std::invalid_argument("rampFactor: duration must be finite and >= 0, got " +
                                std::to_string(duration));
  if (t <= 0.0) return 0.0;
  if (t >= duration) return 1.0;
  return 0.5 * (1.0 - std::cos(M_PI * t / duration));
}

double rampRate(double t, double duration) {
  if (!(std::isfinite(duration) && duration >= 0.0))
    throw std::invalid_argument("rampRate: duration must be finite and >= 0, got " +
                                std::to_string(duration));
  if (t <= 0.0 || t >= duration) return 0.0;
  return 0.5 * M_PI / duration * std::sin(M_PI * t / duration);
}

PistonMotion pistonMotionFor(double height, double period, double depth, double g,
                             bool second_order, double ramp_periods) {
  if (!(std::isfinite(ramp_periods) && ramp_periods >= 0.0))
    throw std::invalid_argument("pistonMotionFor: ramp_periods must be finite and >= 0, got " +
                                std::to_string(ramp_periods));
  PistonMotion m;
  m.stroke = pistonStroke(height, period, depth, g);
  m.second_order = second_order ? madsenSecondOrderAmplitude(height, period, depth, g) : 0.0;
  m.period = period;
  m.ramp_time = ramp_periods * period;
  return m;
}

double pistonDisplacement(const PistonMotion& m, double t) {
  const double w = 2.0 * M_PI / m.period;
  const double x0 = 0.5 * m.stroke * std::sin(w * t) + m.second_order * std::sin(2.0 * w * t);
  return rampFactor(t, m.ramp_time) * x0;
}

double pistonVelocity(const PistonMotion& m, double t) {
  const double w = 2.0 * M_PI / m.period;
  const double x0 = 0.5 * m.stroke * std::sin(w * t) + m.second_order * std::sin(2.0 * w * t);
  const double v0 =
      w * (0.5 * m.stroke * std::cos(w * t) + 2.0 * m.second_order * std::cos(2.0 * w * t));
  return rampRate(t, m.ramp_time) * x0 + rampFactor(t, m.ramp_time) * v0;
}

double pistonMaxSpeed(const PistonMotion& m) {
  const double w = 2.0 * M_PI / m.period;
  const double a = 0.5 * std::abs(m.stroke), b = std::abs(m.second_order);
  const double ramp = m.ramp_time > 0.0 ? 0.5 * M_PI / m.ramp_time : 0.0;
  return w * (a + 2.0 * b) + ramp * (a + b);
}

}  // namespace mps2d::waves
