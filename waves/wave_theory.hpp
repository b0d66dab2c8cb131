#pragma once
// Linear (Airy) wave theory and piston-wavemaker theory for the wave flume of
// the seed's section 3.2 (Table 1, eq 24). Pure functions of (period, depth,
// gravity); the wavemaker driver turns a target height H and period T into the
// piston motion with them, and the flume analysis checks its waves against
// them. Gravity g is always passed in (the scene's |domain.gravity_y|), never
// assumed. Every function throws std::invalid_argument on a non-finite or
// non-positive period, depth, length, height or g, naming the argument.
//
// Conventions: k wavenumber [rad/m], omega = 2 pi / T [rad/s], h still-water
// depth [m], a = H/2 amplitude, S the piston stroke (peak to peak) [m]. A
// progressive wave travelling in +x is eta = a cos(k x - omega t).
//
// References
// - Dean, R.G. & Dalrymple, R.A. (1991) Water wave mechanics for engineers and
//   scientists, World Scientific: dispersion (ch. 3), the piston wavemaker
//   (ch. 6, "Biesel" transfer function), Stokes' second order (ch. 11).
// - Fenton, J.D. (1985) A fifth-order Stokes theory for steady waves, J.
//   Waterway, Port, Coastal and Ocean Eng. 111, 216-234: the third-order
//   celerity (amplitude dispersion).
// - Fenton, J.D. & McKee, W.D. (1990) On calculating the lengths of water
//   waves, Coastal Engineering 14, 499-513: the explicit initial guess.
// - Madsen, O.S. (1971) On the generation of long waves, J. Geophys. Res. 76,
//   8672-8683: the second-order piston correction, in the form used by
//   Altomare et al. (2017, Coastal Engineering 127, 37-54) and implemented in
//   DualSPHysics' wave generator (see madsenSecondOrderAmplitude).
#include <string>

