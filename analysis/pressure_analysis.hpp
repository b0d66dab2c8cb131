#pragma once
// Analysis for the pressure-scheme benchmark: the impact figures
// of a wall-pressure record, the free-sloshing mode and its decay, and the
// noise of a held body's force. Free functions on plain series, tested on
// synthetic signals in tests/test_pressure_analysis.cpp.
#include <string>
#include <vector>

#include "analysis/roll_analysis.hpp"

namespace mps2d::analysis {

/// Figures of a dam-break wall-pressure record in the experiment's scaling
/// (t* = t sqrt(g/H), P* = p/(rho g H)), as Lobovsky et al. (2014) report
/// them for their sensor 1.
struct ImpactFigures {
  double arrival = 0;       ///< first t* with P* > 0.05 (NaN if never)
  double peak = 0;          ///< largest P* before t* = 4 (the first impact)
  double t_peak = 0;        ///< its t*
  double level = 0;         ///< mean P* over t* in [3.5, 5]: the water piled against the wall
  double low_fraction = 0;  ///< share of samples with P* < 0.02 from arrival + 0.1 to t* = 6
  /// Largest mean of P* over a window kImpactWindow wide that ends before
  /// t* = 4: the first impact as a load that lasts, which a one-step spike
  /// cannot set on its own (a 0.4 ms step is t* 0.0023).
  double window_peak = 0;
  double impulse = 0;  ///< integral of P* dt* from the arrival over kImpulseSpan (trapezoids)
  /// Mean P* from kImpactWindow to kAfterImpactEnd after the arrival (3.5 to
  /// 17 ms at H = 0.3 m): the wall's load once the first impact's spike is
  /// past, which converges with l0 where the spike does not (docs/pressure.md).
  double after_impact = 0;
};
/// The window of ImpactFigures::window_peak, t* = 0.02 (3.5 ms at H = 0.3 m).
constexpr double kImpactWindow = 0.02;
/// The span of ImpactFigures::impulse, t* = 0.5 (87 ms): the first impact and
/// the run-up's load after it, before the wave falls back (Lobovsky et al.'s
/// record stays near 2 rho g H for about that long).
constexpr double kImpulseSpan = 0.5;
/// The end of ImpactFigures::after_impact's window, t* = 0.1 after the arrival.
constexpr double kAfterImpactEnd = 0.1;
ImpactFigures impactFigures(const Series& pstar);

/// The median of the finite values of v (the mean of the middle two for an
/// even count); NaN when none is finite. bench_fluid's medians use it too.
double median(std::vector<double> v);

/// The two numeric columns of a whitespace table ('#' lines skipped); empty
/// when the file cannot be read.
Series readTwoColumns(const std::string& path);

/// Least-squares amplitudes of the standing-wave modes cos(n pi x / L),
/// n = 0 .. modes, from surface levels eta at the points x of a tank of
/// length L (n = 0 is the mean level). Needs more points than modes + 1.
std::vector<double> standingModes(const std::vector<double>& x, const std::vector<double>& eta, double L, int modes);

/// A decaying oscillation a(t) about zero: its period from the zero
/// up-crossings, and its damping ratio from the half-cycle extrema,
/// ln|a_k| = c - zeta omega t_k fitted by least squares (omega = 2 pi / T;
/// zeta small). Only the first `cycles` periods after t0 are used.
struct DecayFit {
  double period = 0;        ///< mean spacing of the up-crossings [s] (NaN with fewer than two)
  double damping_ratio = 0; ///< zeta (NaN with fewer than three extrema)
  double first = 0;         ///< |a| of the first extremum used
  double ratio = 0;         ///< |a| of the last extremum used over the first
  int extrema = 0;          ///< half-cycle extrema used
};
DecayFit decayFit(const Series& a, double t0, double cycles);

/// Mean and standard deviation of y over (t0, t1], each sample weighted by
/// the step that ends at it (a run's steps need not be equal), and the
/// largest |y - reference| there; all three NaN without a sample there.
struct WindowStats {
  double mean = 0, std = 0, max_dev = 0;
  std::size_t samples = 0;
};
WindowStats windowStats(const Series& s, double t0, double t1, double reference);

/// First-order low-pass of time constant tau > 0, dz/dt = (y - z) / tau,
/// exact for a y that is constant over each step (z_i = z_{i-1} + (1 -
/// exp(-dt/tau)) (y_i - z_{i-1}), z_0 = y_0). It attenuates a frequency f by
/// 1 / sqrt(1 + (2 pi f tau)^2) and lags it by atan(2 pi f tau). Applied to a
/// recorded series after the run, it changes nothing the body felt.
Series lowPass(const Series& s, double tau);

}  // namespace mps2d::analysis
