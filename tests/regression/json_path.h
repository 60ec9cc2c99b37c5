// The answer files name summary.json's values by dotted paths.
#pragma once

#include <algorithm>
#include <string>

#include <nlohmann/json.hpp>

namespace panto::testing {

// "signals.contact_force.mean" -> summary["signals"]["contact_force"]["mean"]; throws
// nlohmann::json::out_of_range for a path the summary lacks.
inline const nlohmann::json& At(const nlohmann::json& j, const std::string& path) {
  const nlohmann::json* node = &j;
  size_t begin = 0;
  while (begin <= path.size()) {
    const size_t end = std::min(path.find('.', begin), path.size());
    node = &node->at(path.substr(begin, end - begin));
    begin = end + 1;
  }
  return *node;
}

}  // namespace panto::testing
