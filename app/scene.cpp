#include "scene.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <regex>
#include <sstream>
#include <unordered_map>

#include "bodies/registry.hpp"
#include "bodies/rigid_math.hpp"
#include "flume_scene.hpp"
#include "scene_keys.hpp"
#include "scene_rules.hpp"
#include "core/wall_motion.hpp"

namespace mps2d {

namespace {

// ---- Component option declarations: each component owns its keys. ----
// The one-value sections ([domain] ... [output]) and the tank, block and
// water sections are tables (app/scene_keys.cpp) that give each key's
// default, check and destination at once; the flume's sections and the
// bodies declare their keys with their components and are checked in
// parseScene.

void declareTank(po::options_description& d, const std::string& pre) {
  declareKeys(d, tankKeys(), pre);
  declareKeys(d, motionKeys(), pre);
}

void declareBlock(po::options_description& d, const std::string& pre) {
  declareKeys(d, blockKeys(), pre);
  declareKeys(d, motionKeys(), pre);
}

void declareWater(po::options_description& d, const std::string& pre) { declareKeys(d, waterKeys(), pre); }

struct InstanceKind {
  const char* kind;
  void (*declare)(po::options_description&, const std::string&);
  std::vector<std::string> SceneDescription::*names;
};
const InstanceKind kInstanceKinds[] = {
    {"tank", declareTank, &SceneDescription::tanks},
    {"block", declareBlock, &SceneDescription::blocks},
    {"water", declareWater, &SceneDescription::waters},
    {"wavemaker", flume::declareWavemaker, &SceneDescription::wavemakers},
    {"absorber", flume::declareAbsorber, &SceneDescription::absorbers},
    {"gauge", flume::declareGauge, &SceneDescription::gauges},
    {"probe", flume::declareProbe, &SceneDescription::probes},
};

void declareGlobal(po::options_description& d) {
  for (const auto& section : settingsSections()) declareKeys(d, section);
  rules::declareChecks(d);
}

/// Raw "key = value" pairs of a config text, in order (no checking).
std::vector<std::pair<std::string, std::string>> rawPairs(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  po::options_description none;
  std::vector<std::pair<std::string, std::string>> out;
  try {
    auto parsed = po::parse_config_file(in, none, true);
    for (const auto& o : parsed.options) out.emplace_back(o.string_key, o.value.empty() ? "" : o.value.front());
  } catch (const po::error& e) {
    throw InputError(name + ": " + e.what());
  }
  return out;
}

std::string valueOf(const std::vector<std::pair<std::string, std::string>>& raw, const std::string& key) {
  for (const auto& [k, v] : raw)
    if (k == key) return v;
  return "";
}

/// For an unknown key: a sentence saying where the key does belong, or "".
using UnknownKeyHint = std::function<std::string(const std::string& key)>;

void storeStrict(const std::string& text, const std::string& name, const po::options_description& desc,
                 po::variables_map& vm, const UnknownKeyHint& hint = {}) {
  const auto raw = rawPairs(text, name);
  std::istringstream in(text);
  try {
    po::store(po::parse_config_file(in, desc, false), vm);
  } catch (const po::unknown_option& e) {
    const std::string key = e.get_option_name();
    const std::string where = hint ? hint(key) : "";
    if (!where.empty()) throw InputError(name + ": key '" + key + "' = '" + valueOf(raw, key) + "' " + where);
    throw InputError(name + ": unknown key '" + key + "' = '" + valueOf(raw, key) +
                     "' (run 'mps2d options' for every valid key)");
  } catch (const po::invalid_option_value& e) {
    std::string key = e.get_option_name();
    key.erase(0, key.find_first_not_of('-'));
    throw InputError(conversionError(desc, name, key, valueOf(raw, key)));
  } catch (const po::error_with_option_name& e) {
    throw InputError(name + ": " + e.what());
  } catch (const po::error& e) {
    throw InputError(name + ": " + e.what());
  }
}

/// A scene is a text file: refuse what is not (a byte-order mark Boost
/// would read as part of the first section name, NUL bytes, nothing at all).
void checkSceneText(const std::string& text, const std::string& name) {
  if (text.rfind("\xEF\xBB\xBF", 0) == 0)
    throw InputError(name + ": starts with a UTF-8 byte-order mark (bytes EF BB BF); save the scene as UTF-8 "
                            "without a byte-order mark");
  const auto nul = text.find('\0');
  if (nul != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(nul), '\n');
    const auto bol = text.rfind('\n', nul);
    const auto col = nul - (bol == std::string::npos ? 0 : bol + 1) + 1;
    throw InputError(name + ": contains a NUL byte at line " + std::to_string(line) + ", column " +
                     std::to_string(col) + ": a scene is a text file");
  }
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(name + ": the scene is empty");
}

void checkGeometry(const SceneDescription& d, const OptionSource& src);

/// The sizes that must be whole numbers of l0: the width and height of every
/// tank, block, water block, wavemaker and body.
std::vector<double> latticeSizes(const po::variables_map& vm) {
  static const std::regex size_key(R"((tank|block|water|wavemaker|body)\.[^.]+\.(width|height))");
  std::vector<double> sizes;
  for (const auto& [key, value] : vm)
    if (std::regex_match(key, size_key) && !value.empty()) sizes.push_back(value.as<double>());
  return sizes;
}

/// The series column a section's name goes into, for messages.
std::string columnExample(const std::string& kind, const std::string& inst) {
  if (kind == "gauge" || kind == "probe") return "the series column " + kind + "_" + inst;
  if (kind == "body") return "the series columns " + inst + "_x, " + inst + "_y, ...";
  return "the particle group " + kind + "." + inst;
}

/// A section NAME ends up in series column names (gauge_NAME, probe_NAME,
/// NAME_x: app/runner.cpp seriesLayout), which are HDF5 dataset names and
/// CSV header fields. RunWriter (output/output.cpp) refuses '/', ',', '"' and
/// control characters in a column; python/mps2d/io.py splits the CSV header
/// at ',' and reads a '.' as the old separator; a space or other punctuation
/// would need quoting wherever the column is named (numpy, shells, ParaView).
/// Letters, digits, '_' and '-' pass every one of them.
void checkSectionName(const std::string& kind, const std::string& inst, const std::string& file) {
  auto allowed = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  };
  if (!inst.empty() && std::all_of(inst.begin(), inst.end(), allowed)) return;
  throw InputError(file + ": section [" + kind + "." + inst + "]: the name '" + inst +
                   "' may hold only letters, digits, '_' and '-' (it names " + columnExample(kind, inst) + ")");
}

