// Case-file keys, declared once in code.
//
// Every configurable quantity of panto is bound here to the field of an Options struct that holds
// it: its dotted name, kind, unit, valid range and one line of documentation. The default is the
// field's value when it is bound, so the Options struct's initialiser is the single source of the
// default. The same declarations drive parsing and validation (`panto validate`), the printout of
// effective parameters, and the reference page docs/case_reference.md (`panto keys --markdown`),
// so none of them can drift from the others.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace panto {

// Bounds of a numeric key; each end inclusive or exclusive.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  static Range Any() { return {}; }
  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range NonNegative() {
    return {0.0, std::numeric_limits<double>::infinity(), false, false};
  }
  static Range AtLeast(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), false, false};
  }
  static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range ClosedOpen(double lo, double hi) { return {lo, hi, false, true}; }

  bool Contains(double value) const;
  // "> 0", ">= 0", "in [0, 1]", "any": the phrase used in error messages and the reference page.
  std::string Describe() const;
};

// The spellings of an enum's values in files, messages and outputs: each enum declares its
// table once (beside the enum), and keys, ToString and summaries all read it.
template <class Enum>
using EnumNames = std::vector<std::pair<Enum, std::string>>;

// The spelling of `value` ("?" if the table lacks it, a bug).
template <class Enum>
const std::string& NameOf(const EnumNames<Enum>& names, Enum value) {
  static const std::string unknown = "?";
  for (const auto& [v, text] : names)
    if (v == value) return text;
  return unknown;
}

enum class KeyKind { kReal, kInteger, kBool, kString, kPath, kChoice, kRealList, kStringList };
const char* ToString(KeyKind kind);

// What a key is, for the reference page and the effective-parameter printout.
struct KeyInfo {
  std::string name;  // dotted: "catenary.stiffness_max_n_per_m"
  KeyKind kind = KeyKind::kReal;
  std::string unit;  // SI unit, "" for dimensionless, "-" for non-numeric keys
  std::string default_text;
  std::string allowed_text;  // range or choices
  std::string doc;
};

// Where a value came from, so that an error can name the file (or "--set") and the key, and a
// relative path can be resolved against the folder of the file that wrote it.
struct ValueOrigin {
  std::string source;     // "data/cases/open_air.yaml" or "--set"
  std::string directory;  // folder that relative paths in this value are resolved against
};

class KeySchema {
 public:
  // A top-level section. `include_folder`, when not empty, is the folder under data/ holding
  // named parameter sets for this section (`pantograph: {include: dsa380}`).
  void Section(const std::string& name, const std::string& doc,
               const std::string& include_folder = "");

  void Real(const std::string& name, double* field, const std::string& unit, Range range,
            const std::string& doc);
  void Integer(const std::string& name, int* field, Range range, const std::string& doc);
  void Bool(const std::string& name, bool* field, const std::string& doc);
  void String(const std::string& name, std::string* field, const std::string& doc);
  // A file path; a relative path is resolved against ValueOrigin::directory. "" means unset.
  void Path(const std::string& name, std::string* field, const std::string& doc);
  // A list of reals, each element in `element_range`; the list must not be empty.
  void RealList(const std::string& name, std::vector<double>* field, const std::string& unit,
                Range element_range, const std::string& doc);
  // A list of strings (names of mesh groups, say); the list may be empty.
  void StringList(const std::string& name, std::vector<std::string>* field, const std::string& doc);

  // An enumerated key, stored as an enum; `table` maps each value to its spelling in files.
  template <class Enum>
  void Choice(const std::string& name, Enum* field, const EnumNames<Enum>& table,
              const std::string& doc);

  // Assigns one value; throws panto::Error naming the source, key and value if the key is
  // unknown (with the nearest valid key), the type is wrong or the value is out of range.
  void Assign(const std::string& name, const YAML::Node& value, const ValueOrigin& origin) const;

  bool HasKey(const std::string& name) const;
  // The key `name` refers to: a declared key, or one element of a list of reals written
  // "pantograph.masses_kg[0]" (then `element` receives the index, else -1). Null if neither.
  // Assign takes element names too: the element is set in the list as it stands, so an
  // override of one element keeps the file's others.
  const KeyInfo* Lookup(const std::string& name, long* element = nullptr) const;
  // The current value of a declared key as written in a file ("7.12", "[7.12, 6, 5.8]").
  std::string Current(const std::string& name) const;
  bool HasSection(const std::string& name) const;
  // The include folder of a section ("" if it takes no includes).
  std::string IncludeFolder(const std::string& section) const;
  // The declared key closest in spelling to `name`, or "" if none is close.
  std::string Nearest(const std::string& name) const;

  const std::vector<KeyInfo>& Keys() const { return infos_; }
  // "name = value unit" for every key with the current values of the bound fields.
  std::string EffectiveText() const;
  // The reference page, one table per section.
  std::string Markdown() const;

 private:
  struct Entry {
    KeyInfo info;
    std::function<void(const YAML::Node&, const std::string& where, const ValueOrigin&)> assign;
    std::function<std::string()> current;
    // Lists of reals: assigns element `index` (throws naming the element when out of range).
    std::function<void(size_t index, const YAML::Node&, const std::string& where)> assign_element;
  };
  struct SectionInfo {
    std::string name, doc, include_folder;
  };
  void Add(KeyInfo info,
           std::function<void(const YAML::Node&, const std::string&, const ValueOrigin&)> assign,
           std::function<std::string()> current);
  const Entry* Find(const std::string& name) const;

  std::vector<SectionInfo> sections_;
  std::vector<Entry> entries_;
  std::vector<KeyInfo> infos_;
};

// Splits "key[i]" into "key" and i; false for a name without a well-formed index.
bool SplitElementKey(const std::string& name, std::string* base, size_t* index);

// Formats a real for files and messages: shortest round-trip-safe form ("%.10g").
std::string FormatReal(double value);
// Levenshtein distance, for "did you mean" suggestions.
int EditDistance(const std::string& a, const std::string& b);

// ---- template implementation

namespace detail {
std::string ScalarText(const YAML::Node& value);
[[noreturn]] void ThrowBadChoice(const std::string& where, const std::string& name,
                                 const std::string& text, const std::vector<std::string>& choices);
}  // namespace detail

template <class Enum>
void KeySchema::Choice(const std::string& name, Enum* field, const EnumNames<Enum>& table,
                       const std::string& doc) {
  KeyInfo info;
  info.name = name;
  info.kind = KeyKind::kChoice;
  info.unit = "-";
  info.doc = doc;
  std::vector<std::string> spellings;
  for (const auto& [value, text] : table) {
    spellings.push_back(text);
    if (value == *field) info.default_text = text;
    info.allowed_text += (info.allowed_text.empty() ? "" : ", ") + text;
  }
  auto current = [field, table]() { return NameOf(table, *field); };
  auto assign = [field, table, name, spellings](const YAML::Node& node, const std::string& where,
                                                const ValueOrigin&) {
    const std::string text = detail::ScalarText(node);
    for (const auto& [value, spelling] : table) {
      if (spelling == text) {
        *field = value;
        return;
      }
    }
    detail::ThrowBadChoice(where, name, text, spellings);
  };
  Add(std::move(info), std::move(assign), std::move(current));
}

}  // namespace panto
