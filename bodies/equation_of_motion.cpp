#include "bodies/equation_of_motion.hpp"

#include <stdexcept>
#include <string>

#include "bodies/body_series.hpp"
#include "bodies/hull_pressure.hpp"
#include "bodies/rigid_math.hpp"

namespace mps2d::bodies {

EquationOfMotionBody::EquationOfMotionBody(std::string name, RigidBody body, const ConstraintSpec& constraints,
                                           Restraints restraints,
                                           std::unique_ptr<integrators::OdeIntegrator> integrator,
                                           const HullPressureSettings& hull)
    : name_(std::move(name)), body_(std::move(body)), constraints_(constraints, body_.state()),
      restraints_(std::move(restraints)), integrator_(std::move(integrator)), faces_(hullFaces(body_)), hull_(hull) {
  if (!integrator_) throw std::invalid_argument("EquationOfMotionBody: no integrator");
  constraints_.enforce(body_.state(), body_.state());
  body_.newStep();
}

void EquationOfMotionBody::beginStep(double /*time*/) { body_.newStep(); }

Load EquationOfMotionBody::hullLoad(const Particles& p, const Vec2& gravity) const {
  HullPressureSettings h = hull_;
  h.gravity = gravity;
  return hullPressureLoad(p, body_.particles(), faces_, body_.l0(), body_.state().angle, body_.state().centre, h);
}

double EquationOfMotionBody::hingedAlpha(const RigidState& st, double M_h, const Vec2& gravity) const {
  const Vec2& h = constraints_.hinge();
  const double m = body_.mass();
  const double I_h = body_.inertia() + m * (body_.state0().centre - h).squaredNorm();  // parallel axes
  double M = M_h + cross(st.centre - h, m * gravity);  // eq 15 about the hinge, with gravity
  if (!restraints_.empty()) M += restraints_.load(st).momentAbout(st.centre, h);
  return M / I_h;
}

Vec2 EquationOfMotionBody::hingeReactionAt(const RigidState& s, const Load& hydro, const Vec2& gravity) const {
  const Vec2& h = constraints_.hinge();
  const double alpha =
      constraints_.fixed() ? 0.0 : hingedAlpha(s, hydro.momentAbout(body_.state0().centre, h), gravity);
  const Vec2 a_c = hingedAcceleration(s.centre - h, s.angular_velocity, alpha);
  const Vec2 F_r = restraints_.empty() ? Vec2(0, 0) : restraints_.load(s).force;
  return bodies::hingeReaction(body_.mass(), a_c, hydro.force, gravity, F_r);
}

void EquationOfMotionBody::advance(const Load& hydro, const Vec2& gravity, double t0, double t1) {
  const RigidState s0 = body_.state0();
  RigidState& s = body_.state();
  if (constraints_.fixed()) {
    s = s0;
    constraints_.enforce(s, s0);
    return;
  }
  const double m = body_.mass(), I = body_.inertia();
  if (constraints_.hinged()) {
    // One coordinate, theta, about the fixed hinge.
    const Vec2 h = constraints_.hinge();
    const double M_h = hydro.momentAbout(s0.centre, h);  // frozen with the fluid force
    auto stateAt = [&](double theta, double omega) {
      RigidState st;
      st.angle = theta;
      st.angular_velocity = omega;
      st.centre = constraints_.hingedCentre(theta);
      st.velocity = rotationVelocity(omega, st.centre - h);
      return st;
    };
    const integrators::Rhs f = [&](double, const Eigen::VectorXd& y, Eigen::VectorXd& yd) {
      yd[0] = y[1];
      yd[1] = hingedAlpha(stateAt(y[0], y[1]), M_h, gravity);
    };
    y_.resize(2);
    y_ << s0.angle, s0.angular_velocity;
    integrator_->advance(f, t0, t1, y_);
    s = stateAt(y_[0], y_[1]);
  } else {
    const integrators::Rhs f = [&](double, const Eigen::VectorXd& y, Eigen::VectorXd& yd) {
      Load total = hydro;
      if (!restraints_.empty()) {
        RigidState st;
        st.centre = Vec2(y[0], y[1]);
        st.angle = y[2];
        st.velocity = Vec2(y[3], y[4]);
        st.angular_velocity = y[5];
        total += restraints_.load(st);
      }
      Vec2 a = total.force / m + gravity;  // eq 14
      double alpha = total.moment / I;     // eq 15
      constraints_.projectAcceleration(a, alpha);
      yd << y[3], y[4], y[5], a.x(), a.y(), alpha;
    };
    y_.resize(6);
    y_ << s0.centre.x(), s0.centre.y(), s0.angle, s0.velocity.x(), s0.velocity.y(), s0.angular_velocity;
    integrator_->advance(f, t0, t1, y_);
    s.centre = Vec2(y_[0], y_[1]);
    s.angle = y_[2];
    s.velocity = Vec2(y_[3], y_[4]);
    s.angular_velocity = y_[5];
  }
  constraints_.enforce(s, s0);  // locked coordinates exactly at their values
}

void EquationOfMotionBody::endStep(BodyStepContext& ctx) {
  // The pressures of this step act on the particles where they stood during
  // the step: at state0 (= state until advance; the fluid step does not
  // move Boundary and Dummy particles).
  hydro_ = hullLoad(ctx.particles, ctx.gravity);
  advance(hydro_, ctx.gravity, ctx.time_new - ctx.dt, ctx.time_new);
  if (constraints_.hinged()) reaction_ = hingeReactionAt(body_.state(), hydro_, ctx.gravity);
  body_.place(ctx.particles, ctx.dt);
}

std::vector<std::string> EquationOfMotionBody::seriesColumns() const {
  return rigidSeriesColumns(restraints_, constraints_.hinged());
}

std::vector<std::string> EquationOfMotionBody::seriesUnits() const {
  return rigidSeriesUnits(restraints_, constraints_.hinged());
}

void EquationOfMotionBody::appendSeries(std::vector<double>& row) const {
  appendRigidSeries(row, body_.state(), hydro_, restraints_,
                    constraints_.hinged() ? std::optional<Vec2>(reaction_) : std::nullopt);
}

// State: the rigid body's (state, state0, filters), the last hydrodynamic
// load and hinge reaction, and the integrator's counters (the only thing an integrator carries
// between advance calls, see OdeIntegrator::restoreStats). y_ is scratch,
// loaded from state0 at every advance.
namespace {
constexpr std::size_t kStatsSize = 5;
}

void EquationOfMotionBody::saveState(std::vector<double>& out) const {
  body_.saveState(out);
  out.insert(out.end(), {hydro_.force.x(), hydro_.force.y(), hydro_.moment, reaction_.x(), reaction_.y()});
  const auto& st = integrator_->stats();
  // Counters as doubles: exact below 2^53.
  out.insert(out.end(), {double(st.steps), double(st.rhs_evals), double(st.error_test_failures),
                         double(st.nonlinear_iterations), double(st.jacobian_evals)});
}

void EquationOfMotionBody::restoreState(const std::vector<double>& in) {
  const std::size_t n = RigidBody::kStateSize + 5 + kStatsSize;
  if (in.size() != n)
    throw std::runtime_error("body '" + name_ + "' (equation_of_motion): checkpoint state has " +
                             std::to_string(in.size()) + " values, expected " + std::to_string(n));
  std::size_t at = 0;
  body_.restoreState(in, at);
  hydro_.force = Vec2(in[at], in[at + 1]);
  hydro_.moment = in[at + 2];
  reaction_ = Vec2(in[at + 3], in[at + 4]);
  at += 5;
  integrators::IntegratorStats st;
  st.steps = static_cast<long>(in[at]);
  st.rhs_evals = static_cast<long>(in[at + 1]);
  st.error_test_failures = static_cast<long>(in[at + 2]);
  st.nonlinear_iterations = static_cast<long>(in[at + 3]);
  st.jacobian_evals = static_cast<long>(in[at + 4]);
  integrator_->restoreStats(st);
}

std::string EquationOfMotionBody::integratorSummary() const {
  return integrator_->name() + ": " + integrator_->stats().summary();
}

}  // namespace mps2d::bodies
