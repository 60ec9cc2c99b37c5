// Reading the files of studies (panto/cases/study_file.h).
#include "panto/cases/study_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "panto/core/case_file.h"

namespace fs = std::filesystem;

namespace panto::study {

YAML::Node Parse(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(source + ": not valid YAML: " + e.what());
  }
  RefuseDuplicateKeys(root, source);
  return root;
}

std::string DidYouMean(const std::string& name, const std::vector<std::string>& choices) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& c : choices) {
    const int d = EditDistance(name, c);
    if (d < best_d) best_d = d, best = c;
  }
  if (best.empty() || best_d > std::max<int>(3, static_cast<int>(name.size()) / 3)) return "";
  return "; did you mean " + best + "?";
}

void RefuseUnknownKeys(const YAML::Node& map, const std::vector<std::string>& allowed,
                       const std::string& where) {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw Error(where + ": unknown key " + key + DidYouMean(key, allowed) + " (allowed: " + list +
                  ")");
    }
  }
}

double Real(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw Error(where + ": must be a number");
  const std::string text = node.Scalar();
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0')
    throw Error(where + " = " + text + ": not a number");
  if (!std::isfinite(v)) throw Error(where + " = " + text + ": must be finite");
  return v;
}

int Integer(const YAML::Node& node, const std::string& where) {
  const double v = Real(node, where);
  if (v != std::floor(v) || std::fabs(v) > 1e9)
    throw Error(where + " = " + node.Scalar() + ": must be a whole number");
  return static_cast<int>(v);
}

std::string Text(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw Error(where + ": must be a single value");
  return node.Scalar();
}

std::string CasePath(const YAML::Node& node, const std::string& where, const std::string& dir) {
  const std::string c = Text(node, where);
  fs::path p(c);
  if (p.is_relative()) p = fs::path(dir.empty() ? "." : dir) / p;
  if (!fs::is_regular_file(p))
    throw Error(where + " = " + c + ": " + p.string() + " is not a file");
  return p.lexically_normal().string();
}

std::vector<std::string> SetOverrides(const YAML::Node& node, const std::string& where,
                                      std::vector<std::string>* keys) {
  if (!node.IsMap()) throw Error(where + ": a map of case keys and values");
  std::vector<std::string> overrides;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!kv.second.IsScalar() && !kv.second.IsSequence())
      throw Error(where + "." + key + ": must be a value or a list");
    YAML::Emitter e;
    e << YAML::Flow << kv.second;
    overrides.push_back(key + "=" + e.c_str());
    if (keys) keys->push_back(key);
  }
  return overrides;
}

std::string FormatExact(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

}  // namespace panto::study