/// A --set that names a section the scene does not have and lacks one of
/// the section's required keys: almost always a misspelt section name.
[[noreturn]] void sectionNotInScene(const std::string& set, const std::string& section, const std::string& file,
                                    const std::vector<std::string>& existing, const std::string& missing_key) {
  const std::string kind = section.substr(0, section.find('.'));
  std::string list;
  for (const auto& e : existing) list += (list.empty() ? "" : ", ") + ("[" + kind + "." + e + "]");
  throw InputError("<command line>: --set '" + set + "' names the section [" + section + "], which " + file +
                   " does not have (" + (list.empty() ? "it has no [" + kind + ".NAME] section" : "its [" + kind +
                   ".NAME] sections: " + list) + "); a --set adds a section only with all of its required keys, "
                   "and '" + missing_key + "' is not given");
}

/// The section "KIND.NAME" of a key "KIND.NAME.KEY" ("" when it has no two dots).
std::string sectionOf(const std::string& key) {
  const auto dot1 = key.find('.');
  const auto dot2 = dot1 == std::string::npos ? dot1 : key.find('.', dot1 + 1);
  return dot2 == std::string::npos ? "" : key.substr(0, dot2);
}

using RawPairs = std::vector<std::pair<std::string, std::string>>;

/// For a key a body's model does not have: the model that has it ("belongs
/// to model X; this body's model is Y"), rather than "unknown".
UnknownKeyHint otherModelHint(const RawPairs& raw_file, const RawPairs& raw_over, const OptionSource& src) {
  return [raw_file, raw_over, src](const std::string& key) -> std::string {
    const std::string pre = sectionOf(key);
    if (pre.rfind("body.", 0) != 0) return "";
    std::string model = valueOf(raw_over, pre + ".model");
    if (model.empty()) model = valueOf(raw_file, pre + ".model");
    for (const auto& m : bodies::bodyModelNames()) {
      if (m == model) continue;
      po::options_description other;
      bodies::declareBodyOptions(other, pre, m, src);
      if (other.find_nothrow(key, false))
        return "belongs to model " + m + "; this body's model is " + model + " (" + pre + ".model)";
    }
    return "";
  };
}

/// The --set overrides as scene lines, one a line; refuses one that is not a
/// single "section.key=value" line or that holds '#'.
std::string overrideText(const std::vector<std::string>& overrides) {
  std::string override_text;
  for (const auto& o : overrides) {
    if (o.find('=') == std::string::npos || o.find('.') == std::string::npos || o.front() == '=')
      throw InputError("<command line>: --set '" + o + "': expected section.key=value");
    // One override is one line: a newline would smuggle in further keys.
    if (o.find_first_of("\n\r") != std::string::npos)
      throw InputError("<command line>: --set '" + o + "': must be a single line");
    // Read as a scene line, '#' would start a comment and cut the value
    // silently (output.stem=a#b would become a).
    if (o.find('#') != std::string::npos)
      throw InputError("<command line>: --set '" + o + "': holds '#', which starts a comment in a scene and would "
                       "cut the value to '" + o.substr(o.find('=') + 1, o.find('#') - o.find('=') - 1) +
                       "'; no key takes a '#'");
    override_text += o + "\n";
  }
  return override_text;
}

/// Boost's check that every required key is given, with our messages: a
/// section only a --set names is most likely misspelt (sectionNotInScene).
void notifyRequired(po::variables_map& vm, const std::string& name, const std::map<std::string, std::string>& cli_sections,
                    const std::map<std::string, std::vector<std::string>>& file_sections) {
  try {
    po::notify(vm);
  } catch (const po::required_option& e) {
    const std::string key = e.get_option_name().substr(e.get_option_name().find_first_not_of('-'));
    const std::string pre = sectionOf(key);
    if (const auto set = cli_sections.find(pre); set != cli_sections.end()) {
      const auto known = file_sections.find(pre.substr(0, pre.find('.')));
      sectionNotInScene(set->second, pre, name, known == file_sections.end() ? std::vector<std::string>{} : known->second,
                        key);
    }
    throw InputError(name + ": missing required key '" + key + "'");
  } catch (const po::error& e) {
    throw InputError(name + ": " + e.what());
  }
}

/// A tank or water block one particle across holds no fluid a number
/// density (eq 5) or a pressure equation could describe.
void atLeastTwoSpacings(const OptionSource& src, const std::string& pre, const char* key, double v, double l0) {
  checkWholeSpacings(src, pre, key, v, l0);
  if (std::round(v / l0) < 2.0) {
    std::ostringstream why;
    why << "must be at least 2 particle spacings (domain.l0 = " << l0 << " m): one particle across is no fluid";
    badValue(src, joinKey(pre, key), v, why.str());
  }
}

/// A motion's keys: the table's checks, then the period, which matters
/// only when the section moves.
MotionSettings readMotion(const SceneDescription& d, const OptionSource& src, const std::string& pre) {
  MotionSettings m;
  readKeys(d.vm, src, motionKeys(), pre, m);
  if (m.sinusoidal() && !(m.period >= 1e-6 && m.period <= 1e6))
  {
    std::ostringstream why;
    why << "must lie in [" << 1e-6 << ", " << 1e6 << "]";
    badValue(src, joinKey(pre, "period"), m.period, why.str());
  }
  return m;
}

