// Simulation::saveState / restoreState: the checkpoint of the fluid core and
// its bodies (see core/simulation.hpp for what is stored and why).
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "simulation.hpp"

namespace mps2d {

namespace {
// Kind and Role are int8 enums: stored as their int8 values.
template <class E>
std::vector<std::int8_t> enumBytes(const std::vector<E>& v) {
  static_assert(sizeof(E) == sizeof(std::int8_t));
  std::vector<std::int8_t> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = static_cast<std::int8_t>(v[i]);
  return out;
}
template <class E>
std::vector<E> enumsFrom(const std::vector<std::int8_t>& v) {
  std::vector<E> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = static_cast<E>(v[i]);
  return out;
}

// A body's state: its field names in order, one a line, under KEY.fields
// (so a reader of the file sees what there is), and each field's doubles
// under KEY.state.NAME.
void putNamedState(Checkpoint& c, const std::string& key, const NamedState& st) {
  std::string names;
  for (const auto& [name, values] : st.fields()) {
    names += name + "\n";
    c.put(key + ".state." + name, values);
  }
  c.putString(key + ".fields", names);
}

NamedState getNamedState(const Checkpoint& c, const std::string& key) {
  NamedState st;
  const std::string names = c.getString(key + ".fields");
  std::size_t at = 0;
  while (at < names.size()) {
    const std::size_t end = names.find('\n', at);
    if (end == std::string::npos) c.fail("record '" + key + ".fields' does not end in a newline");
    const std::string name = names.substr(at, end - at);
    if (name.empty() || st.has(name)) c.fail("record '" + key + ".fields' lists an empty or repeated name");
    st.put(name, c.get<double>(key + ".state." + name));
    at = end + 1;
  }
  return st;
}

// Each body's model and fields, checked against what the scene's body writes
// now, before any body is restored (so none is when a later one does not fit).
std::vector<NamedState> bodyStates(const Checkpoint& c, const std::vector<std::unique_ptr<FloatingBody>>& bodies) {
  std::vector<NamedState> states;
  for (const auto& b : bodies) {
    const std::string k = "body." + b->name();
    if (!c.has(k + ".model")) c.fail("it has no body '" + b->name() + "'");
    const std::string m = c.getString(k + ".model");
    if (m != b->model()) c.fail("body '" + b->name() + "' is " + m + " there and " + b->model() + " in the scene");
    states.push_back(getNamedState(c, k));
    NamedState layout;
    b->saveState(layout);
    try {
      states.back().requireLayoutOf(layout, "body '" + b->name() + "' (" + b->model() + ")");
    } catch (const std::runtime_error& e) {
      c.fail(e.what());
    }
  }
  return states;
}
}  // namespace

void Simulation::saveState(Checkpoint& c) const {
  c.putScalar<double>("sim.time", t_);
  c.putScalar<std::int64_t>("sim.step", step_);
  c.putScalar<double>("sim.grid_origin", grid_origin_);
  c.putScalar<std::int64_t>("sim.grid_steps", grid_steps_);
  c.putScalar<std::uint64_t>("sim.particles", p_.size());
  c.putScalar<std::uint64_t>("sim.fluid_begin", p_.fluid_begin);
  c.putVec2("sim.pos", p_.pos);
  c.putVec2("sim.vel", p_.vel);
  c.put("sim.pressure", p_.pressure);
  c.put("sim.number_density", p_.number_density);
  c.put("sim.density", p_.density);
  c.put("sim.kind", enumBytes(p_.kind));
  c.put("sim.role", enumBytes(p_.role));
  c.put("sim.free_surface", p_.free_surface);
  c.put("sim.group", p_.group);
  c.put("sim.id", p_.id);
  c.putVec2("sim.acc", p_.acc);
  c.put("sim.boundary_of", p_.boundary_of);
  c.putScalar<double>("sim.neighbors.radius", nb_.radius);
  c.put("sim.neighbors.offset", std::vector<std::uint64_t>(nb_.offset.begin(), nb_.offset.end()));
  c.put("sim.neighbors.index", nb_.index);
  std::vector<std::string> names;
  for (const auto& b : bodies_) {
    const std::string k = "body." + b->name();
    c.putString(k + ".model", b->model());
    NamedState st;
    b->saveState(st);
    putNamedState(c, k, st);
  }
  c.putScalar<std::uint64_t>("sim.bodies", bodies_.size());
  ppe_.saveState(c);
}

void Simulation::restoreState(const Checkpoint& c) {
  const std::size_t N = p_.size();
  const auto n_saved = c.getScalar<std::uint64_t>("sim.particles");
  if (n_saved != N)
    c.fail("it holds " + std::to_string(n_saved) + " particles, the scene builds " + std::to_string(N));
  const auto fb = c.getScalar<std::uint64_t>("sim.fluid_begin");
  if (fb != p_.fluid_begin)
    c.fail("its fluid tail starts at particle " + std::to_string(fb) + ", the scene's at " +
           std::to_string(p_.fluid_begin));
  const auto nb_saved = c.getScalar<std::uint64_t>("sim.bodies");
  if (nb_saved != bodies_.size())
    c.fail("it holds " + std::to_string(nb_saved) + " bodies, the scene has " + std::to_string(bodies_.size()));
  const std::vector<NamedState> states = bodyStates(c, bodies_);

  Particles q = p_;
  q.pos = c.getVec2("sim.pos");
  q.vel = c.getVec2("sim.vel");
  q.acc = c.getVec2("sim.acc");
  if (q.pos.size() != N || q.vel.size() != N || q.acc.size() != N) c.fail("a 2-vector particle array has the wrong length");
  q.pressure = c.get<double>("sim.pressure", N);
  q.number_density = c.get<double>("sim.number_density", N);
  q.density = c.get<double>("sim.density", N);
  q.kind = enumsFrom<Kind>(c.get<std::int8_t>("sim.kind", N));
  q.role = enumsFrom<Role>(c.get<std::int8_t>("sim.role", N));
  q.free_surface = c.get<std::uint8_t>("sim.free_surface", N);
  q.group = c.get<std::int32_t>("sim.group", N);
  q.id = c.get<std::int64_t>("sim.id", N);
  q.boundary_of = c.get<std::int64_t>("sim.boundary_of", N);
  // Walls, dummies and bodies are referred to by index and never reordered:
  // they must be the scene's, in the scene's order.
  for (std::size_t i = 0; i < p_.fluid_begin; ++i)
    if (q.id[i] != p_.id[i] || q.kind[i] != p_.kind[i] || q.group[i] != p_.group[i])
      c.fail("indexed particle " + std::to_string(i) + " differs from the scene's");

  // The list's pair distances are not kept: they belong to the positions it
  // was built at, which the correction has moved since; the next step
  // rebuilds the list before the operators that read them.
  NeighborList nb;
  nb.radius = c.getScalar<double>("sim.neighbors.radius");
  const auto off = c.get<std::uint64_t>("sim.neighbors.offset", N + 1);
  nb.offset.assign(off.begin(), off.end());
  nb.index = c.get<std::uint32_t>("sim.neighbors.index");
  if (nb.offset.front() != 0 || nb.offset.back() != nb.index.size())
    c.fail("the neighbour list is inconsistent");
  for (std::size_t i = 0; i < N; ++i)
    if (nb.offset[i] > nb.offset[i + 1]) c.fail("the neighbour list is inconsistent");
  for (auto j : nb.index)
    if (j >= N) c.fail("the neighbour list refers to particle " + std::to_string(j));

  ppe_.restoreState(c);  // rebuilds cg_amg's kept hierarchy; throws on a bad record
  // Everything read and checked: commit.
  try {
    for (std::size_t k = 0; k < bodies_.size(); ++k) bodies_[k]->restoreState(states[k]);
  } catch (const std::runtime_error& e) {
    c.fail(e.what());
  }
  p_ = std::move(q);
  nb_ = std::move(nb);
  start_box_exits_.clear();  // not saved (diagnostics only, core/simulation.hpp)
  t_ = c.getScalar<double>("sim.time");
  step_ = c.getScalar<std::int64_t>("sim.step");
  // A checkpoint from before the fixed step's grid starts one at its time.
  const bool has_grid = c.has("sim.grid_origin") && c.has("sim.grid_steps");
  grid_origin_ = has_grid ? c.getScalar<double>("sim.grid_origin") : t_;
  grid_steps_ = has_grid ? c.getScalar<std::int64_t>("sim.grid_steps") : 0;
}

}  // namespace mps2d
