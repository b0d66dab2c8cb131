#pragma once
// The keys of the scene sections that hold one value each ([domain], [fluid],
// [solver], [time], [health], [output]): one table entry per key
// (config/key_table.hpp) with its unit, description, default, accepted
// values and the field of SceneDescription it fills. The defaults are the
// fields' own (SimulationSettings in core/simulation.hpp, OutputSettings in
// app/scene.hpp), so a scene that sets nothing runs what the library does.
#include <vector>

#include "config/key_table.hpp"

namespace mps2d {

struct SceneDescription;

/// The sections in the order `mps2d options` lists them and parseScene
/// checks them.
const std::vector<KeySection<SceneDescription>>& settingsSections();

}  // namespace mps2d
