#pragma once
// Plausibility rules of a scene: what each key's range cannot see, a scene
// that is physically impossible or almost surely a mistake, checked after
// the geometry (checkGeometry) and before any particle is made. One table of
// rules per component (wavemaker, absorber, gauge, probe, body); each rule
// has a name, a predicate and a message. A rule is an error (InputError,
// exit 2) when no scene could mean it; it is a warning (SceneDescription::
// warnings, printed as "mps2d: warning: ...") when it has a legitimate
// exception, silenced by a key of the [checks] section. scene_rules.cpp
// says per rule which and why. The rules only refuse or warn: they never
// change what a valid scene computes.
#include <string>
#include <vector>

#include "config/options.hpp"

namespace mps2d {

struct SceneDescription;

namespace rules {

/// The [checks] section: one key per warning that silences it.
void declareChecks(po::options_description& d);

struct RuleInfo {
  std::string name;         ///< "wavemaker.room_behind"
  bool warning = false;     ///< false: an error
  std::string silenced_by;  ///< "checks.allow_breaking_waves" for a warning, "" for an error
};
/// Every rule of every table, in the order they are checked.
std::vector<RuleInfo> plausibilityRules();

/// Runs every rule on every section of its kind: throws InputError at the
/// first error ("FILE: key 'K' = 'V': why (rule NAME)", FILE from `src`:
/// "<command line>" for a --set key), appends the warnings not silenced to
/// d.warnings.
void checkPlausibility(SceneDescription& d, const OptionSource& src);

}  // namespace rules
}  // namespace mps2d
