#include "panto/core/case_file.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "embedded_data.h"
#include "panto/core/error.h"

namespace fs = std::filesystem;

namespace panto {

std::string ReadTextFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such file");
  if (fs::is_directory(path, ec)) throw Error(path + ": is a directory, expected a file");
  // A device or a pipe (/dev/zero) would be read without end.
  if (!fs::is_regular_file(path, ec))
    throw Error(path + ": not a regular file (a device, pipe or socket)");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxTextFileBytes)
    throw Error(path + ": " + std::to_string(size) +
                " bytes; a case, parameter-set or study "
                "file is at most " +
                std::to_string(kMaxTextFileBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void RefuseDuplicateKeys(const YAML::Node& node, const std::string& source) {
  if (node.IsSequence()) {
    for (const auto& item : node) RefuseDuplicateKeys(item, source);
    return;
  }
  if (!node.IsMap()) return;
  // yaml-cpp keeps every pair of a map, so a key written twice would be read twice and the
  // last would win without a word. Marks are zero-based.
  std::map<std::string, int> first_line;
  for (const auto& kv : node) {
    if (kv.first.IsScalar()) {
      const std::string key = kv.first.Scalar();
      const int line = kv.first.Mark().line + 1;
      const auto [it, inserted] = first_line.emplace(key, line);
      if (!inserted)
        throw Error(source + ":" + std::to_string(line) + ": '" + key +
                    "' is given twice (first at line " + std::to_string(it->second) + ")");
    }
    RefuseDuplicateKeys(kv.second, source);
  }
}

YAML::Node ParseYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // yaml-cpp's marks are zero-based.
    throw Error(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
  RefuseDuplicateKeys(root, source);
  return root;
}

std::string ReadDataFile(const std::string& relative_path, std::string* found_at) {
  if (const char* dir = std::getenv("PANTO_DATA_DIR"); dir != nullptr && *dir != '\0') {
    const fs::path path = fs::path(dir) / relative_path;
    if (fs::exists(path)) {
      if (found_at) *found_at = path.string();
      return ReadTextFile(path.string());
    }
  }
  for (const auto& file : detail::EmbeddedData()) {
    if (relative_path == file.path) {
      if (found_at) *found_at = "data/" + relative_path + " (built in)";
      return std::string(file.text);
    }
  }
  throw Error("data/" + relative_path + ": no such parameter set (looked in " +
              std::string(std::getenv("PANTO_DATA_DIR") ? "$PANTO_DATA_DIR and " : "") +
              "the built-in data/)");
}

std::vector<std::string> BuiltInDataFiles() {
  std::vector<std::string> names;
  for (const auto& file : detail::EmbeddedData()) names.emplace_back(file.path);
  return names;
}

CaseFile CaseFile::Load(const std::string& path, const KeySchema& schema) {
  const std::string text = ReadTextFile(path);
  const fs::path p(path);
  CaseFile file = FromText(text, path, p.parent_path().string(), schema);
  file.name_ = p.stem().string();
  return file;
}

CaseFile CaseFile::FromText(const std::string& text, const std::string& source,
                            const std::string& directory, const KeySchema& schema) {
  CaseFile file;
  file.source_ = source;
  file.name_ = fs::path(source).stem().string();
  file.text_ = text;
  const YAML::Node root = ParseYaml(text, source);
  if (root.IsNull()) throw Error(source + ": the case file is empty");
  if (!root.IsMap())
    throw Error(source + ": expected a map of sections (run:, pantograph:, ...) at the top");
  file.AddTree(root, ValueOrigin{source, directory}, schema);
  return file;
}

void CaseFile::AddTree(const YAML::Node& root, const ValueOrigin& origin, const KeySchema& schema) {
  for (const auto& item : root) {
    const std::string section = item.first.as<std::string>();
    const YAML::Node& body = item.second;
    if (!schema.HasSection(section)) {
      // Let the schema phrase the error (with its suggestion).
      schema.Assign(section, body, origin);
    }
    if (body.IsNull()) continue;  // "carbody:" with nothing under it: all defaults.
    if (!body.IsMap())
      throw Error(origin.source + ": section '" + section + "' must be a map of keys");
    if (const YAML::Node include = body["include"]; include) {
      const std::string folder = schema.IncludeFolder(section);
      if (!include.IsScalar())
        throw Error(origin.source + ": " + section + ".include must be a parameter-set name");
      const std::string name = include.Scalar();
      const bool is_path =
          name.find('/') != std::string::npos || fs::path(name).extension() == ".yaml";
      // Every section takes a file of its keys (a calibration's calibrated.yaml); the named
      // sets under data/ exist only for some.
      if (folder.empty() && !is_path)
        throw Error(origin.source + ": section '" + section +
                    "' has no named parameter sets; include a file by its path (./set.yaml)");
      std::string text, found_at, directory;
      if (is_path) {
        // A path to a user's own parameter set, relative to the including file.
        fs::path path(name);
        if (path.is_relative()) path = fs::path(origin.directory) / path;
        found_at = path.string();
        text = ReadTextFile(found_at);
        directory = path.parent_path().string();
      } else {
        text = ReadDataFile(folder + "/" + name + ".yaml", &found_at);
      }
      const YAML::Node set = ParseYaml(text, found_at);
      if (!set.IsMap())
        throw Error(found_at + ": a parameter set must be a map of " + section + " keys");
      Flatten(section, set, ValueOrigin{found_at, directory});
    }
    for (const auto& key : body) {
      if (key.first.as<std::string>() == "include") continue;
      Flatten(section + "." + key.first.as<std::string>(), key.second, origin);
    }
  }
}

void CaseFile::Flatten(const std::string& prefix, const YAML::Node& node,
                       const ValueOrigin& origin) {
  if (node.IsMap()) {
    for (const auto& item : node)
      Flatten(prefix + "." + item.first.as<std::string>(), item.second, origin);
    return;
  }
  values_.push_back({prefix, node, origin});
}

void CaseFile::Override(const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error("--set " + assignment + ": expected key=value, e.g. --set run.speed_mps=116.7");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception&) {
    value = YAML::Node(text);  // not YAML: take it as plain text
  }
  overrides_.push_back(assignment);
  values_.push_back({key, value, ValueOrigin{"--set", fs::current_path().string()}});
}

void CaseFile::ApplyTo(const KeySchema& schema) const {
  for (const auto& v : values_) schema.Assign(v.key, v.node, v.origin);
}

std::string CurrentDirectory() { return std::filesystem::current_path().string(); }

ResumeRecord RecordForResume(const LoadedCaseFile& c,
                             const std::function<std::string(const std::string&)>& effective_at) {
  std::error_code ec;
  if (!fs::is_regular_file(c.source, ec)) return {c.source, c.effective};
  const std::string source = fs::absolute(c.source).string();
  return {source, effective_at(source)};
}

}  // namespace panto