/// The tank, block and water sections, each read by its table and its
/// sizes checked against l0, into SceneDescription's settings; the motions
/// after the bodies' keys (the order the first bad key is reported in).
void readInstanceSettings(SceneDescription& d, const OptionSource& src) {
  const double l0 = d.sim.l0;
  for (const auto& name : d.tanks) {
    const std::string pre = "tank." + name;
    TankSettings t;
    t.name = name;
    readKeys(d.vm, src, tankKeys(), pre, t);
    atLeastTwoSpacings(src, pre, "width", t.width, l0);
    atLeastTwoSpacings(src, pre, "height", t.height, l0);
    d.tank_settings.push_back(t);
  }
  for (const auto& name : d.blocks) {
    const std::string pre = "block." + name;
    BlockSettings b;
    b.name = name;
    readKeys(d.vm, src, blockKeys(), pre, b);
    checkWholeSpacings(src, pre, "width", b.width, l0);
    checkWholeSpacings(src, pre, "height", b.height, l0);
    d.block_settings.push_back(b);
  }
  for (const auto& name : d.waters) {
    const std::string pre = "water." + name;
    WaterSettings w;
    w.name = name;
    readKeys(d.vm, src, waterKeys(), pre, w);
    atLeastTwoSpacings(src, pre, "width", w.width, l0);
    atLeastTwoSpacings(src, pre, "height", w.height, l0);
    d.water_settings.push_back(w);
  }
  for (const auto& b : d.bodies) bodies::validateBodyOptions(d.vm, src, "body." + b, l0);
  for (auto& t : d.tank_settings) t.motion = readMotion(d, src, "tank." + t.name);
  for (auto& b : d.block_settings) b.motion = readMotion(d, src, "block." + b.name);
  flume::validate(d, src);
}

/// The one-value sections [domain] ... [output]: each key checked and
/// assigned by its table entry (app/scene_keys.cpp), in table order, then the
/// checks that involve two keys, in this order.
void readSettings(SceneDescription& d, OptionSource& src) {
  for (const auto& section : settingsSections()) readKeys(d.vm, src, section, d);
  const SimulationSettings& s = d.sim;
  // The neighbour lists reach re_laplacian plus solver.neighbor_skin
  // (core/simulation.cpp), so eq 5's sum needs its radius within that.
  if (s.re_lap < s.re_n) badValue(src, "solver.re_laplacian", s.re_lap, "must not be smaller than solver.re_number_density");
  if (s.surface_gradient_own_density && s.gradient == GradientForm::Corrected)
    badValue(src, "solver.surface_gradient", "own_density",
             "applies to solver.gradient = minimum; the corrected gradient's moment matrix already normalises");
  // An adaptive step never exceeds dt, so dt_min >= dt would stop the run at step 1.
  if (s.time.adaptive && !(s.time.dt_min < s.time.dt))
    badValue(src, "time.dt_min", s.time.dt_min, "must be below time.dt (the largest adaptive step)");
  if (d.output.stem.empty() || d.output.stem.find('/') != std::string::npos)
    badValue(src, "output.stem", d.output.stem, "must be a plain file name");
  // Said with an off-lattice size of an instance section (getWholeSpacings).
  src.lattice_hint = latticeHint(latticeSizes(d.vm), s.l0);
}

}  // namespace

std::string SceneDescription::resolvedOptions() const {
  std::ostringstream s;
  for (const auto& [k, v] : vm) s << k << " = " << optionValueText(v.value()) << "\n";
  return s.str();
}

SceneDescription parseScene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  SceneDescription d;
  d.path = name;
  d.text = text;
  OptionSource src{name};

  // Pass 1: which instance sections exist (file and overrides).
  checkSceneText(text, name);
  const std::string override_text = overrideText(overrides);
  po::options_description desc("mps2d scene options");
  declareGlobal(desc);
  // A body's keys depend on its model, so the model is read first (an
  // override of body.NAME.model wins, as for every key).
  const auto raw_file = rawPairs(text, name), raw_over = rawPairs(override_text, "<command line>");
  for (const auto& kv : raw_over) src.command_line_keys.push_back(kv.first);
  // Sections only a --set names, with that --set (for the message when a
  // required key is then missing), and the file's own sections by kind.
  std::map<std::string, std::string> cli_sections;
  std::map<std::string, std::vector<std::string>> file_sections;
  auto collect = [&](const std::vector<std::pair<std::string, std::string>>& raw, bool from_set) {
    for (const auto& [key, value] : raw) {
      const auto dot1 = key.find('.');
      const auto dot2 = key.find('.', dot1 + 1);
      if (dot2 == std::string::npos) continue;
      const std::string kind = key.substr(0, dot1), inst = key.substr(dot1 + 1, dot2 - dot1 - 1);
      const bool instance = kind == "body" || std::any_of(std::begin(kInstanceKinds), std::end(kInstanceKinds),
                                                          [&](const InstanceKind& ik) { return kind == ik.kind; });
      if (!instance) continue;
      checkSectionName(kind, inst, from_set ? "<command line>" : name);
      auto& known = file_sections[kind];
      if (!from_set && std::find(known.begin(), known.end(), inst) == known.end()) known.push_back(inst);
      if (from_set && std::find(known.begin(), known.end(), inst) == known.end())
        cli_sections.emplace(kind + "." + inst, key + "=" + value);
      if (kind == "body" && std::find(d.bodies.begin(), d.bodies.end(), inst) == d.bodies.end()) {
        const std::string pre = "body." + inst;
        std::string model = valueOf(raw_over, pre + ".model");
        const bool from_cli = !model.empty();
        if (!from_cli) model = valueOf(raw_file, pre + ".model");
        if (model.empty() && cli_sections.count(pre))
          sectionNotInScene(cli_sections[pre], pre, name, file_sections["body"], pre + ".model");
        if (model.empty()) throw InputError(name + ": missing required key '" + pre + ".model'");
        bodies::declareBodyOptions(desc, pre, model, from_cli ? OptionSource{"<command line>"} : src);
        d.bodies.push_back(inst);
      }
      for (const auto& ik : kInstanceKinds) {
        auto& names = d.*(ik.names);
        if (kind == ik.kind && std::find(names.begin(), names.end(), inst) == names.end()) {
          names.push_back(inst);
          ik.declare(desc, kind + "." + inst);
        }
      }
    }
  };
  collect(raw_file, false);
  collect(raw_over, true);

  const UnknownKeyHint other_model = otherModelHint(raw_file, raw_over, src);
  // Pass 2: strict. Overrides first: Boost keeps the first value stored.
  storeStrict(override_text, "<command line>", desc, d.vm, other_model);
  storeStrict(text, name, desc, d.vm, other_model);
  notifyRequired(d.vm, name, cli_sections, file_sections);

  // Semantic checks and settings. Non-finite numbers first, for every double
  // key at once (each component's range checks then see finite values).
  requireFinite(d.vm, src);
  readSettings(d, src);
  readInstanceSettings(d, src);
  if (d.waters.empty()) throw InputError(name + ": the scene declares no [water.NAME] section: there is no fluid");
  checkGeometry(d, src);
  rules::checkPlausibility(d, src);
  return d;
}

