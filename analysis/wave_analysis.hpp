#pragma once
// Analysis of free-surface elevation records from wave gauges, for the wave
// flume of the seed's section 3.2: wave height and period by zero
// up-crossing, harmonic amplitudes and phases by least squares over whole
// periods, the dominant period, the wavelength from the phase between two
// gauges, incident/reflected separation (Goda & Suzuki 1976 with two gauges,
// Mansard & Funke 1980 with three or more) and the transmissivity of eq 25.
// Free functions on uniformly sampled records (use resample() of
// roll_analysis.hpp for the solver's variable-step series), tested on
// synthetic signals with known answers in tests/test_wave_analysis.cpp.
//
// Phase convention: a harmonic component at angular frequency omega is
// eta(t) = Re{z e^{i omega t}} = |z| cos(omega t + arg z), t the record's
// absolute time, so records of different gauges over the same window
// compare directly. A wave of amplitude a travelling in +x,
// a cos(k x - omega t + e), has z(x) = a e^{-i e} e^{-i k x}.
//
// References
// - Goda, Y. & Suzuki, Y. (1976) Estimation of incident and reflected waves
//   in random wave experiments, Proc. 15th Coastal Eng. Conf., ASCE, 828-845.
// - Mansard, E.P.D. & Funke, E.R. (1980) The measurement of incident and
//   reflected spectra using a least squares method, Proc. 17th Coastal Eng.
//   Conf., ASCE, 154-172.
#include <complex>
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

