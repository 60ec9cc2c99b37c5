// The registry of aerodynamic load models: `run.aero_model: NAME` picks an entry by name.
//
// Each library registers the models it owns (fullorder/aero: none, prescribed, quasi_steady;
// fullorder/flow: cfd; rom/: rom) with its own Register...LoadModels(registry) function, and the
// composition root (cases/) calls them once. So a new model is added where it lives, and the
// layers that run a case know it only by the name its entry carries. A model's keys are its
// own too: the entry makes a fresh options object that binds them into the case's schema, and
// the case keeps one such object per registered model.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "panto/core/aero.h"
#include "panto/core/keys.h"

namespace panto {

// A model's own options (the keys it binds); one object per case and model.
class LoadModelOptions {
 public:
  virtual ~LoadModelOptions() = default;
  virtual std::unique_ptr<LoadModelOptions> Clone() const = 0;
  // Binds the options' keys (in sections the case declares: aero, coupling). The object must
  // stay where it is while `schema` is used.
  virtual void BindKeys(KeySchema& schema) = 0;
  // Checks between the model's keys, when the case uses the model (first broken rule named).
  virtual bool IsValid(std::string* /*error*/) const { return true; }
};

// A model's options for models without keys.
class NoLoadModelOptions final : public LoadModelOptions {
 public:
  std::unique_ptr<LoadModelOptions> Clone() const override {
    return std::make_unique<NoLoadModelOptions>();
  }
  void BindKeys(KeySchema&) override {}
};

// What a load model may know of the run it is built for.
struct LoadModelContext {
  std::string case_source;  // the case file, for messages
  double t_begin_s = 0, t_end_s = 0;
  double x_begin_m = 0, x_end_m = 0;  // the strip's positions along the line
  double speed_mps = 0;
  double window_s = 0;  // windowed models: the coupling window
  InflowState inflow0;  // the inflow at t = 0
};

// One registered model. Exactly one of `make` (instantaneous) and `make_windowed` is set.
struct LoadModelEntry {
  std::string name;
  std::string doc;  // one line for `panto keys` and the reference page
  std::function<std::unique_ptr<LoadModelOptions>()> new_options;
  // Build the model; throw panto::Error naming the key or file for bad input (a missing file).
  std::function<std::unique_ptr<AeroLoadModel>(const LoadModelOptions&, const LoadModelContext&)>
      make;
  std::function<std::unique_ptr<WindowedAeroLoadModel>(const LoadModelOptions&,
                                                       const LoadModelContext&)>
      make_windowed;

  bool windowed() const { return static_cast<bool>(make_windowed); }
};

class LoadModelRegistry {
 public:
  // Adds an entry; throws panto::Error for a second entry of the same name.
  void Add(LoadModelEntry entry);
  // The entry of `name`, or nullptr.
  const LoadModelEntry* Find(const std::string& name) const;
  // The entry of `name`; throws panto::Error "KEY = NAME: no such aerodynamic model (has: ...)".
  const LoadModelEntry& Get(const std::string& name, const std::string& key) const;
  const std::vector<LoadModelEntry>& entries() const { return entries_; }
  // The names, as a choice table for a key.
  EnumNames<std::string> Names() const;

 private:
  std::vector<LoadModelEntry> entries_;
};

// One options object per registered model, copied deeply with the case that holds them.
class LoadModelOptionsSet {
 public:
  LoadModelOptionsSet() = default;
  explicit LoadModelOptionsSet(const LoadModelRegistry& registry);
  LoadModelOptionsSet(const LoadModelOptionsSet& other);
  LoadModelOptionsSet& operator=(const LoadModelOptionsSet& other);
  LoadModelOptionsSet(LoadModelOptionsSet&&) = default;
  LoadModelOptionsSet& operator=(LoadModelOptionsSet&&) = default;

  void BindKeys(KeySchema& schema);
  // The options of model `name` (a registered one).
  const LoadModelOptions& at(const std::string& name) const;
  LoadModelOptions& at(const std::string& name);

 private:
  std::vector<std::pair<std::string, std::unique_ptr<LoadModelOptions>>> options_;
};

}  // namespace panto
