#pragma once
// The outcome classes of the stability map (studies/stability_map.cpp) and
// the stated criteria that assign them, as free functions on plain records so
// that tests/test_stability_classify.cpp checks each class on synthetic input.
//
// Classes, in the order they are decided (the first that applies wins):
//   timeout   the case's child process passed its wall-time limit and was
//             killed (a hang, or a run far slower than its siblings);
//   crash     the child died on a signal, exited with a code other than 0,
//             or left no result (it never reached the end of its run);
//   diverged  (check body_kick) the body's acceleration between two steps
//             exceeded the kick limit (default 100 g at its outermost
//             point: |dv/dt| + r |domega/dt|, r its half diagonal), before
//             any physical event: a numerical impulse (for a light body the
//             added-mass instability of the staggered coupling) that the
//             fluid's health checks did not catch; the run is stopped there.
//             It is tested first so that a body thrown out of the water by
//             such a kick is not counted as a physical capsize;
//   capsized  |body angle| exceeded the capsize limit (default 90 degrees)
//             at some step: physical, the run is stopped there;
//   left_tank the body's centre left the tank's inner box (moving with the
//             tank, x offset A sin(2 pi t / T), eq 24): physical;
//   diverged  the run stopped with a diagnostic (a health check of
//             core/simulation.cpp or an integrator/body failure); `check`
//             is the run's failure identifier (core/simulation.hpp,
//             FailureCheck: non_finite, energy_jump, pressure_solve, dt_min,
//             courant, particle_escaped, integrator, other), `end_time` the
//             failure's time; a run whose results could not be written
//             (output_write) is a crash, not a divergence;
//   stable    the run reached its end time with none of the above.
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace mps2d::stability {

enum class Outcome { Stable, Diverged, Capsized, LeftTank, Timeout, Crash };
const char* outcomeName(Outcome o);

/// The body's state after one step.
struct TrackPoint {
  double t = 0, x = 0, y = 0, angle = 0;  ///< [s], centre [m], [rad]
  double vx = 0, vy = 0, omega = 0;       ///< [m/s], [rad/s]
};

/// The tank's inner box at rest and its horizontal motion (eq 24).
struct TankBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< [m]
  double amplitude = 0, period = 1;       ///< [m], [s]
  double offset(double t) const;          ///< x displacement at t [m]
};

struct Limits {
  double capsize_deg = 90.0;  ///< |angle| beyond this is a capsize
  double kick_accel = 981.0;  ///< [m/s^2] a larger acceleration between steps is a kick (100 g)
  double radius = 0.0;        ///< [m] the body's half diagonal (reach of the angular acceleration)
};

/// The acceleration of the body's outermost point between two track points
/// |dv| / dt + r |domega| / dt [m/s^2]; 0 when dt <= 0.
double accelerationBetween(const TrackPoint& a, const TrackPoint& b, double radius);

/// The kick between two consecutive track points, if any: diverged,
/// check body_kick.
std::optional<std::string> kickBetween(const TrackPoint& a, const TrackPoint& b, const Limits& lim);

struct PhysicalEvent {
  Outcome outcome = Outcome::Capsized;  ///< Capsized or LeftTank
  std::string check;                    ///< "capsize" or "centre_outside_tank"
  std::string detail;                   ///< the numbers
};

/// The physical event at this point, if any (capsize is tested first).
std::optional<PhysicalEvent> physicalEvent(const TrackPoint& p, const TankBox& tank, const Limits& lim);

/// The outcome of a run stopped by the failure check `check` (a
/// FailureCheck identifier, core/simulation.hpp): Diverged for the health
/// checks, the integrator and a caller's own stop (other), Crash for
/// output_write; nullopt for a string that is no identifier.
std::optional<Outcome> outcomeOfCheck(const std::string& check);

/// Fallback for a result.txt written before runs recorded their failure
/// check (CaseRecord::failure_check empty): the check and time read back
/// from the failure message's wording ("at t = X s" and the phrases of
/// core/simulation.cpp and app/runner.cpp as they were worded then). New
/// results never take this path; a rewording of a message does not reach
/// the classification.
struct Diagnostic {
  std::string check;
  double time = std::numeric_limits<double>::quiet_NaN();
};
Diagnostic parseDiagnostic(const std::string& message);

/// How the child process ended, as its supervisor saw it.
enum class ProcessEnd { Exited, Signaled, TimedOut };

/// Everything known about one case after it ran.
struct CaseRecord {
  ProcessEnd end = ProcessEnd::Exited;
  int exit_code = 0, signal = 0;
  double time_limit_s = 0;
  bool have_result = false;  ///< the child wrote its result
  bool completed = false;    ///< the run reached end_time
  std::string failure;       ///< the run's diagnostic, empty when completed
  std::string failure_check; ///< its FailureCheck identifier (empty: an old result, see parseDiagnostic)
  double failure_time = std::numeric_limits<double>::quiet_NaN();  ///< its time [s]
  double sim_time = 0;       ///< where the run stopped [s]
  double end_time = 0;       ///< the end time asked for [s]
  std::vector<TrackPoint> track;
};

struct Classification {
  Outcome outcome = Outcome::Crash;
  std::string check;  ///< what fired ("" for stable)
  double end_time = std::numeric_limits<double>::quiet_NaN();  ///< when the run ended or the event happened [s]
  double max_abs_angle_deg = std::numeric_limits<double>::quiet_NaN();  ///< over the track up to end_time
  double max_accel = std::numeric_limits<double>::quiet_NaN();  ///< largest accelerationBetween over the track [m/s^2]
  std::string detail;  ///< the message or the numbers
};

Classification classify(const CaseRecord& r, const TankBox& tank, const Limits& lim);

}  // namespace mps2d::stability
