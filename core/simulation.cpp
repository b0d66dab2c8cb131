#include "simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "operators.hpp"

namespace mps2d {

namespace {
class ScopedTimer {
 public:
  explicit ScopedTimer(double& acc) : acc_(acc), t0_(omp_get_wtime()) {}
  ~ScopedTimer() { acc_ += omp_get_wtime() - t0_; }

 private:
  double& acc_;
  double t0_;
};
}  // namespace

Simulation::Simulation(SimulationSettings s, Particles p)
    : s_(std::move(s)), p_(std::move(p)),
      kc_(latticeConstants(s_.kernel, s_.l0, s_.re_n * s_.l0, s_.re_lap * s_.l0, s_.reference_lattice)) {
  s_.pressure.surface_head = s_.gravity.norm() * s_.surface_depth * s_.l0;
  start_lo_ = start_hi_ = p_.size() ? p_.pos[0] : Vec2::Zero();
  for (const auto& x : p_.pos) start_lo_ = start_lo_.cwiseMin(x), start_hi_ = start_hi_.cwiseMax(x);
  refreshNeighbors();
}

void Simulation::addDriver(std::unique_ptr<KinematicDriver> d) {
  d->apply(p_, t_);
  drivers_.push_back(std::move(d));
}

void Simulation::addBody(std::unique_ptr<FloatingBody> b) { bodies_.push_back(std::move(b)); }

void Simulation::addForcing(std::unique_ptr<PostCorrectionForcing> f) { forcings_.push_back(std::move(f)); }

void Simulation::refreshNeighbors() {
  ScopedTimer tm(times_.neighbors);
  findNeighbors(p_.pos, (s_.re_lap + s_.neighbor_skin) * s_.l0, grid_, nb_);
  numberDensity(p_, nb_, kc_, p_.number_density);
  markFreeSurface(p_, nb_, kc_, s_.beta, s_.surface_count_ratio, s_.surface_asymmetry);
}

// Fig. 4, one step: prescribed walls; explicit predictor (eq 8); neighbours
// and number density n* with free surface (eqs 5, 13); pressure Poisson
// equation (eq 9); velocity and position correction (eqs 10-12); bodies.
StepReport Simulation::step(double t_target) {
  StepReport r;
  r.dt_nominal = nominalTimeStep();
  if (!s_.time.adaptive && t_ != gridTime(grid_steps_)) {
    grid_origin_ = t_;  // a spread step (a target off the grid) left it: the grid starts again here
    grid_steps_ = 0;
  }
  const StepSpan span = stepSpan(t_target, r.dt_nominal);
  r.dt = span.dt;
  const double t_new = span.t_new;
  const EnergyBudget energy_before = energyBudget();
  for (auto& b : bodies_) b->beginStep(t_);
  {
    ScopedTimer tm(times_.other);
    moveKinematic(t_new);
    predict(r.dt);
  }
  if (s_.collision.enabled) {
    ScopedTimer tm(times_.other);
    r.collisions = collide(p_, nb_, s_.collision, s_.l0, r.dt);
  }
  updateNumberDensity();
  r.pressure = solvePressure(r.dt);
  {
    ScopedTimer tm(times_.other);
    correct(r.dt);
    if (s_.shifting.enabled) shiftParticles(p_, nb_, kc_, s_.shifting, r.dt, scratch_vec_);  // Xu et al. (2009)
    for (const auto& f : forcings_) f->apply(p_, t_new, r.dt);  // e.g. the absorber (damping zone)
    BodyStepContext ctx{p_, nb_, kc_, s_.gravity, t_new, r.dt};
    for (auto& b : bodies_) b->endStep(ctx);
  }
  t_ = t_new;
  if (span.on_grid) ++grid_steps_;
  r.time = t_;
  r.step = ++step_;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.role[i] == Role::Fluid) r.max_speed = std::max(r.max_speed, p_.vel[i].norm());
    r.free_surface += p_.free_surface[i];
  }
  trackStartBoxExits();
  checkHealth(r, energy_before);
  if (s_.reorder_interval > 0 && step_ % s_.reorder_interval == 0) {
    {
      ScopedTimer tm(times_.neighbors);
      p_.permuteFluid(cellOrderOfFluid(p_, s_.re_lap * s_.l0));
    }
    refreshNeighbors();  // the list holds indices, which the permutation changed
  }
  return r;
}

