#pragma once
// The keys of the scene sections that hold one value each ([domain], [fluid],
// [solver], [time], [health], [output]) and of the instance sections
// [tank.NAME], [block.NAME], [water.NAME]: one table entry per key
// (config/key_table.hpp) with its unit, description, default, accepted
// values and the field of SceneDescription it fills. The defaults are the
// fields' own (SimulationSettings in core/simulation.hpp, OutputSettings in
// app/scene.hpp), so a scene that sets nothing runs what the library does.
#include <vector>

#include "config/key_table.hpp"

namespace mps2d {

struct SceneDescription;
struct MotionSettings;
struct TankSettings;
struct BlockSettings;
struct WaterSettings;

/// The sections in the order `mps2d options` lists them and parseScene
/// checks them.
const std::vector<KeySection<SceneDescription>>& settingsSections();

/// The keys of one instance section ([tank.NAME], [block.NAME],
/// [water.NAME]; the section name is the kind, "tank"), declared and read
/// under "KIND.NAME". Widths and heights have no range here: they must be
/// whole numbers of l0 (getWholeSpacings), checked once l0 is known.
const KeySection<TankSettings>& tankKeys();
const KeySection<BlockSettings>& blockKeys();
const KeySection<WaterSettings>& waterKeys();
/// The motion keys a tank or block adds after its own. The period's range
/// applies only to a sinusoidal motion, so it is checked by the reader.
const KeySection<MotionSettings>& motionKeys();

}  // namespace mps2d
