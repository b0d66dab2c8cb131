#pragma once
// The semi-implicit MPS time step of Fig. 4 (eqs 8-12), with hooks for
// prescribed-motion walls and floating bodies. Simulation owns the particles
// and the scratch state of the step; it does no I/O.
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "checkpoint.hpp"
#include "collision.hpp"
#include "floating_body.hpp"
#include "forcing.hpp"
#include "kernel.hpp"
#include "neighbors.hpp"
#include "operators.hpp"
#include "particles.hpp"
#include "pressure.hpp"
#include "shifting.hpp"
#include "stabilization.hpp"

namespace mps2d {

/// Which check stopped a run. Declared once here so that the checks, the
/// run file's `failure_check` attribute (docs/output.md) and the stability
/// map's `check` column (analysis/stability_classify.hpp) name a failure by
/// the same identifier, not by the wording of its message.
enum class FailureCheck {
  NonFinite,        ///< a non-finite position, velocity or pressure
  EnergyJump,       ///< HealthSettings::max_energy_gain
  PressureSolve,    ///< the pressure Poisson equation (eq 9) did not converge
  DtMin,            ///< the Courant step fell below TimeSettings::dt_min
  Courant,          ///< HealthSettings::max_courant
  ParticleEscaped,  ///< a particle left the domain
  Integrator,       ///< an exception from a body or its integrator during a step
  OutputWrite,      ///< writing the results failed (the simulation itself is sound)
  Other,            ///< a caller's own stop (e.g. a study's on_step criterion)
};
/// Every FailureCheck, in declaration order (for tests and tables).
inline constexpr FailureCheck kFailureChecks[] = {
    FailureCheck::NonFinite, FailureCheck::EnergyJump,      FailureCheck::PressureSolve,
    FailureCheck::DtMin,     FailureCheck::Courant,         FailureCheck::ParticleEscaped,
    FailureCheck::Integrator, FailureCheck::OutputWrite,    FailureCheck::Other};
/// The identifier as written to files: "non_finite", "energy_jump",
/// "pressure_solve", "dt_min", "courant", "particle_escaped", "integrator",
/// "output_write", "other".
const char* failureCheckName(FailureCheck c);
/// The check with that identifier; false when `name` is none of them.
bool failureCheckFromName(const std::string& name, FailureCheck& c);

/// A run that went wrong (NaN, CG not converging, particle escaping). Carries
/// which check fired, when and at which step as data; what() is the message
/// for people, which says the same in words; the program exits with code 1.
class SimulationError : public std::runtime_error {
 public:
  /// `time` is the simulated time the message names [s]; `step` the number
  /// of the step that failed (1 is the first step of the run).
  SimulationError(FailureCheck check, double time, long step, const std::string& message)
      : std::runtime_error(message), check_(check), time_(time), step_(step) {}
  FailureCheck check() const { return check_; }
  double time() const { return time_; }
  long step() const { return step_; }

