#pragma once
// The one interface through which the fluid core sees a floating body. The
// core never names a concrete model: it calls these hooks at fixed places of
// the step (see Simulation::step) and treats the body's particles by their
// Role (a passively moving solid's particles are Role::Fluid of the body's
// density; an equation-of-motion body's are Role::Boundary and Role::Dummy).
#include <string>
#include <vector>

#include "kernel.hpp"
#include "named_state.hpp"
#include "neighbors.hpp"
#include "particles.hpp"
#include "quantity.hpp"

namespace mps2d {

/// Rigid state of a 2-D body: centre, angle and their rates.
struct RigidState {
  Vec2 centre{0, 0};
  double angle = 0.0;  ///< counter-clockwise [rad]
  Vec2 velocity{0, 0};
  double angular_velocity = 0.0;
};

/// What a body sees of the fluid at the end of a step.
struct BodyStepContext {
  Particles& particles;
  const NeighborList& neighbors;
  const KernelConstants& kernel;
  Vec2 gravity;
  double time_new;  ///< t^{n+1}
  double dt;
};

class FloatingBody {
 public:
  virtual ~FloatingBody() = default;
  virtual const std::string& name() const = 0;
  /// Model name as picked in the scene (registry key).
  virtual std::string model() const = 0;
  /// Start of a step: state0 <- state.
  virtual void beginStep(double time) = 0;
  /// After the velocity and position correction (eqs 10-12): the model
  /// finds the body's motion over the step and imposes it rigidly on its
  /// particles (positions and velocities).
  virtual void endStep(BodyStepContext& ctx) = 0;
  virtual const RigidState& state() const = 0;
  /// Columns this body adds to the run's time series, and their values now.
  virtual std::vector<std::string> seriesColumns() const = 0;
  /// The unit of each of seriesColumns(), in their order ("1": dimensionless),
  /// written to the output file. The default, for a model written before
  /// units were recorded, says "" (not declared) for each column.
  virtual std::vector<std::string> seriesUnits() const {
    return std::vector<std::string>(seriesColumns().size(), "");
  }
  virtual void appendSeries(std::vector<double>& row) const = 0;
  /// Geometry and mass properties as built (written to the output file's
  /// /bodies/NAME), each with its unit. The default declares none.
  virtual std::vector<Quantity> properties() const { return {}; }

  /// Checkpoints (core/checkpoint.hpp): writes everything the model carries
  /// from one step to the next (state, state0, filters, last load, the
  /// integrator's counters) as named fields of exact doubles, so that
  /// restoreState on a body freshly built from the same scene continues bit
  /// for bit, and a reader of the checkpoint sees what each number is.
  virtual void saveState(NamedState& out) const = 0;
  /// Restores what saveState wrote. Throws std::runtime_error, naming the
  /// body and the field, if `in` does not hold exactly the fields this body
  /// writes (NamedState::requireLayoutOf), and then changes nothing.
  virtual void restoreState(const NamedState& in) = 0;
};

/// A group of wall and dummy particles whose motion is prescribed in time
/// (an oscillating tank, a piston wavemaker): SPHinXsys-style kinematic driver.
class KinematicDriver {
 public:
  virtual ~KinematicDriver() = default;
  virtual const std::string& name() const = 0;
  /// Sets positions and velocities of the group at time t.
  virtual void apply(Particles& p, double t) const = 0;
  /// Largest speed of the group at any time (for the Courant condition).
  virtual double maxSpeed() const = 0;
};

}  // namespace mps2d