namespace mps2d::analysis {

/// A uniformly sampled record: y[i] is the value at t0 + i dt.
struct UniformSeries {
  double t0 = 0.0;
  double dt = 0.0;
  std::vector<double> y;
  double time(std::size_t i) const { return t0 + dt * double(i); }
};

/// Samples [first, last) of s with ta <= t <= tb (to 1e-9 dt). Throws
/// std::invalid_argument when dt <= 0, ta >= tb, or the window holds fewer
/// than two samples of the record.
struct SampleRange {
  std::size_t first = 0, last = 0;
};
SampleRange windowSamples(const UniformSeries& s, double ta, double tb);

// ------------------------------------------------- a record cut short

/// The end of the analysis window [ta, tb] of a record that stops early,
/// at t_stop (a run that failed there): min(tb, t_stop - period), one
/// period before the stop so that the failure's onset (a blow-up grows
/// over the steps before it) is left out; nullopt when that leaves less
/// than min_periods periods after ta (nothing worth analysing: a mean
/// zero-crossing height needs complete waves). Throws
/// std::invalid_argument when period or min_periods is not > 0, ta >= tb
/// or t_stop is not finite.
std::optional<double> windowEndBefore(double ta, double tb, double t_stop, double period,
                                      double min_periods = 2.0);

// ------------------------------------------------------------ zero crossing

struct ZeroCrossingStats {
  std::size_t waves = 0;       ///< complete waves (between consecutive up-crossings)
  double mean_height = 0.0;    ///< mean crest-to-trough height H [m]
  double mean_period = 0.0;    ///< mean up-crossing period [s]
  double mean_level = 0.0;     ///< the window's mean, the zero line
  std::vector<double> heights, periods;  ///< per wave
};

/// Zero up-crossing analysis of the window [ta, tb]. The zero line is the
/// window's mean; an up-crossing is where the signal passes upward through
/// it, the time found by linear interpolation between samples. A crossing
/// only counts once the signal has been below -hysteresis x RMS since the
/// last counted one, so noise near the zero line does not split waves.
/// Each wave's height is its highest crest minus its lowest trough, each
/// refined by the parabola through the extreme sample and its neighbours
/// (the sampled extremes underestimate H by ~(omega dt)^2 / 8 otherwise).
/// Only complete waves count, so the window need not hold whole periods.
/// Throws when it holds fewer than two up-crossings (less than one wave).
ZeroCrossingStats zeroUpCrossing(const UniformSeries& s, double ta, double tb,
                                 double hysteresis = 0.1);

// ------------------------------------------------------- harmonic analysis

struct HarmonicFit {
  double period = 0.0;   ///< the fundamental period T
  double t_start = 0.0;  ///< the window used: [t_start, t_end), whole periods
  double t_end = 0.0;
  std::size_t periods = 0;  ///< whole periods in it
  double mean = 0.0;        ///< the fitted mean level
  /// z[n - 1]: complex amplitude of the n-th harmonic (angular frequency
  /// n 2 pi / T), eta ~ mean + sum_n Re{z_n e^{i n omega t}}.
  std::vector<std::complex<double>> z;
  double residual_rms = 0.0;  ///< RMS of the signal minus the fit
  double amplitude(std::size_t n = 1) const;  ///< |z_n|
  double phase(std::size_t n = 1) const;      ///< arg z_n [rad]
};

/// Least-squares fit of mean + harmonics 1..harmonics of the period T to the
/// samples of [ta, ta + m T), m the number of whole periods in [ta, tb]. Over
/// whole periods the harmonics are (nearly) orthogonal, so the first
/// harmonic is the Fourier coefficient; fitting the higher harmonics too
/// makes it exactly independent of them (a Stokes wave's bound second
/// harmonic does not change the first). Throws when [ta, tb] is shorter
/// than one period or holds fewer than 2 harmonics + 2 samples per period.
HarmonicFit fitHarmonics(const UniformSeries& s, double period, double ta, double tb,
                         std::size_t harmonics = 3);

/// The period in [pmin, pmax] of the sinusoid that best fits the window
/// (mean removed) in least squares: the peak of the least-squares
/// periodogram on a grid 8 times finer than the record's resolution
/// 1 / (tb - ta), refined by golden-section search. Exact for a pure
/// sinusoid, whatever the number of periods in the window.
double dominantWavePeriod(const UniformSeries& s, double ta, double tb, double pmin, double pmax);

// -------------------------------------------------------------- wavelength

/// Wavelength of a progressive wave in +x from the complex first-harmonic
/// amplitudes z1, z2 at two gauges a distance d = x2 - x1 apart:
/// arg(z1 conj z2) = k d (mod 2 pi); the branch is the one nearest to the
/// estimate (e.g. linear dispersion), so d may exceed L as long as the
/// estimate is within half a wavelength over d: |k_est - k| d < pi. A
/// reflected wave biases it (the phase of a partial standing wave is not
/// linear in x): use gauges in front of an absorber, or separate first.
double wavelengthFromPhase(std::complex<double> z1, std::complex<double> z2, double distance,
                           double length_estimate);

// ------------------------------------------------- incident and reflected

struct WaveSeparation {
  std::complex<double> incident;   ///< complex amplitude at x = 0 of the +x wave
  std::complex<double> reflected;  ///< complex amplitude at x = 0 of the -x wave
  double incident_amplitude = 0.0;
  double reflected_amplitude = 0.0;
  double reflection_coefficient = 0.0;  ///< Kr = reflected / incident amplitude
  double conditioning = 0.0;            ///< separationConditioning of the gauges
  double residual = 0.0;  ///< RMS misfit of the gauges' amplitudes (0 with two)
  double wavenumber = 0.0;  ///< k the separation assumed [1/m]
};

/// q = |mean_j exp(2 i k x_j)| over the gauges: 0 for the best layout, 1 when
/// every spacing is a multiple of L/2 (the separation is then singular;
/// the noise in the result grows like 1/(1 - q)). For two gauges q =
/// |cos(k d)|.
double separationConditioning(const std::vector<double>& x, double k);

/// cos(pi/10) = 0.951: the largest q accepted. For two gauges it is Goda &
/// Suzuki's (1976) range of spacings, 0.05 < d/L < 0.45 (repeated every
/// half wavelength: d/L mod 1/2 in [0.05, 0.45]).
double separationConditioningLimit();

/// Goda & Suzuki (1976): incident and reflected complex amplitudes from the
/// first harmonics z1, z2 at two gauges x1, x2 (exact solve of
/// z_j = A_I e^{-i k x_j} + A_R e^{i k x_j}). Throws std::invalid_argument,
/// naming the spacing in wavelengths, when the spacing is outside the valid
/// range above (singular at d = n L / 2).
WaveSeparation godaSuzuki(double x1, std::complex<double> z1, double x2, std::complex<double> z2,
                          double k);

/// Mansard & Funke (1980): the least-squares solution of the same equations
/// for three or more gauges. Their recommended layout for three gauges:
/// x12 = L/10, L/6 < x13 < L/3, x13 not L/5 nor 3L/10. Throws when fewer
/// than three gauges are given or the layout's q exceeds the limit.
WaveSeparation mansardFunke(const std::vector<double>& x,
                            const std::vector<std::complex<double>>& z, double k);

/// Separation straight from gauge records: the first harmonic of each gauge
/// by fitHarmonics over [ta, tb], then godaSuzuki (two gauges) or
/// mansardFunke (three or more).
WaveSeparation separateIncidentReflected(const std::vector<UniformSeries>& gauges,
                                         const std::vector<double>& x, double period, double k,
                                         double ta, double tb);

/// separateIncidentReflected with the wavenumber of the incident wave's own
/// height (amplitude dispersion): k = wavenumber_of_height(H) with H twice
/// the incident amplitude of the previous separation, from H = 0 (the
/// linear limit), until k changes by less than 1e-10 of itself (at most 50
/// separations; std::runtime_error if it has not settled). A steep wave is
/// longer than linear theory says (Stokes' third order: 5.5 % for H/L =
/// 0.08 at kh = 2.1), and the separation of incident and reflected waves
/// reads the phase mismatch between gauges as reflection (docs/flume.md:
/// 0.052 from linear k where the wave's own k gives 0.019).
WaveSeparation separateWithAmplitudeDispersion(const std::vector<UniformSeries>& gauges,
                                               const std::vector<double>& x, double period,
                                               const std::function<double(double)>& wavenumber_of_height,
                                               double ta, double tb);

// ------------------------------------------- bound and free harmonics

/// Two progressive components of one harmonic, both travelling in +x: the
/// bound one (locked to the primary wave, wavenumber n k) and the free one
/// (wavenumber from linear dispersion at n omega), as complex amplitudes at
/// x = 0 in the convention above.
struct BoundFree {
  std::complex<double> bound, free;
  double conditioning = 0.0;  ///< |mean_j e^{i (k_free - k_bound) x_j}|: 1 when the gauges cannot tell them apart
  double residual = 0.0;      ///< RMS misfit of the gauges' amplitudes
};
/// Least squares over the gauges of z_j = B e^{-i k_bound x_j} + F e^{-i
/// k_free x_j} (z_j the harmonic's complex amplitude at gauge j, e.g.
/// fitHarmonics(...).z[1] for the second). A piston's first-order motion
/// makes a free second harmonic besides the bound one (Madsen 1971); the
/// two beat with length 2 pi / |k_free - k_bound| along the flume, which is
/// what separates them: the gauges should span a good part of a beat.
/// Throws when fewer than two gauges are given or the conditioning exceeds
/// separationConditioningLimit(). Reflected components are ignored (a few
/// per cent in front of an absorber).
BoundFree separateBoundFree(const std::vector<double>& x, const std::vector<std::complex<double>>& z,
                            double k_bound, double k_free);

// ------------------------------------------------------- a body's orbit

/// The ellipse a point traces when its two coordinates oscillate with the
/// complex first-harmonic amplitudes X and Y (x = Re{X e^{i w t}}, y =
/// Re{Y e^{i w t}}, the convention above).
struct OrbitEllipse {
  double major = 0.0;  ///< semi-major axis
  double minor = 0.0;  ///< semi-minor axis
  double ratio = 0.0;  ///< minor / major: 0 along a line, 1 on a circle
  double angle = 0.0;  ///< of the major axis from +x [rad], in (-pi/2, pi/2]
};
/// The semi-axes are the singular values of [[Re X, -Im X], [Re Y, -Im Y]]
/// (the map from the unit circle (cos wt, sin wt) to the orbit); the major
/// axis is the eigenvector of that matrix times its transpose,
/// [[|X|^2, Re X conj Y], [Re X conj Y, |Y|^2]]. ratio = 0 when X = Y = 0.
OrbitEllipse orbitEllipse(std::complex<double> X, std::complex<double> Y);

// ------------------------------------------------------------ eq 25

/// Transmissivity (%) = output wave height / input wave height x 100, the
/// input being the height without the body (seed eq 25).
double transmissivity(double output_height, double input_height);

}  // namespace mps2d::analysis