SceneDescription readScene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  const std::string name = file.string();
  std::error_code ec;
  const auto st = fs::status(file, ec);
  if (st.type() == fs::file_type::not_found) throw InputError(name + ": no such scene file");
  if (ec) throw InputError(name + ": cannot open the scene file: " + ec.message());
  if (fs::is_directory(st)) throw InputError(name + ": is a directory, not a scene file");
  // A device or pipe could be endless (/dev/zero) or block forever.
  if (!fs::is_regular_file(st)) throw InputError(name + ": is not a regular file (a device, pipe or socket), not a scene file");
  constexpr std::uintmax_t kMaxSceneBytes = 16u << 20;
  const auto size = fs::file_size(file, ec);
  if (!ec && size > kMaxSceneBytes)
    throw InputError(name + ": is " + std::to_string(size) + " bytes; a scene is a text file of at most 16 MiB");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(name + ": cannot open the scene file: " + std::strerror(errno));
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxSceneBytes) throw InputError(name + ": is larger than 16 MiB; a scene is a text file");
  }
  if (in.bad()) throw InputError(name + ": cannot read the scene file: " + std::strerror(errno));
  return parseScene(text, name, overrides);
}

namespace {
// One line per key, as it is written in a scene: "key = default  description [unit]".
void listOptions(std::ostream& out, const std::string& title, const po::options_description& d) {
  out << title << "\n";
  for (const auto& o : d.options()) {
    std::string param = o->format_parameter();  // "arg (=0.97)" or "arg"
    const auto at = param.find("(=");
    const std::string def = at != std::string::npos     ? param.substr(at + 2, param.size() - at - 3)
                            : o->semantic()->is_required() ? "(required)"
                                                           : "(not set)";
    out << "  " << o->long_name() << " = " << def << "\n      " << o->description() << "\n";
  }
  out << "\n";
}
}  // namespace

std::string describeAllOptions() {
  std::ostringstream s;
  s << "mps2d scene options. A scene is an INI file: [section] then key = value.\n"
       "Sections KIND.NAME ([tank.main], [water.column], [body.barge]) may appear any number of times.\n\n";
  po::options_description g;
  declareGlobal(g);
  listOptions(s, "[domain] [fluid] [solver] [time] [health] [output] [checks]", g);
  for (const auto& ik : kInstanceKinds) {
    po::options_description k;
    ik.declare(k, std::string(ik.kind) + ".NAME");
    listOptions(s, std::string("[") + ik.kind + ".NAME]", k);
  }
  for (const auto& m : bodies::bodyModelNames()) {
    po::options_description k;
    bodies::declareBodyOptions(k, "body.NAME", m, OptionSource{"mps2d options"});
    listOptions(s, "[body.NAME] with model = " + m, k);
  }
  return s.str();
}

// ---- Geometry and resource checks, before any particle is made ----

namespace {

/// Layers of solid particles around a tank's inner box (walls + dummies).
long tankLayers(const SceneDescription& d, const TankSettings& t) {
  int dl = t.dummy_layers;
  if (dl == 0) dl = static_cast<int>(std::floor(d.sim.re_n + 1e-9));  // fills the wall particles' re_n (Fig. 6)
  return t.wall_layers + dl;
}

/// A length in whole spacings, as a double: before the resource check a
/// scene may ask for more than a long holds.
double spacings(const SceneDescription& d, double length) { return std::round(length / d.sim.l0); }
/// Same, for a key of a section the tables do not read (a body's).
double spacings(const SceneDescription& d, const std::string& pre, const char* key) {
  return spacings(d, getOption<double>(d.vm, pre, key));
}

/// A rectangle, possibly rotated: a water block, a block, a body, one wall of a tank.
struct Box {
  std::string what;  ///< "[water.body]", "the left wall of [tank.main]"
  Vec2 centre;
  Vec2 half;           ///< half width, half height
  double angle = 0.0;  ///< [rad], counter-clockwise
  std::string owner;   ///< the section (walls of one tank never overlap each other)

  Vec2 axis(int k) const {
    return k == 0 ? Vec2(std::cos(angle), std::sin(angle)) : Vec2(-std::sin(angle), std::cos(angle));
  }
  std::array<Vec2, 4> corners() const {
    std::array<Vec2, 4> c;
    int n = 0;
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0}) c[n++] = centre + bodies::rotate(Vec2(sx * half.x(), sy * half.y()), angle);
    return c;
  }
  Vec2 lo() const {
    Vec2 m = corners()[0];
    for (const auto& c : corners()) m = m.cwiseMin(c);
    return m;
  }
  Vec2 hi() const {
    Vec2 m = corners()[0];
    for (const auto& c : corners()) m = m.cwiseMax(c);
    return m;
  }
  std::string extent() const {
    std::ostringstream s;
    s << what << " (x " << lo().x() << " .. " << hi().x() << " m, y " << lo().y() << " .. " << hi().y() << " m";
    if (angle != 0.0) s << ", turned " << angle * 180.0 / bodies::kPi << " deg";
    s << ")";
    return s.str();
  }
  /// Is p inside (tol: how far outside still counts as inside)?
  bool contains(const Vec2& p, double tol) const {
    const Vec2 q = p - centre;
    return std::abs(q.dot(axis(0))) <= half.x() + tol && std::abs(q.dot(axis(1))) <= half.y() + tol;
  }
};

Box axisBox(const std::string& what, const std::string& owner, double x0, double y0, double x1, double y1) {
  return Box{what, Vec2(0.5 * (x0 + x1), 0.5 * (y0 + y1)), Vec2(0.5 * (x1 - x0), 0.5 * (y1 - y0)), 0.0, owner};
}

/// Do a and b share an area deeper than tol? Separating axes of two rectangles.
bool overlap(const Box& a, const Box& b, double tol) {
  const Vec2 dc = b.centre - a.centre;
  auto radius = [](const Box& r, const Vec2& n) {
    return r.half.x() * std::abs(r.axis(0).dot(n)) + r.half.y() * std::abs(r.axis(1).dot(n));
  };
  for (const Box* s : {&a, &b})
    for (int k = 0; k < 2; ++k) {
      const Vec2 n = s->axis(k);
      if (std::abs(dc.dot(n)) >= radius(a, n) + radius(b, n) - tol) return false;
    }
  return true;
}

