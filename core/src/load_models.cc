#include "panto/core/load_models.h"

#include <utility>

#include "panto/core/error.h"

namespace panto {

void LoadModelRegistry::Add(LoadModelEntry entry) {
  // Checked in every build: a registration is made once per program, never in a hot path.
  PANTO_CHECK(Find(entry.name) == nullptr, "load model registered twice: ", entry.name);
  PANTO_CHECK(static_cast<bool>(entry.make) != static_cast<bool>(entry.make_windowed),
              "load model ", entry.name, ": give exactly one of make and make_windowed");
  if (!entry.new_options) entry.new_options = [] { return std::make_unique<NoLoadModelOptions>(); };
  entries_.push_back(std::move(entry));
}

const LoadModelEntry* LoadModelRegistry::Find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

const LoadModelEntry& LoadModelRegistry::Get(const std::string& name,
                                             const std::string& key) const {
  if (const LoadModelEntry* e = Find(name)) return *e;
  std::string names;
  for (const auto& e : entries_) names += (names.empty() ? "" : ", ") + e.name;
  throw Error(key + " = " + name + ": no such aerodynamic model (has: " + names + ")");
}

EnumNames<std::string> LoadModelRegistry::Names() const {
  EnumNames<std::string> names;
  for (const auto& e : entries_) names.emplace_back(e.name, e.name);
  return names;
}

LoadModelOptionsSet::LoadModelOptionsSet(const LoadModelRegistry& registry) {
  for (const auto& e : registry.entries()) options_.emplace_back(e.name, e.new_options());
}

LoadModelOptionsSet::LoadModelOptionsSet(const LoadModelOptionsSet& other) { *this = other; }

LoadModelOptionsSet& LoadModelOptionsSet::operator=(const LoadModelOptionsSet& other) {
  if (this == &other) return *this;
  options_.clear();
  for (const auto& [name, o] : other.options_) options_.emplace_back(name, o->Clone());
  return *this;
}

void LoadModelOptionsSet::BindKeys(KeySchema& schema) {
  for (auto& [name, o] : options_) o->BindKeys(schema);
}

const LoadModelOptions& LoadModelOptionsSet::at(const std::string& name) const {
  for (const auto& [n, o] : options_)
    if (n == name) return *o;
  throw Error("no options for load model " + name + " (it was registered after the case was made)");
}

LoadModelOptions& LoadModelOptionsSet::at(const std::string& name) {
  return const_cast<LoadModelOptions&>(std::as_const(*this).at(name));
}

}  // namespace panto
