#pragma once
// A post-correction forcing: a component that changes fluid velocities once
// per step, after the velocity and position correction (eqs 10-12) and
// before floating bodies impose their rigid motion (Simulation::step). It is
// how forcings that are not part of the seed's momentum equation (eq 2)
// enter the step without the core naming them: the wave absorber's damping
// zone (waves/damping_zone.hpp) is one. A forcing must leave positions,
// pressures and non-fluid particles alone: the neighbour list and the body
// models rely on it.
#include <string>

#include "particles.hpp"

namespace mps2d {

class PostCorrectionForcing {
 public:
  virtual ~PostCorrectionForcing() = default;
  virtual const std::string& name() const = 0;
  /// Applies the forcing over the step that ends at `time_new` and lasted dt [s].
  virtual void apply(Particles& p, double time_new, double dt) const = 0;
};

}  // namespace mps2d