struct Tank {
  std::string name;
  double x0, y0, x1, y1;  ///< inner box
  bool open;
  std::vector<Box> walls;
};

Tank tankGeometry(const SceneDescription& d, const TankSettings& t) {
  const std::string sec = "[tank." + t.name + "]";
  Tank k;
  k.name = sec;
  k.x0 = t.x;
  k.y0 = t.y;
  k.x1 = k.x0 + spacings(d, t.width) * d.sim.l0;
  k.y1 = k.y0 + spacings(d, t.height) * d.sim.l0;
  k.open = t.open_top;
  const double th = tankLayers(d, t) * d.sim.l0;
  const double top = k.open ? k.y1 : k.y1 + th;
  k.walls.push_back(axisBox("the left wall of " + sec, sec, k.x0 - th, k.y0 - th, k.x0, top));
  k.walls.push_back(axisBox("the right wall of " + sec, sec, k.x1, k.y0 - th, k.x1 + th, top));
  k.walls.push_back(axisBox("the floor of " + sec, sec, k.x0, k.y0 - th, k.x1, k.y0));
  if (!k.open) k.walls.push_back(axisBox("the lid of " + sec, sec, k.x0, k.y1, k.x1, k.y1 + th));
  return k;
}

/// A water block's or block's rectangle, its sizes whole spacings.
Box latticeBox(const SceneDescription& d, const std::string& sec, double x0, double y0, double width, double height) {
  return axisBox(sec, sec, x0, y0, x0 + spacings(d, width) * d.sim.l0, y0 + spacings(d, height) * d.sim.l0);
}
Box waterBox(const SceneDescription& d, const WaterSettings& w) {
  return latticeBox(d, "[water." + w.name + "]", w.x, w.y, w.width, w.height);
}
Box blockBox(const SceneDescription& d, const BlockSettings& b) {
  return latticeBox(d, "[block." + b.name + "]", b.x, b.y, b.width, b.height);
}

Box bodyBox(const SceneDescription& d, const std::string& b) {
  const std::string pre = "body." + b;
  const auto& vm = d.vm;
  return Box{"[" + pre + "]", Vec2(getOption<double>(vm, pre, "x"), getOption<double>(vm, pre, "y")),
             0.5 * d.sim.l0 * Vec2(spacings(d, pre, "width"), spacings(d, pre, "height")),
             bodies::degToRad(getOption<double>(vm, pre, "angle")), "[" + pre + "]"};
}

/// How far `b` reaches outside tank t's inner box (0 when inside), and where.
double outside(const Box& b, const Tank& t, std::string& where) {
  const Vec2 lo = b.lo(), hi = b.hi();
  std::ostringstream s;
  double worst = 0.0;
  auto note = [&](double by, const std::string& text) {
    if (by > worst) {
      worst = by;
      s.str("");
      s << text;
    }
  };
  std::ostringstream l, r, f, u;
  l << "it reaches x = " << lo.x() << " m, past the left wall at x = " << t.x0 << " m";
  r << "it reaches x = " << hi.x() << " m, past the right wall at x = " << t.x1 << " m";
  f << "it reaches y = " << lo.y() << " m, below the floor at y = " << t.y0 << " m";
  u << "it reaches y = " << hi.y() << " m, above " << (t.open ? "the top of the walls" : "the lid") << " at y = " << t.y1
    << " m";
  note(t.x0 - lo.x(), l.str());
  note(hi.x() - t.x1, r.str());
  note(t.y0 - lo.y(), f.str());
  note(hi.y() - t.y1, u.str());
  where = s.str();
  return worst;
}

std::string count(double n) {
  std::ostringstream s;
  s.precision(3);
  s << n;
  return s.str();
}

/// Machine memory: physical pages, or the cgroup's limit when lower.
double machineMemoryBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  double m = pages > 0 && page > 0 ? double(pages) * double(page) : std::numeric_limits<double>::infinity();
  std::ifstream cg("/sys/fs/cgroup/memory.max");
  std::string limit;
  if (cg >> limit && limit != "max") {
    char* end = nullptr;
    const double v = std::strtod(limit.c_str(), &end);
    if (end && *end == '\0' && v > 0.0) m = std::min(m, v);
  }
  return m;
}

// Coordinates: far from the origin, lattice points l0 apart differ only in
// the last digits of a double (at 1e16 l0, x + l0 == x). Beyond 1e9 l0 the
// spacing is below 1e-9 of the coordinate and distances r_ij (eqs 3-6)
// lose more than half their digits.
constexpr double kMaxCoordinateInL0 = 1e9;

/// The farthest a section's particles get from the origin: its corner
/// max(|x|, |y|) + size, plus the amplitude `a` of its motion; the message
/// blames the largest of those keys.
void farCheck(const OptionSource& src, double l0, const std::string& pre, double x0, double y0, double size,
              double amplitude) {
  const double x = std::abs(x0), y = std::abs(y0), a = std::abs(amplitude);
  const double mag = std::max(x, y) + size + a;
  if (!(mag > kMaxCoordinateInL0 * l0)) return;
  const char* key = a > std::max(x, y) ? "amplitude" : (x >= y ? "x" : "y");
  std::ostringstream why;
  why << "puts particles " << mag << " m from the origin, more than 1e9 particle spacings (domain.l0 = " << l0
      << " m): the spacing is " << l0 / mag << " of the coordinate and particles l0 apart would not be told "
      << "apart in double precision; place the scene near the origin";
  badValue(src, joinKey(pre, key), key[0] == 'a' ? amplitude : (key[0] == 'x' ? x0 : y0), why.str());
}

/// The amplitude a moving section's particles reach beyond their place.
double excursion(const MotionSettings& m) { return m.sinusoidal() ? m.amplitude : 0.0; }