namespace mps2d::waves {

// ---------------------------------------------------------------- dispersion

/// Wavenumber k solving omega^2 = g k tanh(k h) for omega = 2 pi / period.
/// Newton's method on x tanh x = omega^2 h / g (x = k h) from the explicit
/// estimate of Fenton & McKee (1990), x0 = y / tanh(y^(3/4))^(2/3) with
/// y = omega^2 h / g (within 1.5 % for every depth), to a relative step of
/// 4 machine epsilon; 3 to 5 iterations from deep to shallow water.
double wavenumber(double period, double depth, double g);

/// Wavelength L = 2 pi / wavenumber(period, depth, g).
double wavelength(double period, double depth, double g);

/// The inverse: the period of linear waves of the given length at this depth,
/// T = 2 pi / sqrt(g k tanh(k h)) with k = 2 pi / L.
double periodFromWavelength(double length, double depth, double g);

/// Phase velocity c = omega / k.
double phaseVelocity(double period, double depth, double g);

/// n = cg / c = (1 + 2 k h / sinh(2 k h)) / 2: 1/2 in deep, 1 in shallow water.
double groupVelocityRatio(double k, double depth);

/// Group velocity cg = n c = d omega / d k.
double groupVelocity(double period, double depth, double g);

// ------------------------------------------------------------ the wavemaker

/// Linear piston-wavemaker transfer function, height over stroke (Dean &
/// Dalrymple 1991, ch. 6):  H/S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh),
/// evaluated in a form that neither overflows nor cancels: -> kh in shallow
/// water, -> 2 in deep water.
double pistonHeightToStroke(double k, double depth);

/// The stroke S (peak to peak) that makes waves of height H in linear theory:
/// S = H / pistonHeightToStroke(k, h).
double pistonStroke(double height, double period, double depth, double g);

/// Amplitude of the sin(2 omega t) term that Madsen's (1971) second-order
/// theory adds to the piston motion X(t) = (S/2) sin(omega t) so that the
/// first-order motion's free (spurious) second harmonic is not made:
///   X2 = H^2 / (32 h) (3 cosh kh / sinh^3 kh - 2 / m1),  m1 = H/S (Biesel),
/// with X(t) = (S/2) sin(omega t + d) + X2 sin(2 omega t + 2 d). This is the
/// form of Altomare et al. (2017) and of DualSPHysics' regular-wave
/// generator (both cite Madsen 1971). In shallow water it tends to the
/// displacement that carries the bound harmonic's mass flux,
/// X2 -> a2 / (2 k h) with a2 = stokesSecondHarmonicAmplitude (the test
/// checks this limit). The theory holds for Ursell numbers
/// H L^2 / h^3 < 8 pi^2 / 3 (madsenUrsellLimit).
double madsenSecondOrderAmplitude(double height, double period, double depth, double g);

/// The Ursell number H L^2 / h^3 of a wave.
double ursellNumber(double height, double length, double depth);

/// 8 pi^2 / 3: Madsen's (1971) limit of the Ursell number for his
/// second-order wavemaker theory.
double madsenUrsellLimit();

/// Estimate of the free second harmonic's amplitude that a purely
/// sinusoidal (first-order) piston makes: the amplitude that Madsen's
/// correction X2 would itself radiate as a free wave at 2 omega, by the linear
/// transfer function at the free wavenumber k2 (4 omega^2 = g k2 tanh k2 h):
/// a_free = pistonHeightToStroke(k2, h) X2, signed like X2 (the uncorrected
/// motion makes the same wave in opposite phase). Not a formula from the literature
/// but inferred from it by linearity; it neglects the evanescent modes
/// (Schaeffer 1996 gives the complete theory). In shallow water it tends to
/// the bound amplitude, so bound and free second harmonics cancel at the
/// paddle and beat along the flume (between 0 and 2 a2, with a beat length
/// 2 pi / |k2 - 2 k|).
double freeSecondHarmonicEstimate(double height, double period, double depth, double g);

/// The wavelength of a Stokes wave of first-harmonic amplitude a = height/2
/// to third order, where the celerity first depends on the amplitude
/// (amplitude dispersion): c = sqrt(g tanh(kh) / k) (1 + (ka)^2 C2), C2 =
/// (2 + 7 S^2) / (4 (1 - S)^2), S = sech 2kh (Fenton 1985, eq 19; deep
/// water C2 = 1/2, the classical c = c0 (1 + (ka)^2 / 2)), solved for k at
/// omega = 2 pi / period by bisection below the linear k. A steep wave is
/// longer than linear theory says: at H = 0.2 m, T = 1.285 s, h = 0.82 m
/// (H/L = 0.08) by 6 %.
double stokesThirdOrderWavelength(double height, double period, double depth, double g);

/// Stokes' second-order bound harmonic: eta = a cos(theta) + a2 cos(2 theta)
/// with a2 = k a^2 (3 - sigma^2) / (4 sigma^3), sigma = tanh kh (Dean &
/// Dalrymple 1991, ch. 11; = (k H^2 / 16) cosh kh (2 + cosh 2kh) / sinh^3 kh).
/// Deep water: k a^2 / 2.
double stokesSecondHarmonicAmplitude(double height, double period, double depth, double g);

// ------------------------------------------------------- the start ramp

/// Half-cosine ramp from 0 at t <= 0 to 1 at t >= duration:
/// r = (1 - cos(pi t / duration)) / 2 in between. C1: zero slope at both
/// ends, so the piston starts from rest without an impulse. duration = 0
/// gives a step (r = 1 for t > 0).
double rampFactor(double t, double duration);
/// dr/dt of rampFactor.
double rampRate(double t, double duration);

// ------------------------------------------------------- the piston motion

/// Parameters of a piston motion X(t) = r(t) [(S/2) sin(omega t) +
/// X2 sin(2 omega t)], the seed's eq 24 (x = A0 sin(2 pi t / T), A0 = S/2)
/// with a start ramp and, optionally, Madsen's second-order term.
struct PistonMotion {
  double stroke = 0.0;        ///< S, peak to peak [m]
  double second_order = 0.0;  ///< X2 [m]; 0 for the first-order motion
  double period = 1.0;        ///< T [s]
  double ramp_time = 0.0;     ///< half-cosine ramp duration [s]
};

/// The motion that makes waves of height H and period T at depth h: stroke
/// from the Biesel transfer function, X2 from Madsen when second_order, a
/// ramp of ramp_periods periods.
PistonMotion pistonMotionFor(double height, double period, double depth, double g,
                             bool second_order, double ramp_periods);

/// X(t) [m].
double pistonDisplacement(const PistonMotion& m, double t);
/// dX/dt [m/s], including the ramp's rate.
double pistonVelocity(const PistonMotion& m, double t);
/// An upper bound of |dX/dt| over all t (for the Courant condition):
/// omega (S/2 + 2 |X2|) + (S/2 + |X2|) pi / (2 ramp_time).
double pistonMaxSpeed(const PistonMotion& m);

}  // namespace mps2d::waves
