// Case files: YAML text -> validated values for a KeySchema.
//
// A case file is a map of sections (`run:`, `pantograph:`, ...), each a map of keys; nested maps
// are read as dotted names (`aero: {strip_support: {cl: 0.1}}` is `aero.strip_support.cl`).
// A section may start from a named parameter set: `pantograph: {include: dsa380}` reads
// `data/pantographs/dsa380.yaml` first (the folder is the section's include folder), then the
// keys written beside `include` override it. `--set key=value` overrides come last.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "panto/core/error.h"
#include "panto/core/keys.h"

namespace panto {

class CaseFile {
 public:
  // Reads and parses `path`, resolving includes against `schema`'s sections.
  // Throws panto::Error naming the file for a missing file, broken YAML or a bad include.
  static CaseFile Load(const std::string& path, const KeySchema& schema);
  // The same from text already in memory (an embedded case); `source` names it in messages and
  // `directory` resolves its relative paths.
  static CaseFile FromText(const std::string& text, const std::string& source,
                           const std::string& directory, const KeySchema& schema);

  // Adds an override "section.key=value"; the value is read as YAML ("[1, 2]" is a list).
  void Override(const std::string& assignment);

  // Assigns every value, in order (includes, then the file, then overrides), to the fields bound
  // in `schema`. Throws panto::Error at the first bad key or value.
  void ApplyTo(const KeySchema& schema) const;

  const std::string& source() const { return source_; }
  // The file's stem: "open_air_360_no_wind".
  const std::string& name() const { return name_; }
  // The case as written (before includes and overrides).
  const std::string& text() const { return text_; }
  // The overrides as given on the command line.
  const std::vector<std::string>& overrides() const { return overrides_; }

 private:
  struct Value {
    std::string key;
    YAML::Node node;
    ValueOrigin origin;
  };
  void AddTree(const YAML::Node& root, const ValueOrigin& origin, const KeySchema& schema);
  void Flatten(const std::string& prefix, const YAML::Node& node, const ValueOrigin& origin);

  std::string source_, name_, text_;
  std::vector<Value> values_;
  std::vector<std::string> overrides_;
};

// What a loaded case keeps of its file: the common tail of every case loader.
struct LoadedCaseFile {
  std::string name, source, text, effective;
  std::vector<std::string> overrides;
};

// What a checkpoint records of the case `c` for --resume: its file by the absolute path
// (--resume may run from another working directory) and the effective values as the case loads
// from that path (`effective_at(path)`), so that a path-valued key (coupling.flow_case) reads
// the same wherever the run was started. A case that is not a file keeps its own.
struct ResumeRecord {
  std::string source, effective;
};
ResumeRecord RecordForResume(const LoadedCaseFile& c,
                             const std::function<std::string(const std::string&)>& effective_at);

// Applies `overrides` and every value of `file` to the fields bound in `schema`, then checks
// `options.IsValid` (the options those fields belong to). Throws panto::Error naming the file.
template <class Options>
LoadedCaseFile ApplyAndValidate(CaseFile& file, const KeySchema& schema,
                                const std::vector<std::string>& overrides, const Options& options) {
  for (const auto& o : overrides) file.Override(o);
  file.ApplyTo(schema);
  std::string error;
  if (!options.IsValid(&error)) throw Error(file.source() + ": " + error);
  return {file.name(), file.source(), file.text(), schema.EffectiveText(), file.overrides()};
}

// The one body of every case loader (`panto run` cases, flow cases): binds the keys of
// `C::options` (a BindKeys(KeySchema&, Options*) found beside the options), reads `path` (or,
// when it is empty, `embedded_text` under the name `embedded_source`, its relative paths
// resolved against the working directory), applies `overrides`, validates, and names the case
// after options.run.name when that is set. Throws panto::Error with a one-line message.
template <class C>
C LoadCaseOf(const std::string& path, const std::vector<std::string>& overrides,
             const std::string& embedded_text = "", const std::string& embedded_source = "");

// Parses YAML text; a syntax error becomes panto::Error "SOURCE:LINE:COL: ...", and a key
// written twice in one map "SOURCE:LINE: 'key' is given twice (first at line L)".
YAML::Node ParseYaml(const std::string& text, const std::string& source);
// The duplicate-key check alone, on a parsed tree.
void RefuseDuplicateKeys(const YAML::Node& node, const std::string& source);

// The text of a file under data/ ("pantographs/dsa380.yaml"): from $PANTO_DATA_DIR when set,
// else from the copy of data/ built into the program. `found_at` receives the location.
// Throws panto::Error if neither has it.
std::string ReadDataFile(const std::string& relative_path, std::string* found_at = nullptr);
// The names of the files built in under data/ (relative paths).
std::vector<std::string> BuiltInDataFiles();

// Reads a whole file; throws panto::Error "PATH: cannot read file" when it cannot, and when it
// is not a regular file or is larger than kMaxTextFileBytes.
inline constexpr std::uintmax_t kMaxTextFileBytes = 16u << 20;  // 16 MiB of YAML is no case
std::string ReadTextFile(const std::string& path);

// ---- template implementation

std::string CurrentDirectory();

template <class C>
C LoadCaseOf(const std::string& path, const std::vector<std::string>& overrides,
             const std::string& embedded_text, const std::string& embedded_source) {
  C c;
  KeySchema schema;
  BindKeys(schema, &c.options);
  CaseFile file =
      path.empty() ? CaseFile::FromText(embedded_text, embedded_source, CurrentDirectory(), schema)
                   : CaseFile::Load(path, schema);
  static_cast<LoadedCaseFile&>(c) = ApplyAndValidate(file, schema, overrides, c.options);
  if (!c.options.run.name.empty()) c.name = c.options.run.name;
  return c;
}

}  // namespace panto