void checkCoordinates(const SceneDescription& d, const OptionSource& src) {
  const double l0 = d.sim.l0;
  for (const auto& t : d.tank_settings)
    farCheck(src, l0, "tank." + t.name, t.x, t.y,
             std::max(spacings(d, t.width), spacings(d, t.height)) * l0 + tankLayers(d, t) * l0, excursion(t.motion));
  for (const auto& b : d.block_settings)
    farCheck(src, l0, "block." + b.name, b.x, b.y, std::max(spacings(d, b.width), spacings(d, b.height)) * l0,
             excursion(b.motion));
  for (const auto& w : d.water_settings)
    farCheck(src, l0, "water." + w.name, w.x, w.y, std::max(spacings(d, w.width), spacings(d, w.height)) * l0, 0.0);
  for (const auto& b : d.bodies) {
    const std::string pre = "body." + b;
    farCheck(src, l0, pre, getOption<double>(d.vm, pre, "x"), getOption<double>(d.vm, pre, "y"),
             bodyBox(d, b).half.norm(), 0.0);
  }
}

void checkGeometry(const SceneDescription& d, const OptionSource& src) {
  const std::string& file = d.path;
  const double l0 = d.sim.l0;
  const auto& vm = d.vm;
  checkCoordinates(d, src);

  // Resources, from the section sizes alone: refuse at once what could not
  // be built, rather than building for minutes or running out of memory.
  const ParticleEstimate est = estimateParticles(d);
  const int max_particles = getOption<int>(vm, "domain", "max_particles");
  const double memory = machineMemoryBytes();
  if (est.total > max_particles || est.bytes > memory) {
    std::ostringstream s;
    s << file << ": the scene would make about " << count(est.total) << " particles (";
    for (std::size_t i = 0; i < est.parts.size(); ++i)
      s << (i ? ", " : "") << "[" << est.parts[i].first << "] " << count(est.parts[i].second);
    s << ", at domain.l0 = " << l0 << " m) and need about " << count(est.bytes / 1e9) << " GB of memory (about "
      << kBytesPerParticle / 1000.0 << " kB per particle); ";
    if (est.total > max_particles)
      s << "that is more than domain.max_particles = " << max_particles
        << " (raise it with --set domain.max_particles=N if the machine can hold it)";
    else
      s << "this machine has " << count(memory / 1e9) << " GB";
    throw InputError(s.str());
  }

  // Placement. Solids (tank walls, blocks, bodies) must not overlap: their
  // lattices would put particles on or within a fraction of l0 of one
  // another. Water may overlap blocks and bodies (those lattice points are
  // not made: a body floats in the water it displaces) but must lie in a
  // tank when the scene has one, as must a body. Touching is allowed
  // (particles of the two sides are then l0 apart).
  const double tol = 1e-6 * l0;
  std::vector<Tank> tanks;
  for (const auto& t : d.tank_settings) tanks.push_back(tankGeometry(d, t));
  std::vector<Box> solids;
  for (const auto& t : tanks) solids.insert(solids.end(), t.walls.begin(), t.walls.end());
  for (const auto& b : d.block_settings) solids.push_back(blockBox(d, b));
  for (const auto& b : d.bodies) solids.push_back(bodyBox(d, b));

  auto mustBeInATank = [&](const Box& b) {
    if (tanks.empty()) return;
    const Tank* best = nullptr;
    std::string where, best_where;
    double least = std::numeric_limits<double>::infinity();
    for (const auto& t : tanks) {
      const double by = outside(b, t, where);
      if (by < least) least = by, best = &t, best_where = where;
    }
    if (least <= tol) return;
    std::ostringstream s;
    s << file << ": " << b.extent() << " is not inside " << best->name << " (inner box x " << best->x0 << " .. "
      << best->x1 << " m, y " << best->y0 << " .. " << best->y1 << " m): " << best_where;
    throw InputError(s.str());
  };
  std::vector<Box> waters;
  for (const auto& w : d.water_settings) waters.push_back(waterBox(d, w));
  for (const auto& w : waters) mustBeInATank(w);
  for (const auto& b : d.bodies) mustBeInATank(bodyBox(d, b));

  for (std::size_t i = 0; i < solids.size(); ++i)
    for (std::size_t j = i + 1; j < solids.size(); ++j)
      if (solids[i].owner != solids[j].owner && overlap(solids[i], solids[j], tol))
        throw InputError(file + ": " + solids[j].extent() + " overlaps " + solids[i].extent() +
                         ": their particles would lie on top of one another");

  // A water block wholly inside one solid would make no particle.
  for (const auto& w : waters)
    for (const auto& s : solids) {
      bool inside = true;
      for (const auto& c : w.corners()) inside = inside && s.contains(c, tol);
      if (inside)
        throw InputError(file + ": " + w.extent() + " lies entirely inside " + s.extent() +
                         ": no water particle would be made");
    }
}

}  // namespace

ParticleEstimate estimateParticles(const SceneDescription& d) {
  ParticleEstimate e;
  auto add = [&](const std::string& what, double n) {
    e.parts.emplace_back(what, n);
    e.total += n;
  };
  for (const auto& t : d.tank_settings) {
    const double nx = spacings(d, t.width), ny = spacings(d, t.height);
    const double L = double(tankLayers(d, t));
    const double outer_y = t.open_top ? ny + L : ny + 2 * L;
    add("tank." + t.name, (nx + 2 * L) * outer_y - nx * ny);
  }
  for (const auto& b : d.block_settings) add("block." + b.name, spacings(d, b.width) * spacings(d, b.height));
  for (const auto& b : d.bodies)
    add("body." + b, spacings(d, "body." + b, "width") * spacings(d, "body." + b, "height"));
  for (const auto& w : d.water_settings) add("water." + w.name, spacings(d, w.width) * spacings(d, w.height));
  e.bytes = e.total * kBytesPerParticle;
  return e;
}

// ---- Geometry ----

namespace {

/// Polled once per lattice row: a signal during a long build stops it.
void checkStop(const std::atomic<bool>* stop) {
  if (stop && stop->load()) throw BuildInterrupted("interrupted while building the scene");
}

struct SolidBuilder {
  Particles& p;
  std::vector<std::unique_ptr<KinematicDriver>>& drivers;
  const SceneDescription& d;
  const std::atomic<bool>* stop;
  int group = 0;
  std::vector<std::string> group_names = {};  ///< [g] names group g

  double rho = 0.0;  ///< fluid.density, which the solid particles carry

