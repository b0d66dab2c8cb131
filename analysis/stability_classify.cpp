#include "analysis/stability_classify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/simulation.hpp"

namespace mps2d::stability {

const char* outcomeName(Outcome o) {
  switch (o) {
    case Outcome::Stable: return "stable";
    case Outcome::Diverged: return "diverged";
    case Outcome::Capsized: return "capsized";
    case Outcome::LeftTank: return "left_tank";
    case Outcome::Timeout: return "timeout";
    case Outcome::Crash: return "crash";
  }
  return "?";
}

double TankBox::offset(double t) const {
  return period > 0 ? amplitude * std::sin(2.0 * M_PI * t / period) : 0.0;
}

namespace {
std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}
}  // namespace

std::optional<PhysicalEvent> physicalEvent(const TrackPoint& p, const TankBox& tank, const Limits& lim) {
  const double deg = std::abs(p.angle) * 180.0 / M_PI;
  if (deg > lim.capsize_deg)
    return PhysicalEvent{Outcome::Capsized, "capsize",
                         fmt("|angle| = %.4g deg > %.4g deg at t = %.6g s", deg, lim.capsize_deg, p.t)};
  const double dx = tank.offset(p.t);
  const double x0 = tank.x0 + dx, x1 = tank.x1 + dx;
  // A non-finite centre is not "outside": the non-finite check reports it.
  if (p.x < x0 || p.x > x1 || p.y < tank.y0 || p.y > tank.y1)
    return PhysicalEvent{Outcome::LeftTank, "centre_outside_tank",
                         fmt("centre (%.4g, %.4g) m outside the tank [%.4g, %.4g] x ", p.x, p.y, x0, x1) +
                             fmt("[%.4g, %.4g] m at t = %.6g s", tank.y0, tank.y1, p.t)};
  return std::nullopt;
}

double accelerationBetween(const TrackPoint& a, const TrackPoint& b, double radius) {
  const double dt = b.t - a.t;
  if (!(dt > 0)) return 0.0;
  return (std::hypot(b.vx - a.vx, b.vy - a.vy) + radius * std::abs(b.omega - a.omega)) / dt;
}

std::optional<std::string> kickBetween(const TrackPoint& a, const TrackPoint& b, const Limits& lim) {
  const double acc = accelerationBetween(a, b, lim.radius);
  if (!(acc > lim.kick_accel)) return std::nullopt;  // NaN: the non-finite check's
  return fmt("the body accelerated at %.4g m/s^2 (%.3g g) between t = %.6g and %.6g s", acc, acc / 9.81, a.t, b.t) +
         fmt(", above the kick limit %.4g m/s^2", lim.kick_accel);
}

std::optional<Outcome> outcomeOfCheck(const std::string& check) {
  FailureCheck c;
  if (!failureCheckFromName(check, c)) return std::nullopt;
  switch (c) {  // no default: a new FailureCheck must be given its outcome here
    case FailureCheck::NonFinite:
    case FailureCheck::EnergyJump:
    case FailureCheck::PressureSolve:
    case FailureCheck::DtMin:
    case FailureCheck::Courant:
    case FailureCheck::ParticleEscaped:
    case FailureCheck::Integrator:
    case FailureCheck::Other: return Outcome::Diverged;
    case FailureCheck::OutputWrite: return Outcome::Crash;  // the simulation was sound; its record is not whole
  }
  return std::nullopt;
}

Diagnostic parseDiagnostic(const std::string& m) {
  Diagnostic d;
  const auto at = m.find("at t = ");
  if (at != std::string::npos) {
    const char* s = m.c_str() + at + 7;
    char* e = nullptr;
    const double t = std::strtod(s, &e);
    if (e != s) d.time = t;
  }
  auto has = [&](const char* w) { return m.find(w) != std::string::npos; };
  // The health checks' own wording (core/simulation.cpp); anything else with
  // the runner's "at t = T s (step N): " prefix and no ", dt = " (which only
  // checkHealth writes) is an exception from a body or its integrator.
  if (has("non-finite"))
    d.check = "non_finite";
  else if (has("mechanical energy"))
    d.check = "energy_jump";
  else if (has("pressure solve (eq 9) did not converge"))
    d.check = "pressure_solve";
  else if (has("fell below time.dt_min"))
    d.check = "dt_min";
  else if (has("health.max_courant"))
    d.check = "courant";
  else if (has("escaped the domain"))
    d.check = "particle_escaped";
  else if (at != std::string::npos && has(" (step ") && !has(", dt = "))
    d.check = "integrator";
  else
    d.check = "other";
  return d;
}

