#pragma once
// Sampling the fluid: wave gauges (free-surface elevation at a position x)
// and pressure probes (pressure at a point (x, y)), evaluated from the
// particles at the end of a step and written as the time series columns
// gauge_NAME [m] and probe_NAME [Pa] (the flume of the seed's section 3.2,
// the dam-break wall pressure); the hull-pressure integration of the bodies
// uses the same probe.
//
// Both use a smooth kernel, the 2-D Wendland C2 function
//   W(q) = (1 - q/2)^4 (2 q + 1),  q = r / h,  0 <= q < 2,          (1)
// with h = 1.5 l0 (support 3 l0), over free fluid particles (Kind::Fluid)
// only. Its normalisation is the sum of (1) over a full square lattice of
// spacing l0, evaluated half a spacing between lattice rows and averaged
// over the horizontal offset (SurfaceKernel::lattice_sum; c of a full
// lattice is then 1 within 0.7 % at any point): the fluid
// fraction
//   c(r) = sum_j W(|r - r_j| / h) / lattice_sum                      (2)
// is 1 inside the water, 0 outside and, by reflection symmetry, exactly 1/2
// on the top face of a still lattice block (half a spacing above its top
// particles, where the water's volume l0^2 per particle ends).
//
// Gauge: the free surface at x is the highest level y at which c(x, y)
// crosses 1/2 coming down from above (scanning down in steps of l0/4 from
// the highest fluid particle within the kernel support of the vertical line,
// then bisection to 1e-4 l0). This is the mass-threshold gauge of
// DualSPHysics (GaugeSwl: the surface is where the kernel-interpolated mass
// falls below half the reference; Dominguez et al. 2022, Comp. Part. Mech.
// 9, 867-895) with the MPS lattice as the reference. It averages over a
// column about 3 l0 wide, so no single particle sets it: a lone droplet or a
// splash above the surface has c < 1/2 (one particle alone gives c = 0.25)
// and is passed over. A column without fluid reads NaN (no surface).
//
// Probe: the pressure at r is a kernel-weighted estimate from the fluid
// particles within 2h, first-order moving least squares by default
// (order = 1: P(r) from the weighted linear fit P_j ~ P0 + G.(r_j - r),
// exact for any linear pressure field, also next to the bed where the
// neighbours are all on one side), falling back to the Shepard (order 0)
// average sum W P_j / sum W when the fit's moment matrix is near singular
// (fewer than a few particles, or all in a line). A probe whose fluid
// fraction c(r) is below dry_fraction (0.1: a few particles' worth) reads 0,
// the gauge pressure of the air: a probe above the water reads 0, as a
// pressure transducer out of the water does.
//
// Cost: one pass over the particles per gauge or probe per evaluation to
// pick the column's particles, then work on those only.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "particles.hpp"

namespace mps2d {

/// The kernel (1) on the lattice of spacing l0.
struct SurfaceKernel {
  double l0 = 0.0;
  double h = 0.0;            ///< smoothing length, 1.5 l0 [m]
  double lattice_sum = 0.0;  ///< normalisation of (2)
  double support() const { return 2.0 * h; }
  double weight(double r) const;  ///< W of (1), 0 from r >= 2h on
};

/// The kernel for spacing l0 (h = h_over_l0 l0), its lattice sum computed
/// as stated above.
SurfaceKernel surfaceKernel(double l0, double h_over_l0 = 1.5);

/// c(r) of (2) over the fluid particles in `candidates` (indices into p).
double fluidFraction(const Particles& p, const std::vector<std::size_t>& candidates, const SurfaceKernel& k,
                     const Vec2& r);

/// Indices of free fluid particles with |x_j - x| < the kernel support.
std::vector<std::size_t> fluidColumn(const Particles& p, const SurfaceKernel& k, double x);

/// Free-surface level y [m] at x by the gauge method above; NaN when the
/// column holds no fluid particle.
double freeSurfaceLevel(const Particles& p, const SurfaceKernel& k, double x);

/// A wave gauge at x. The series value is the elevation eta = level - datum
/// [m]; the datum defaults to the level the gauge reads at construction
/// (the still-water level of the initial lattice), or is given.
///
/// Zeroing (gauge.NAME.zero_at): a fresh lattice settles over the first
/// tenths of a second (its top rows sink by a fraction of l0 as the pressure
/// field forms), so a datum read at t = 0 leaves the settled level a few
/// millimetres below zero for the whole run. With a zeroing time t_z the
/// datum is re-read once, at the first series row with t >= t_z (the runner
/// calls zeroIfDue before each row); until then the datum of t = 0 stands.
class WaveGauge {
 public:
  WaveGauge(std::string name, double x, SurfaceKernel k);
  const std::string& name() const { return name_; }
  double x() const { return x_; }
  double level(const Particles& p) const { return freeSurfaceLevel(p, k_, x_); }
  double elevation(const Particles& p) const { return level(p) - datum_; }
  void setDatum(double y) { datum_ = y; }
  double datum() const { return datum_; }

  /// Re-read the datum at the first row with t >= t_z (t_z >= 0).
  void setZeroTime(double t_z) { zero_at_ = t_z; }
  bool zeroes() const { return zero_at_.has_value(); }
  double zeroTime() const { return zero_at_.value_or(0.0); }
  /// The datum has been re-read (always false without a zeroing time).
  bool zeroed() const { return zeroed_; }
  /// With a zeroing time not yet passed and t >= t_z: datum <- level now.
  void zeroIfDue(const Particles& p, double t);
  /// Checkpoints: the datum and whether it has been re-read.
  void restoreZeroing(double datum, bool zeroed) {
    datum_ = datum;
    zeroed_ = zeroed;
  }

 private:
  std::string name_;
  double x_;
  SurfaceKernel k_;
  double datum_ = 0.0;
  std::optional<double> zero_at_;
  bool zeroed_ = false;
};

struct ProbeSettings {
  int order = 1;              ///< 1: linear moving least squares; 0: Shepard
  double dry_fraction = 0.1;  ///< c(r) below this reads 0
};

/// Pressure [Pa] at r by the probe method above.
double probePressure(const Particles& p, const SurfaceKernel& k, const Vec2& r, const ProbeSettings& s);
/// The same over `candidates` only (increasing indices, a superset of the
/// fluid particles within the support of r): for many probes near one
/// place, such as the faces of a hull.
double probePressure(const Particles& p, const std::vector<std::size_t>& candidates, const SurfaceKernel& k,
                     const Vec2& r, const ProbeSettings& s);

class PressureProbe {
 public:
  PressureProbe(std::string name, Vec2 r, SurfaceKernel k, ProbeSettings s = {});
  const std::string& name() const { return name_; }
  const Vec2& position() const { return r_; }
  double pressure(const Particles& p) const { return probePressure(p, k_, r_, s_); }

 private:
  std::string name_;
  Vec2 r_;
  SurfaceKernel k_;
  ProbeSettings s_;
};

}  // namespace mps2d