  void addDriverIfMoving(const std::string& pre, const MotionSettings& m, const std::vector<std::size_t>& idx) {
    if (!m.sinusoidal()) return;
    std::vector<Vec2> ref;
    for (auto i : idx) ref.push_back(p.pos[i]);
    const Vec2 e = m.direction == "x" ? Vec2(1, 0) : Vec2(0, 1);
    drivers.push_back(std::make_unique<SinusoidalMotion>(pre, idx, ref, m.amplitude, m.period, e));
  }

  // Each dummy stands behind the nearest wall particle of its group; it is
  // dry when that wall particle is on the free surface (DummyPressure). Of
  // equally near walls the first in index order (deterministic). The walls
  // are hashed into cells of 2 l0 and searched ring by ring outwards from
  // the dummy's cell: a double loop over dummies and walls is quadratic in
  // the perimeter (hours for a tank 1 km long at l0 = 1 cm).
  void linkDummies(const std::vector<std::size_t>& idx) {
    const double h = 2.0 * d.sim.l0;
    auto cellOf = [h](const Vec2& x) {
      return std::pair<long, long>{static_cast<long>(std::floor(x.x() / h)), static_cast<long>(std::floor(x.y() / h))};
    };
    auto key = [](long cx, long cy) { return (static_cast<std::uint64_t>(cx) << 32) ^ static_cast<std::uint32_t>(cy); };
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
    long lox = std::numeric_limits<long>::max(), loy = lox, hix = std::numeric_limits<long>::min(), hiy = hix;
    for (auto i : idx)
      if (p.role[i] == Role::Boundary) {
        const auto [cx, cy] = cellOf(p.pos[i]);
        cells[key(cx, cy)].push_back(i);
        lox = std::min(lox, cx), hix = std::max(hix, cx), loy = std::min(loy, cy), hiy = std::max(hiy, cy);
      }
    if (cells.empty()) return;
    std::size_t n = 0;
    for (auto i : idx) {
      if (p.role[i] != Role::Dummy) continue;
      if (++n % 4096 == 0) checkStop(stop);
      const auto [cx, cy] = cellOf(p.pos[i]);
      // Beyond this ring there is no wall cell at all.
      const long last = std::max({std::abs(cx - lox), std::abs(cx - hix), std::abs(cy - loy), std::abs(cy - hiy)});
      std::size_t best = std::numeric_limits<std::size_t>::max();
      double bd = std::numeric_limits<double>::infinity();
      auto visit = [&](long x, long y) {
        const auto it = cells.find(key(x, y));
        if (it == cells.end()) return;
        for (auto w : it->second) {
          const double dd = (p.pos[w] - p.pos[i]).squaredNorm();
          if (dd < bd - 1e-12 * bd || (dd <= bd + 1e-12 * bd && w < best)) bd = dd, best = w;
        }
      };
      for (long r = 0; r <= last; ++r) {
        for (long x = cx - r; x <= cx + r; ++x) {
          visit(x, cy - r);
          if (r > 0) visit(x, cy + r);
        }
        for (long y = cy - r + 1; y <= cy + r - 1; ++y) {
          visit(cx - r, y);
          visit(cx + r, y);
        }
        // Points in ring r + 1 are at least r h away.
        if (std::isfinite(bd) && double(r) * h > std::sqrt(bd) * (1.0 + 1e-9)) break;
      }
      p.boundary_of[i] = static_cast<std::int64_t>(best);
    }
  }

  void add(const Vec2& x, int layer, int wall_layers, std::vector<std::size_t>& idx) {
    const bool wall = layer < wall_layers;
    idx.push_back(p.add(wall ? Kind::Wall : Kind::Dummy, wall ? Role::Boundary : Role::Dummy, x, Vec2::Zero(),
                        rho, group));
  }

  // Walls around the inner box at x0 - (k+1/2) l0 etc.; layer = Chebyshev
  // distance (in particles) from the inner box, minus one.
  void tank(const TankSettings& t) {
    const std::string pre = "tank." + t.name;
    const double l0 = d.sim.l0;
    const double x0 = t.x, y0 = t.y;
    const long nx = std::lround(t.width / l0);
    const long ny = std::lround(t.height / l0);
    const int wl = t.wall_layers;
    const long L = tankLayers(d, t);
    const bool open = t.open_top;
    std::vector<std::size_t> idx;
    for (long j = -L; j < (open ? ny : ny + L); ++j, checkStop(stop))
      for (long i = -L; i < nx + L; ++i) {
        const long ox = i < 0 ? -i : (i >= nx ? i - nx + 1 : 0);
        const long oy = j < 0 ? -j : (j >= ny ? j - ny + 1 : 0);
        const long layer = std::max(ox, oy) - 1;
        if (layer < 0) continue;
        add(Vec2(x0 + (i + 0.5) * l0, y0 + (j + 0.5) * l0), static_cast<int>(layer), wl, idx);
      }
    linkDummies(idx);
    addDriverIfMoving(pre, t.motion, idx);
    group_names.push_back(pre);
    ++group;
  }