 private:
  FailureCheck check_;
  double time_;
  long step_;
};

/// The time step. Output times are reached without cutting a step short:
/// the remaining interval R to the next target is spread over
/// n = ceil(R / h) equal steps (h the nominal step: fixed, or Courant), so
/// every step lies in [h/2, h] of the nominal step (the one exception: when
/// the Courant step more than doubles in one step, a step may be as short as
/// half the previous step) and the target is landed on exactly.
/// A fixed step whose targets are whole multiples of it is taken as exactly
/// dt, and the time after k steps is origin + k dt (rounded to 15
/// significant digits, as the output times are): the output and end times
/// then are not part of the run, and two runs that differ only in them take
/// the same steps to the bit. A target off that grid is reached by the
/// spread steps, and the grid starts again from it.
struct TimeSettings {
  bool adaptive = false;  ///< Courant condition (the seed's choice) or fixed
  double dt = 1e-3;       ///< fixed step, or the largest adaptive step [s]
  double courant = 0.2;   ///< C in dt = C l0 / u_max
  double dt_min = 1e-7;   ///< an adaptive step below this stops the run [s]
};

/// t rounded to 15 significant digits and read back: the output times
/// (k times the snapshot interval) and the fixed step's grid (k dt), so
/// that either lands on the double 0.3 and not on 3 * 0.1.
double decimalTime(double t);

/// Physically based checks that stop a diverging run at its first bad step
/// (before the step reaches the output as ordinary data). 0 switches a check
/// off.
struct HealthSettings {
  /// A fluid particle moving more than this many l0 in one step
  /// (u_max dt / l0 after the step). Stable MPS runs stay below ~0.5;
  /// a Courant number above 1 means the step no longer resolves the flow.
  double max_courant = 1.0;
  /// Energy from nowhere: the fluid's mechanical energy (kinetic +
  /// potential, passive bodies included) may rise in one step by the work
  /// the moving walls and bodies can have done on it (sum of P l0 |v| dt
  /// over moving boundary particles) plus this factor times the larger of
  /// its kinetic energy before the step and a floor, 1e-3 M |g| l0 (M the
  /// fluid mass). Gravity's work is the potential energy it takes, so a
  /// step that creates more than this is the solver's, not the physics'.
  double max_energy_gain = 10.0;
};

/// The defaults are the method the scene files run (app/scene.cpp declares
/// its keys' defaults from a default-constructed SimulationSettings), so the
/// library used directly and the command line run the same method: the
/// seed's scheme with the README's improvements (re_n = 3.1, water's
/// viscosity, the collision model, the mixed source of Tanaka & Masunaga).
/// The seed's original recipe is re_n = 2.1, collision off, source Standard.
struct SimulationSettings {
  double l0 = 0.01;
  Vec2 gravity{0.0, -9.81};
  double viscosity = 1e-6;  ///< kinematic, nu of eq 2 [m^2/s] (water at 20 C)
  KernelType kernel = KernelType::Linear;
  double re_n = 3.1;       ///< number density / gradient radius, in l0
  double re_lap = 3.1;     ///< Laplacian radius, in l0
  /// The lattice n0 and lambda (eqs 5, 7) are taken on (core/kernel.hpp):
  /// square, as the seed, or hexagonal, the packing the settled water takes.
  ReferenceLattice reference_lattice = ReferenceLattice::Square;
  bool neumann_dummies = true;  ///< dummy pressure by the wall condition (see DummyPressure)
  bool clip_dummy_pressure = false;  ///< the gradient sees max(0, P_j) of wet dummies (DummyPressure)
  double beta = 0.97;      ///< eq 13
  double surface_count_ratio = 0.0;  ///< auxiliary neighbour-count criterion (0: eq 13 alone)
  double surface_asymmetry = 0.0;    ///< neighbour-centroid criterion, in l0 (0: off; markFreeSurface)
  GradientForm gradient = GradientForm::Minimum;  ///< eq 4's form in the corrector (core/stabilization.hpp)
  double gradient_minimum_weight = 0.0;  ///< corrected gradient: weight of the minimum form's repulsion (core/stabilization.hpp)
  double dynamic_stabilization = 0.0;  ///< d_DS of Tsuruta et al. (2013), in l0 (0: off)
  /// Minimum form of eq 4 on free-surface particles divided by their own
  /// number density, not n0 (pressureGradient, core/operators.hpp).
  bool surface_gradient_own_density = false;
  /// The free surface's P = 0 lies this far above the surface particles'
  /// centres, in l0: they get rho |g| surface_depth l0, rho their own
  /// (0: eq 13 as written).
  double surface_depth = 0.0;
  PressureSettings pressure;
  CollisionSettings collision;
  ShiftingSettings shifting;
  TimeSettings time;
  HealthSettings health;
  int reorder_interval = 50;    ///< steps between cell reorderings of the fluid (0: never)
  double neighbor_skin = 0.2;   ///< list radius beyond re_lap, in l0
  Vec2 domain_lo{-1e9, -1e9};   ///< a fluid particle leaving this box stops the run
  Vec2 domain_hi{1e9, 1e9};
};

struct StepReport {
  long step = 0;
  double time = 0.0;  ///< time at the end of the step
  double dt = 0.0;
  double dt_nominal = 0.0;  ///< the step before spreading over the output interval
  PressureReport pressure;
  double max_speed = 0.0;  ///< over fluid-role particles
  std::size_t free_surface = 0;
  std::size_t collisions = 0;
  double courant = 0.0;      ///< max_speed dt / l0 after the step
  double energy_gain = 0.0;  ///< unexplained energy gain / its allowance (HealthSettings)
};

/// Wall seconds spent in each phase, summed over the run.
struct PhaseTimes {
  double neighbors = 0, assembly = 0, cg = 0, other = 0;
  double total() const { return neighbors + assembly + cg + other; }
};

class Simulation {
 public:
  Simulation(SimulationSettings s, Particles p);

  void addDriver(std::unique_ptr<KinematicDriver> d);
  void addBody(std::unique_ptr<FloatingBody> b);
  /// A forcing applied after the correction (eqs 10-12) in every step, in
  /// the order added (core/forcing.hpp; e.g. the absorber's damping zone).
  void addForcing(std::unique_ptr<PostCorrectionForcing> f);

  /// One step of Fig. 4 toward the absolute time t_target (an output time):
  /// the step is the interval to t_target spread evenly over whole nominal
  /// steps (TimeSettings), and the step that reaches it sets time() to
  /// t_target exactly. Without a target the step is the nominal one.
  /// Throws SimulationError when the step fails.
  StepReport step(double t_target = std::numeric_limits<double>::infinity());