const char* failureCheckName(FailureCheck c) {
  switch (c) {
    case FailureCheck::NonFinite: return "non_finite";
    case FailureCheck::EnergyJump: return "energy_jump";
    case FailureCheck::PressureSolve: return "pressure_solve";
    case FailureCheck::DtMin: return "dt_min";
    case FailureCheck::Courant: return "courant";
    case FailureCheck::ParticleEscaped: return "particle_escaped";
    case FailureCheck::Integrator: return "integrator";
    case FailureCheck::OutputWrite: return "output_write";
    case FailureCheck::Other: return "other";
  }
  return "other";
}

bool failureCheckFromName(const std::string& name, FailureCheck& c) {
  for (const FailureCheck k : kFailureChecks)
    if (name == failureCheckName(k)) {
      c = k;
      return true;
    }
  return false;
}

double decimalTime(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", t);
  return std::strtod(buf, nullptr);
}

// Rounded as the output times are (app/runner), so that k dt lands on them.
double Simulation::gridTime(long k) const { return decimalTime(grid_origin_ + double(k) * s_.time.dt); }

// Reach t_target in whole steps of equal length <= the nominal one (never a
// sliver: eq 9's source scales as 1/dt^2, so a short step is a violent one).
// A fixed step takes dt itself while t_target is on its grid (TimeSettings).
Simulation::StepSpan Simulation::stepSpan(double t_target, double dt_nominal) const {
  if (!s_.time.adaptive) {
    // t_ is gridTime(grid_steps_) here (step); the target must lie a whole number of steps ahead.
    const long k = std::isfinite(t_target) ? std::lround((t_target - grid_origin_) / s_.time.dt) : 0;
    const bool target_on_grid = !std::isfinite(t_target) || (k > grid_steps_ && gridTime(k) == t_target);
    if (target_on_grid) return {s_.time.dt, gridTime(grid_steps_ + 1), true};
  }
  const double remaining = t_target - t_;
  const double n_steps = std::max(1.0, std::ceil(remaining / dt_nominal - 1e-9));
  const bool lands = std::isfinite(t_target) && n_steps == 1.0;
  const double dt = lands ? remaining : std::isfinite(t_target) ? remaining / n_steps : dt_nominal;
  return {dt, lands ? t_target : t_ + dt, false};
}

// Every particle that moves counts: the fluid, walls driven in time (at
// their largest speed) and equation-of-motion hulls, whose Boundary and
// Dummy particles carry the body's rigid velocity. A hull faster than the
// fluid beside it must not cross more than C l0 in a step either.
double Simulation::fastestSpeed() const {
  double umax = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) umax = std::max(umax, p_.vel[i].norm());
  for (const auto& d : drivers_) umax = std::max(umax, d->maxSpeed());
  return umax;
}

double Simulation::nominalTimeStep() const {
  double dt = s_.time.dt;
  if (s_.time.adaptive) {
    const double umax = fastestSpeed();
    if (umax > 0.0) dt = std::min(dt, s_.time.courant * s_.l0 / umax);
    if (s_.viscosity > 0.0) dt = std::min(dt, 0.2 * s_.l0 * s_.l0 / s_.viscosity);
    if (dt < s_.time.dt_min) {
      std::ostringstream m;
      m << "at t = " << t_ << " s (step " << step_ << "): the Courant time step " << dt
        << " s fell below time.dt_min = " << s_.time.dt_min << " s (maximum speed " << umax
        << " m/s): the flow is blowing up";
      // The message names the steps done; the step that failed is the next.
      throw SimulationError(FailureCheck::DtMin, t_, step_ + 1, m.str());
    }
  }
  return dt;
}

void Simulation::moveKinematic(double t_new) {
  for (const auto& d : drivers_) d->apply(p_, t_new);
}

// Eq 8 with the explicit terms of eq 2: u* = u + dt (nu lap u + g), r* = r + dt u*.
// The viscous term uses the previous step's neighbour list: it was built with
// a skin, and particles moved only by the correction since.
void Simulation::predict(double dt) {
  const bool viscous = s_.viscosity > 0.0;
  if (viscous) velocityLaplacian(p_, nb_, kc_, scratch_vec_);
  const std::size_t N = p_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    if (p_.role[i] != Role::Fluid) continue;
    Vec2 a = s_.gravity;
    if (viscous) a += s_.viscosity * scratch_vec_[i];
    p_.vel[i] += dt * a;
    p_.pos[i] += dt * p_.vel[i];
  }
}

void Simulation::updateNumberDensity() { refreshNeighbors(); }