  void block(const BlockSettings& b) {
    const std::string pre = "block." + b.name;
    const double l0 = d.sim.l0;
    const double x0 = b.x, y0 = b.y;
    const long nx = std::lround(b.width / l0);
    const long ny = std::lround(b.height / l0);
    const int wl = b.wall_layers;
    std::vector<std::size_t> idx;
    for (long j = 0; j < ny; ++j, checkStop(stop))
      for (long i = 0; i < nx; ++i) {
        const long layer = std::min({i, j, nx - 1 - i, ny - 1 - j});
        add(Vec2(x0 + (i + 0.5) * l0, y0 + (j + 0.5) * l0), static_cast<int>(layer), wl, idx);
      }
    linkDummies(idx);
    addDriverIfMoving(pre, b.motion, idx);
    group_names.push_back(pre);
    ++group;
  }
};

/// The solids a body's wall contact meets (bodies/wall_contact.hpp): every
/// tank's inner box and every block that stands still (a moving one's faces
/// are not where the contact would look for them).
std::vector<bodies::ContactSolid> contactSolids(const SceneDescription& d) {
  std::vector<bodies::ContactSolid> out;
  for (const auto& t : d.tank_settings) {
    if (t.motion.motion != "none") continue;
    const Tank k = tankGeometry(d, t);
    bodies::ContactSolid c;
    c.side = bodies::ContactSolid::Side::Inside;
    c.lo = Vec2(k.x0, k.y0);
    c.hi = Vec2(k.x1, k.y1);
    c.thickness = double(tankLayers(d, t)) * d.sim.l0;
    c.open_top = k.open;
    out.push_back(c);
  }
  for (const auto& b : d.block_settings) {
    if (b.motion.motion != "none") continue;
    const Box x = blockBox(d, b);
    bodies::ContactSolid c;
    c.side = bodies::ContactSolid::Side::Outside;
    c.lo = x.lo();
    c.hi = x.hi();
    out.push_back(c);
  }
  return out;
}

/// The water blocks' lattices, in file order, as fluid particles after the
/// solids in `p`: points nearer than domain.clearance to a solid particle or
/// to an earlier block's water are not made.
void fillWater(const SceneDescription& d, Particles& p, const std::atomic<bool>* stop) {
  const double l0 = d.sim.l0;
  const double clear = getOption<double>(d.vm, "domain", "clearance") * l0;
  const double rho = getOption<double>(d.vm, "fluid", "density");
  CellGrid grid;
  std::vector<Vec2> solid(p.pos.begin(), p.pos.end());
  auto tooClose = [&](const Vec2& x, const std::vector<Vec2>& pts, const CellGrid& g) {
    if (pts.empty()) return false;
    const std::size_t c = g.cellOf(x);
    const long cx = static_cast<long>(c % g.nx()), cy = static_cast<long>(c / g.nx());
    for (long yy = std::max(0L, cy - 1); yy <= std::min(long(g.ny()) - 1, cy + 1); ++yy)
      for (long xx = std::max(0L, cx - 1); xx <= std::min(long(g.nx()) - 1, cx + 1); ++xx) {
        const std::size_t cc = static_cast<std::size_t>(yy) * g.nx() + static_cast<std::size_t>(xx);
        for (std::size_t k = g.start()[cc]; k < g.start()[cc + 1]; ++k)
          if ((pts[g.sorted()[k]] - x).norm() < clear) return true;
      }
    return false;
  };
  if (!solid.empty()) {
    // Any cell of at least `clear` serves the 3 x 3 search; walls are sparse
    // in a large tank, so the cells are made large enough that CellGrid's
    // guard against a spread-out cloud (64 cells per point) never trips.
    Vec2 lo = solid.front(), hi = solid.front();
    for (const auto& x : solid) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    const double area = (hi.x() - lo.x() + l0) * (hi.y() - lo.y() + l0);
    grid.build(solid, std::max({clear, l0, std::sqrt(area / (16.0 * double(solid.size())))}));
  }
  std::vector<Vec2> water;
  for (const auto& w : d.water_settings) {
    const double x0 = w.x, y0 = w.y;
    const long nx = std::lround(w.width / l0);
    const long ny = std::lround(w.height / l0);
    CellGrid wg;
    std::vector<Vec2> before = water;
    if (!before.empty()) wg.build(before, std::max(clear, l0));
    for (long j = 0; j < ny; ++j, checkStop(stop))
      for (long i = 0; i < nx; ++i) {
        const Vec2 x(x0 + (i + 0.5) * l0, y0 + (j + 0.5) * l0);
        if (tooClose(x, solid, grid) || tooClose(x, before, wg)) continue;
        water.push_back(x);
      }
  }
  if (water.empty()) throw InputError(d.path + ": the water blocks are entirely covered by solids: there is no fluid");
  for (const auto& x : water) p.add(Kind::Fluid, Role::Fluid, x, Vec2::Zero(), rho, -1);
}

}  // namespace

BuiltScene buildScene(const SceneDescription& d, const std::atomic<bool>* stop) {
  checkStop(stop);
  Particles p;
  std::vector<std::unique_ptr<KinematicDriver>> drivers;
  SolidBuilder sb{p, drivers, d, stop};
  sb.rho = getOption<double>(d.vm, "fluid", "density");
  for (const auto& t : d.tank_settings) sb.tank(t);
  for (const auto& b : d.block_settings) sb.block(b);
  flume::addWavemakers(d, p, sb.group, drivers);  // one group each, in order
  for (const auto& w : d.wavemakers) sb.group_names.push_back("wavemaker." + w);
  const OptionSource src{d.path};
  std::vector<std::unique_ptr<FloatingBody>> made_bodies;
  const auto contact = contactSolids(d);
  for (const auto& b : d.bodies) {
    checkStop(stop);
    bodies::BodyBuildContext ctx{p, d.vm, src, d.sim.l0, d.sim.re_n, getOption<double>(d.vm, "fluid", "density"),
                                 sb.group++, contact, d.sim.time.dt};
    made_bodies.push_back(bodies::buildBody(b, "body." + b, ctx));
    sb.group_names.push_back("body." + b);
  }
  if (sb.group_names.size() != static_cast<std::size_t>(sb.group))
    throw std::logic_error("buildScene: " + std::to_string(sb.group) + " particle groups but " +
                           std::to_string(sb.group_names.size()) + " group names");

  fillWater(d, p, stop);

  SimulationSettings s = d.sim;
  Vec2 lo = p.pos[0], hi = p.pos[0];
  for (const auto& x : p.pos) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  double amp = 0.0;
  for (const auto& t : d.tank_settings) amp = std::max(amp, std::abs(t.motion.amplitude));
  for (const auto& b : d.block_settings) amp = std::max(amp, std::abs(b.motion.amplitude));
  amp = std::max(amp, flume::maxWavemakerExcursion(d));
  const double margin = getOption<double>(d.vm, "domain", "escape_margin") + amp;
  s.domain_lo = lo - Vec2(margin, margin);
  s.domain_hi = hi + Vec2(margin, margin);

  checkStop(stop);
  BuiltScene out;
  out.group_names = std::move(sb.group_names);
  out.sim = std::make_unique<Simulation>(s, std::move(p));
  for (auto& dr : drivers) out.sim->addDriver(std::move(dr));
  for (auto& b : made_bodies) out.sim->addBody(std::move(b));
  out.sim->refreshNeighbors();
  checkStop(stop);
  flume::addInstruments(d, out);
  return out;
}

}  // namespace mps2d
