#include "named_state.hpp"

#include <stdexcept>

namespace mps2d {

namespace {
std::string values(std::size_t n) { return std::to_string(n) + (n == 1 ? " value" : " values"); }
}  // namespace

void NamedState::put(const std::string& name, std::vector<double> values) {
  if (name.empty() || name.find('\n') != std::string::npos)
    throw std::logic_error("NamedState: bad field name '" + name + "'");
  if (has(name)) throw std::logic_error("NamedState: field '" + name + "' written twice");
  fields_.emplace_back(name, std::move(values));
}

const NamedState::Field* NamedState::findField(const std::string& name) const {
  for (const auto& f : fields_)
    if (f.first == name) return &f;
  return nullptr;
}

const std::vector<double>& NamedState::get(const std::string& name, std::size_t expected) const {
  const Field* f = findField(name);
  if (!f) throw std::runtime_error("field '" + name + "' is missing");
  if (f->second.size() != expected)
    throw std::runtime_error("field '" + name + "' holds " + values(f->second.size()) + ", expected " +
                             std::to_string(expected));
  return f->second;
}

void NamedState::requireLayoutOf(const NamedState& expected, const std::string& owner) const {
  std::string what;
  auto add = [&](const std::string& s) { what += (what.empty() ? "" : "; ") + s; };
  for (const auto& [name, v] : expected.fields_) {
    const Field* f = findField(name);
    if (!f)
      add("field '" + name + "' (" + values(v.size()) + ") is missing");
    else if (f->second.size() != v.size())
      add("field '" + name + "' holds " + values(f->second.size()) + ", the scene's model carries " +
          std::to_string(v.size()));
  }
  for (const auto& [name, v] : fields_)
    if (!expected.has(name)) add("field '" + name + "' (" + values(v.size()) + ") is not carried by the scene's model");
  if (!what.empty()) throw std::runtime_error(owner + ": " + what);
}

}  // namespace mps2d