  const Particles& particles() const { return p_; }
  Particles& particles() { return p_; }
  const SimulationSettings& settings() const { return s_; }
  /// Largest speed of any particle now (fluid, walls, hulls), or of a driven
  /// wall group at any time: the u_max of the Courant condition [m/s].
  double fastestSpeed() const;
  const KernelConstants& kernel() const { return kc_; }
  const NeighborList& neighbors() const { return nb_; }
  const PressureSolver& pressureSolver() const { return ppe_; }
  const std::vector<std::unique_ptr<FloatingBody>>& bodies() const { return bodies_; }
  const std::vector<std::unique_ptr<KinematicDriver>>& drivers() const { return drivers_; }
  const std::vector<std::unique_ptr<PostCorrectionForcing>>& forcings() const { return forcings_; }
  double time() const { return t_; }
  long stepCount() const { return step_; }
  const PhaseTimes& phaseTimes() const { return times_; }

  /// Rebuilds the neighbour list and number density at the current positions
  /// (done at construction; tests call it after moving particles by hand).
  void refreshNeighbors();

 private:
  double nominalTimeStep() const;
  double gridTime(long k) const;
  /// The step toward t_target: its length and the time it ends at.
  struct StepSpan {
    double dt, t_new;
    bool on_grid;
  };
  StepSpan stepSpan(double t_target, double dt_nominal) const;
  void moveKinematic(double t_new);
  void predict(double dt);
  void updateNumberDensity();
  PressureReport solvePressure(double dt);
  void correct(double dt);
  struct EnergyBudget {
    double mass = 0, kinetic = 0, potential = 0;
    double mechanical() const { return kinetic + potential; }
  };
  EnergyBudget energyBudget() const;
  void checkHealth(StepReport& r, const EnergyBudget& before) const;
  double movingBoundaryWork(double dt) const;
  void trackStartBoxExits();
  DummyPressure dummyPressure() const {
    return {s_.neumann_dummies, s_.gravity, s_.clip_dummy_pressure, s_.pressure.surface_head};
  }

  SimulationSettings s_;
  Particles p_;
  KernelConstants kc_;
  CellGrid grid_;
  NeighborList nb_;
  PressureSolver ppe_;
  std::vector<std::unique_ptr<KinematicDriver>> drivers_;
  std::vector<std::unique_ptr<FloatingBody>> bodies_;
  std::vector<std::unique_ptr<PostCorrectionForcing>> forcings_;
  std::vector<Vec2> scratch_vec_;
  double t_ = 0.0;
  long step_ = 0;
  // The fixed step's grid (TimeSettings): t = gridTime(grid_steps_).
  double grid_origin_ = 0.0;
  long grid_steps_ = 0;
  PhaseTimes times_;
  // Where the escape check's particle left: the box of all start positions
  // grown by every place a wall or hull particle has been since (the solids'
  // reach: an open tank's top, its outer faces, wherever a driven tank went)
  // and, by id, when and where each fluid-role particle first left it and
  // last left it again. A particle reported 0.5 m beyond a tank's corner may
  // have gone over its top seconds before (a sloshing jet) and come back into
  // the box beside the wall's outer face; the message says both. Diagnostics
  // only: nothing of the step reads them, and a restart begins the records
  // afresh.
  struct StartBoxExit {
    double t;
    Vec2 pos, vel;
  };
  struct StartBoxRecord {
    StartBoxExit first, last;
    bool outside;
  };
  Vec2 start_lo_, start_hi_;
  std::unordered_map<std::int64_t, StartBoxRecord> start_box_exits_;

 public:
  // ---- Checkpoints (core/simulation_state.cpp) ----
  /// Writes everything the next step reads, under keys "sim.*" and
  /// "body.NAME.*": t, the step count and the fixed step's grid (exact bits), every particle array
  /// in storage order (the fluid tail is permuted every reorder_interval
  /// steps), the neighbour list (built mid-step at r*; the next step's
  /// collisions and viscous Laplacian use it), and each body's state. The
  /// last pressure (the CG warm start) is a particle array; nothing else
  /// carries over between steps (PressureSolver, the cell grid and the
  /// scratch vectors are rebuilt or overwritten before they are read).
  void saveState(Checkpoint& c) const;
  /// Restores a state saved by a Simulation built from the same scene.
  /// Throws CheckpointError if it does not fit (particle counts, indexed
  /// particles, bodies and their models).
  void restoreState(const Checkpoint& c);
};

/// Kinetic and potential energy of the fluid particles per unit depth, with
/// particle mass rho l0^2 and potential -m g.r [J/m].
struct Energies {
  double kinetic = 0, potential = 0;
};
Energies fluidEnergies(const Particles& p, double l0, const Vec2& gravity);

}  // namespace mps2d