PressureReport Simulation::solvePressure(double dt) {
  {
    ScopedTimer tm(times_.assembly);
    ppe_.assemble(p_, nb_, kc_, s_.pressure, dummyPressure(), dt);
  }
  ScopedTimer tm(times_.cg);
  return ppe_.solve(p_, s_.pressure);
}

// Eqs 10-12: u' = -dt/rho grad P (eq 4, minimum-pressure form, or the
// corrected gradient), u = u* + u', r = r* + dt u'; then, if asked, the
// dynamic stabilisation that keeps pairs apart where the corrected gradient
// does not.
void Simulation::correct(double dt) {
  if (s_.gradient == GradientForm::Corrected)
    correctedPressureGradient(p_, nb_, kc_, Role::Fluid, dummyPressure(), s_.gradient_minimum_weight, scratch_vec_);
  else
    pressureGradient(p_, nb_, kc_, Role::Fluid, dummyPressure(), scratch_vec_, s_.surface_gradient_own_density);
  const std::size_t N = p_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    if (p_.role[i] != Role::Fluid) continue;
    const Vec2 du = -dt / p_.density[i] * scratch_vec_[i];
    p_.vel[i] += du;
    p_.pos[i] += dt * du;
  }
  if (s_.dynamic_stabilization > 0.0) dynamicStabilization(p_, nb_, s_.dynamic_stabilization * s_.l0, dt);
}

// Energy of everything the predictor moves (free fluid and passively moving
// solids), masses rho l0^2 per unit depth [J/m, kg/m].
Simulation::EnergyBudget Simulation::energyBudget() const {
  EnergyBudget e;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.role[i] != Role::Fluid) continue;
    const double m = p_.density[i] * s_.l0 * s_.l0;
    e.mass += m;
    e.kinetic += 0.5 * m * p_.vel[i].squaredNorm();
    e.potential -= m * s_.gravity.dot(p_.pos[i]);
  }
  return e;
}

void Simulation::trackStartBoxExits() {
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.role[i] != Role::Fluid) start_lo_ = start_lo_.cwiseMin(p_.pos[i]), start_hi_ = start_hi_.cwiseMax(p_.pos[i]);
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.role[i] != Role::Fluid) continue;  // free fluid and passive solids
    const Vec2& x = p_.pos[i];
    const bool outside = (x.array() < start_lo_.array()).any() || (x.array() > start_hi_.array()).any();
    if (!outside && start_box_exits_.empty()) continue;
    const StartBoxExit now{t_, x, p_.vel[i]};
    const auto it = start_box_exits_.find(p_.id[i]);
    if (it == start_box_exits_.end()) {
      if (outside) start_box_exits_.emplace(p_.id[i], StartBoxRecord{now, now, true});
    } else {
      if (outside && !it->second.outside) it->second.last = now;
      it->second.outside = outside;
    }
  }
}

// An upper bound of the work moving walls and equation-of-motion hulls can do
// on the fluid in one step: each boundary particle pushes with its pressure
// over its face (l0 per unit depth) at its speed [J/m].
double Simulation::movingBoundaryWork(double dt) const {
  double w = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.role[i] == Role::Boundary) w += std::max(0.0, p_.pressure[i]) * s_.l0 * p_.vel[i].norm() * dt;
  return w;
}

