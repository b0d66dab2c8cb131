#pragma once
// Floating-body models, picked by name in a scene's [body.NAME] section
// (key `model`). This is the one place that names the built-in models
// (passive_solid, equation_of_motion); a program linking mps2d::bodies adds
// its own with registerBodyModel (README "Adding a body model").
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bodies/body_options.hpp"
#include "bodies/rigid_body.hpp"
#include "core/floating_body.hpp"
#include "config/options.hpp"

namespace mps2d::bodies {

/// What a body needs to make its particles.
struct BodyBuildContext {
  Particles& particles;  ///< the body appends its particles (before any fluid)
  const po::variables_map& vm;
  const OptionSource& src;
  double l0;
  double re_n;             ///< number-density radius in l0 (to size dummy layers)
  double fluid_density;
  std::int32_t group;      ///< group id to give the body's particles
  /// The static solids the body must not enter (wall_contact.hpp); empty:
  /// no contact.
  std::vector<ContactSolid> contact_solids{};
  /// The fluid step (fixed, or the largest adaptive one) [s], for the
  /// automatic contact stiffness; needed when contact_solids is not empty.
  double dt = 0.0;
};

/// One body model of the registry (the SPlisHSPlasH pattern: a name and
/// the functions that declare, check and make it).
struct BodyModel {
  /// The value of body.NAME.model that picks it.
  std::string name;
  /// Declares the model's keys under `prefix` ("body.NAME") beyond the
  /// shared ones of declareRigidBodyOptions. May be empty (no own keys).
  std::function<void(po::options_description& d, const std::string& prefix)> declare;
  /// Checks the values of those keys (InputError naming the file, key and
  /// value, e.g. through badValue). May be empty. The shared keys are read
  /// and checked before (readRigidBodyOptions).
  std::function<void(const po::variables_map& vm, const OptionSource& src, const std::string& prefix, double l0)>
      validate;
  /// Makes the model: `body` is the rigid body of the shared keys at its
  /// initial state (constraints enforced, state0 = state) and owns no
  /// particles yet; the function makes them (addBodyParticles) and returns
  /// the FloatingBody that moves them. `name` is NAME of [body.NAME].
  std::function<std::unique_ptr<FloatingBody>(const std::string& name, const std::string& prefix,
                                              const BodySpec& spec, RigidBody body, BodyBuildContext& ctx)>
      build;
};

/// Adds a model to the registry, after the built-in ones. Call it before
/// reading a scene that names the model (e.g. at the start of main); it is
/// safe to call from any thread. Throws std::invalid_argument when the name
/// is empty or already taken, or `build` is empty.
void registerBodyModel(BodyModel model);

/// Valid values of body.NAME.model: the built-in models, then the
/// registered ones in the order they were registered.
std::vector<std::string> bodyModelNames();

/// Declares every key of a [body.NAME] section for `model` under `prefix`
/// ("body.NAME"): geometry, density, restraints and, for models that need
/// one, the integrator. Throws InputError listing the valid models when
/// `model` is unknown (src names the file).
void declareBodyOptions(po::options_description& d, const std::string& prefix, const std::string& model,
                        const OptionSource& src);

/// Checks the values of a parsed [body.NAME] section (InputError naming the
/// file, key and value).
void validateBodyOptions(const po::variables_map& vm, const OptionSource& src, const std::string& prefix,
                         double l0);

/// Makes the body's particles and the model object. `name` is NAME of [body.NAME].
std::unique_ptr<FloatingBody> buildBody(const std::string& name, const std::string& prefix, BodyBuildContext& ctx);

// ---- helpers for a model's build function

/// Makes the body's particles (Kind::Body) at its initial state, lattice
/// point k with the role and density `particle(k)` gives, in the body's
/// group, and hands their indices to the body (RigidBody::setParticles).
void addBodyParticles(RigidBody& body, BodyBuildContext& ctx,
                      const std::function<std::pair<Role, double>(std::size_t k)>& particle);

/// For a body whose outer ring (layer 0) is Role::Boundary and whose inner
/// layers are Role::Dummy: gives each dummy the ring particle it stands
/// behind (Particles::boundary_of), so that dummies behind a dry ring
/// particle are dry, as behind a tank wall.
void pairDummiesWithRing(const RigidBody& body, Particles& p);

}  // namespace mps2d::bodies
