#include "panto/cases/load_models.h"

#include "panto/aero/aero_load_model.h"
#include "panto/flow/cfd_aero.h"
#include "panto/rom/surrogate.h"

namespace panto {

LoadModelRegistry& LoadModels() {
  static LoadModelRegistry registry = [] {
    LoadModelRegistry r;
    RegisterInstantaneousLoadModels(r);
    flow::RegisterCfdLoadModel(r);
    rom::RegisterRomLoadModels(r);
    return r;
  }();
  return registry;
}

}  // namespace panto
