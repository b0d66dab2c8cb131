#include "bodies/rigid_body.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "bodies/rigid_math.hpp"

namespace mps2d::bodies {

namespace {
long latticeCount(double length, double l0, const char* what) {
  const double k = length / l0;
  const long n = std::lround(k);
  if (!(length > 0.0) || n < 1 || std::abs(k - static_cast<double>(n)) > 1e-6 * std::max(1.0, k))
    throw std::invalid_argument(std::string("RigidBody: ") + what + " must be a positive multiple of l0");
  return n;
}
}  // namespace

RigidBody::RigidBody(const RectangleSpec& spec, double l0)
    : spec_(spec), l0_(l0), nx_(latticeCount(spec.width, l0, "width")), ny_(latticeCount(spec.height, l0, "height")) {
  if (!(spec.density > 0.0)) throw std::invalid_argument("RigidBody: density must be positive");
  q_ref_.reserve(static_cast<std::size_t>(nx_ * ny_));
  double sum_q2 = 0.0;
  for (long j = 0; j < ny_; ++j)
    for (long i = 0; i < nx_; ++i) {
      const Vec2 q((i + 0.5) * l0 - 0.5 * spec.width, (j + 0.5) * l0 - 0.5 * spec.height);
      q_ref_.push_back(q);
      sum_q2 += q.squaredNorm();
    }
  mass_ = spec.density * spec.width * spec.height;
  inertia_ = mass_ * (spec.width * spec.width + spec.height * spec.height) / 12.0;
  lattice_inertia_ = spec.density * l0 * l0 * sum_q2;
  sum_q2_ = sum_q2;
  state_.centre = spec.centre;
  state_.angle = spec.angle;
  state_.velocity = spec.velocity;
  state_.angular_velocity = spec.angular_velocity;
  state0_ = state_;
}

long RigidBody::layer(std::size_t k) const {
  const long i = column(k), j = row(k);
  return std::min({i, j, nx_ - 1 - i, ny_ - 1 - j});
}

void RigidBody::setParticles(std::vector<std::size_t> index) {
  if (index.size() != q_ref_.size()) throw std::logic_error("RigidBody::setParticles: one index per lattice point");
  index_ = std::move(index);
}

Vec2 RigidBody::positionOf(std::size_t k, const RigidState& s) const { return s.centre + rotate(q_ref_[k], s.angle); }

Vec2 RigidBody::velocityAt(const RigidState& s, const Vec2& x) {
  return s.velocity + rotationVelocity(s.angular_velocity, x - s.centre);
}

void RigidBody::place(Particles& p, double dt) {
  if (dt > 0.0) {
    const double f = dt / (tau_ + dt);
    accel_filtered_ += f * (Vec2((state_.velocity - state0_.velocity) / dt) - accel_filtered_);
    alpha_filtered_ += f * ((state_.angular_velocity - state0_.angular_velocity) / dt - alpha_filtered_);
  }
  const Vec2 a = dt > 0.0 ? accel_filtered_ : Vec2::Zero();
  const double alpha = dt > 0.0 ? alpha_filtered_ : 0.0;
  const double w2 = dt > 0.0 ? state_.angular_velocity * state_.angular_velocity : 0.0;
  for (std::size_t k = 0; k < index_.size(); ++k) {
    const std::size_t i = index_[k];
    p.pos[i] = positionOf(k, state_);
    const Vec2 q = p.pos[i] - state_.centre;
    p.vel[i] = velocityAt(state_, p.pos[i]);
    p.acc[i] = a + rotationVelocity(alpha, q) - w2 * q;
  }
}

void RigidBody::setAccelerationFilter(double tau) {
  if (!(tau >= 0.0) || !std::isfinite(tau))
    throw std::invalid_argument("RigidBody: the acceleration filter's time constant must be >= 0");
  tau_ = tau;
}

double RigidBody::phaseLagDegrees(double tau, double period, double dt) {
  // Transfer function of x_n -> y_n, y_n = y_{n-1} + f (x_n - y_{n-1}) at
  // z = exp(i w dt): H = f / (1 - (1 - f) z^-1); the step difference adds
  // w dt/2 (it is the mean acceleration over [t - dt, t]).
  const double kPi = 3.14159265358979323846;
  const double w = 2.0 * kPi / period, f = dt / (tau + dt);
  const std::complex<double> zinv = std::polar(1.0, -w * dt);
  const std::complex<double> H = f / (1.0 - (1.0 - f) * zinv);
  return (-std::arg(H) + 0.5 * w * dt) * 180.0 / kPi;
}

namespace {
void put(NamedState& out, const std::string& prefix, const RigidState& s) {
  out.put(prefix + "position", s.centre);
  out.put(prefix + "angle", {s.angle});
  out.put(prefix + "velocity", s.velocity);
  out.put(prefix + "omega", {s.angular_velocity});
}
RigidState take(const NamedState& in, const std::string& prefix) {
  RigidState s;
  s.centre = in.vec2(prefix + "position");
  s.angle = in.scalar(prefix + "angle");
  s.velocity = in.vec2(prefix + "velocity");
  s.angular_velocity = in.scalar(prefix + "omega");
  return s;
}
}  // namespace

void RigidBody::saveState(NamedState& out) const {
  put(out, "", state_);
  put(out, "step_start.", state0_);
  out.put("filtered_accel", accel_filtered_);
  out.put("filtered_alpha", {alpha_filtered_});
}

void RigidBody::restoreState(const NamedState& in) {
  // Read everything before assigning anything: a field that is not there
  // leaves the body as it was.
  const RigidState s = take(in, ""), s0 = take(in, "step_start.");
  const Vec2 a = in.vec2("filtered_accel");
  const double alpha = in.scalar("filtered_alpha");
  state_ = s;
  state0_ = s0;
  accel_filtered_ = a;
  alpha_filtered_ = alpha;
}

}  // namespace mps2d::bodies
