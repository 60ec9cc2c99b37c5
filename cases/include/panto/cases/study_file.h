// Reading the files of studies (sweep files, calibration files): YAML maps with a fixed set of
// keys, numbers that must be finite, a base case named relative to the file, `set:` overrides.
// Every reader names the file and the entry in its one-line errors (panto::Error).
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "panto/core/error.h"
#include "panto/core/keys.h"

namespace panto::study {

// Parses a study file's text; broken YAML is "SOURCE: not valid YAML: ...".
YAML::Node Parse(const std::string& text, const std::string& source);

// The nearest of `choices` to `name` in spelling, as "; did you mean X?" (or "").
std::string DidYouMean(const std::string& name, const std::vector<std::string>& choices);

// Throws naming `where` and the first key of `map` not in `allowed` (with the nearest).
void RefuseUnknownKeys(const YAML::Node& map, const std::vector<std::string>& allowed,
                       const std::string& where);

// A finite number, a whole number, a single value; `where` names the entry.
double Real(const YAML::Node& node, const std::string& where);
int Integer(const YAML::Node& node, const std::string& where);
std::string Text(const YAML::Node& node, const std::string& where);

template <class Enum>
Enum Choice(const YAML::Node& node, const std::string& where, const EnumNames<Enum>& names) {
  const std::string t = Text(node, where);
  std::string list;
  for (const auto& [v, name] : names) {
    if (name == t) return v;
    list += (list.empty() ? "" : ", ") + name;
  }
  throw Error(where + " = " + t + ": must be one of " + list);
}

// A case file named in a study file, resolved against the study file's folder `dir`; throws
// when it is not a file.
std::string CasePath(const YAML::Node& node, const std::string& where, const std::string& dir);

// `set:` (a map of case keys and values or lists) as `--set` overrides "key=value", in order.
// `keys` receives the keys set.
std::vector<std::string> SetOverrides(const YAML::Node& node, const std::string& where,
                                      std::vector<std::string>* keys = nullptr);

// 17 significant digits: read back, the same double.
std::string FormatExact(double v);

}  // namespace panto::study