Classification classify(const CaseRecord& r, const TankBox& tank, const Limits& lim) {
  Classification c;
  // The maximum |angle| up to the end (a track ends where the run ended).
  auto maxAngle = [&](double until) {
    double a = std::numeric_limits<double>::quiet_NaN();
    for (const auto& p : r.track)
      if (p.t <= until && std::isfinite(p.angle)) a = std::isnan(a) ? std::abs(p.angle) : std::max(a, std::abs(p.angle));
    return a * 180.0 / M_PI;
  };
  const double last_t = r.track.empty() ? std::numeric_limits<double>::quiet_NaN() : r.track.back().t;
  if (r.end == ProcessEnd::TimedOut) {
    c.outcome = Outcome::Timeout;
    c.check = "wall_time_limit";
    c.end_time = last_t;
    c.detail = fmt("killed after the wall-time limit of %g s", r.time_limit_s);
  } else if (r.end == ProcessEnd::Signaled) {
    c.outcome = Outcome::Crash;
    c.check = std::string("signal_") + std::to_string(r.signal);
    c.end_time = last_t;
    const char* name = strsignal(r.signal);
    c.detail = std::string("died on signal ") + std::to_string(r.signal) + " (" + (name ? name : "?") + ")";
  } else if (r.exit_code != 0 || !r.have_result) {
    c.outcome = Outcome::Crash;
    c.check = r.exit_code != 0 ? "exit_" + std::to_string(r.exit_code) : "no_result";
    c.end_time = last_t;
    c.detail = r.exit_code != 0 ? "exited with code " + std::to_string(r.exit_code) + " (see its log.txt)"
                                : "exited 0 without writing its result";
  }
  if (c.check.empty()) {
    for (std::size_t i = 0; i < r.track.size(); ++i) {
      const TrackPoint& p = r.track[i];
      if (i > 0)
        if (const auto kick = kickBetween(r.track[i - 1], p, lim)) {
          c.outcome = Outcome::Diverged;
          c.check = "body_kick";
          c.end_time = p.t;
          c.detail = *kick;
          break;
        }
      if (const auto ev = physicalEvent(p, tank, lim)) {
        c.outcome = ev->outcome;
        c.check = ev->check;
        c.end_time = p.t;
        c.detail = ev->detail;
        break;
      }
    }
  }
  if (c.check.empty()) {
    if (!r.failure.empty()) {
      // The run's own failure record; the message's wording only for a
      // result written before the record existed.
      const Diagnostic d = r.failure_check.empty() ? parseDiagnostic(r.failure)
                                                   : Diagnostic{r.failure_check, r.failure_time};
      c.outcome = outcomeOfCheck(d.check).value_or(Outcome::Diverged);
      c.check = d.check;
      c.end_time = std::isfinite(d.time) ? d.time : r.sim_time;
      c.detail = r.failure;
    } else if (r.completed && r.sim_time >= r.end_time * (1 - 1e-12)) {
      c.outcome = Outcome::Stable;
      c.end_time = r.sim_time;
    } else {
      c.outcome = Outcome::Crash;
      c.check = "incomplete";
      c.end_time = r.sim_time;
      c.detail = fmt("stopped at t = %.6g s of %.6g s without a diagnostic", r.sim_time, r.end_time);
    }
  }
  for (std::size_t i = 1; i < r.track.size(); ++i)
    if (r.track[i].t <= (std::isfinite(c.end_time) ? c.end_time : std::numeric_limits<double>::infinity())) {
      const double a = accelerationBetween(r.track[i - 1], r.track[i], lim.radius);
      if (std::isfinite(a)) c.max_accel = std::isnan(c.max_accel) ? a : std::max(c.max_accel, a);
    }
  c.max_abs_angle_deg = maxAngle(std::isfinite(c.end_time) ? c.end_time : std::numeric_limits<double>::infinity());
  return c;
}

}  // namespace mps2d::stability