void Simulation::checkHealth(StepReport& r, const EnergyBudget& before) const {
  std::ostringstream m;
  m << "at t = " << r.time << " s (step " << r.step << ", dt = " << r.dt << " s): ";
  if (!r.pressure.converged) {
    m << "the pressure solve (eq 9) did not converge: relative residual " << r.pressure.residual << " after "
      << r.pressure.iterations << " CG iterations on " << r.pressure.unknowns
      << " unknowns (solver.cg_tolerance = " << s_.pressure.cg_tolerance
      << ", solver.cg_max_iterations = " << s_.pressure.cg_max_iterations << ")";
    throw SimulationError(FailureCheck::PressureSolve, r.time, r.step, m.str());
  }
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!p_.pos[i].allFinite() || !p_.vel[i].allFinite() || !std::isfinite(p_.pressure[i])) {
      m << "particle " << p_.id[i] << " (" << kindName(p_.kind[i]) << ") has a non-finite position, velocity or "
        << "pressure";
      throw SimulationError(FailureCheck::NonFinite, r.time, r.step, m.str());
    }
    const Vec2& x = p_.pos[i];
    if (x.x() < s_.domain_lo.x() || x.y() < s_.domain_lo.y() || x.x() > s_.domain_hi.x() ||
        x.y() > s_.domain_hi.y()) {
      m << "particle " << p_.id[i] << " (" << kindName(p_.kind[i]) << ") escaped the domain at (" << x.x() << ", "
        << x.y() << ") m, outside [" << s_.domain_lo.x() << ", " << s_.domain_hi.x() << "] x [" << s_.domain_lo.y()
        << ", " << s_.domain_hi.y() << "] m, with speed " << p_.vel[i].norm() << " m/s";
      const auto e = start_box_exits_.find(p_.id[i]);
      if (e != start_box_exits_.end()) {
        auto where = [&](const StartBoxExit& ex) {
          const Vec2& q = ex.pos;
          const char* side = q.y() > start_hi_.y()   ? "above its top"
                             : q.y() < start_lo_.y() ? "below its bottom"
                             : q.x() < start_lo_.x() ? "left of it"
                                                     : "right of it";
          m << "at t = " << ex.t << " s, " << side << " at (" << q.x() << ", " << q.y() << ") m, moving at ("
            << ex.vel.x() << ", " << ex.vel.y() << ") m/s";
        };
        m << "; it first left the box of the start positions and of every place the walls and hulls have been, ["
          << start_lo_.x() << ", " << start_hi_.x() << "] x [" << start_lo_.y() << ", " << start_hi_.y() << "] m, ";
        where(e->second.first);
        if (e->second.last.t != e->second.first.t) {
          m << ", and last left it ";
          where(e->second.last);
        }
        // A splash thrown over an open tank's walls, not a leak through
        // them: say what keeps it in.
        if (e->second.first.pos.y() > start_hi_.y())
          m << ": water thrown over the walls (a splash), not through them; raise the walls (tank.NAME.height) or "
               "close the tank (tank.NAME.open_top = false)";
      }
      throw SimulationError(FailureCheck::ParticleEscaped, r.time, r.step, m.str());
    }
  }
  r.courant = r.max_speed * r.dt / s_.l0;
  if (s_.health.max_courant > 0.0 && r.courant > s_.health.max_courant) {
    // Name the particle and where it is: a blow-up starts at one place (a
    // particle squeezed against a wall or a moving paddle, a splash), and
    // its id finds it in the last snapshot.
    std::size_t fastest = 0;
    double top = -1.0;
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (p_.role[i] == Role::Fluid && p_.vel[i].norm() > top) top = p_.vel[fastest = i].norm();
    m << "the fastest fluid particle moved " << r.courant << " l0 in one step (speed " << r.max_speed
      << " m/s, limit health.max_courant = " << s_.health.max_courant << "; particle " << p_.id[fastest] << " ("
      << kindName(p_.kind[fastest]) << ") at (" << p_.pos[fastest].x() << ", " << p_.pos[fastest].y()
      << ") m, number density " << p_.number_density[fastest] / kc_.n0 << " n0, pressure " << p_.pressure[fastest]
      << " Pa): the step no longer resolves the flow; reduce time.dt or use time.adaptive = true";
    throw SimulationError(FailureCheck::Courant, r.time, r.step, m.str());
  }
  // Energy balance of the step (HealthSettings::max_energy_gain).
  const EnergyBudget after = energyBudget();
  const double gain = after.mechanical() - before.mechanical() - movingBoundaryWork(r.dt);
  const double allowance = std::max(before.kinetic, 1e-3 * before.mass * s_.gravity.norm() * s_.l0);
  r.energy_gain = allowance > 0.0 ? gain / allowance : 0.0;
  if (s_.health.max_energy_gain > 0.0 && gain > s_.health.max_energy_gain * allowance) {
    m << "the fluid gained " << gain << " J/m of mechanical energy in one step beyond what gravity and the moving "
      << "walls can supply, " << r.energy_gain << " times its allowance (kinetic energy before the step "
      << before.kinetic << " J/m; limit health.max_energy_gain = " << s_.health.max_energy_gain
      << "): the pressure solve is feeding the flow; reduce time.dt";
    throw SimulationError(FailureCheck::EnergyJump, r.time, r.step, m.str());
  }
}

Energies fluidEnergies(const Particles& p, double l0, const Vec2& gravity) {
  Energies e;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::Fluid) continue;
    const double m = p.density[i] * l0 * l0;
    e.kinetic += 0.5 * m * p.vel[i].squaredNorm();
    e.potential -= m * gravity.dot(p.pos[i]);
  }
  return e;
}

}  // namespace mps2d
