#pragma once
// Analysis of roll-angle histories for the body-model comparison (seed
// section 3.1, Fig. 10): dominant period, amplitude, modulation, phase lag,
// RMS difference. Free functions on plain series, tested on synthetic
// signals in tests/test_roll_analysis.cpp.
#include <vector>

namespace mps2d::analysis {

struct Series {
  std::vector<double> t, y;
};

/// y resampled at t0, t0 + h, ... <= t1 by linear interpolation.
std::vector<double> resample(const Series& s, double t0, double t1, double h);

/// Period of the largest peak of the discrete Fourier amplitude of y
/// (sampled at spacing h, mean removed) over periods [pmin, pmax], refined
/// by a parabola through the peak and its neighbours.
double dominantPeriod(const std::vector<double>& y, double h, double pmin, double pmax);

/// Half the peak-to-peak range per forcing period over the samples (spacing
/// h) of the window; one value per whole period.
std::vector<double> amplitudesPerPeriod(const std::vector<double>& y, double h, double period);

/// The settled amplitude of a forced roll: the mean of the last `last` (at
/// most) of amplitudesPerPeriod's values, after the start-up has died out.
/// 0 for none (a window shorter than one period).
double settledAmplitude(const std::vector<double>& amplitudes, std::size_t last = 3);

/// (max - min)/(max + min) of the per-period amplitudes: 0 for a steady
/// oscillation, towards 1 for a beat that nearly cancels.
double modulationIndex(const std::vector<double>& amplitudes);

/// Lag (in time) of b behind a that maximises their cross-correlation, within
/// +-max_lag; positive when b lags a.
double phaseLag(const std::vector<double>& a, const std::vector<double>& b, double h, double max_lag);

/// sqrt(mean (a - b)^2) over the common length.
double rmsDifference(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace mps2d::analysis
