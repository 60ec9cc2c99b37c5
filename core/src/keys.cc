#include "panto/core/keys.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "panto/core/error.h"

namespace panto {

bool Range::Contains(double value) const {
  if (std::isnan(value)) return false;
  const bool above = min_exclusive ? value > min : value >= min;
  const bool below = max_exclusive ? value < max : value <= max;
  return above && below;
}

std::string Range::Describe() const {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (!has_min && !has_max) return "any";
  if (has_min && !has_max) return std::string(min_exclusive ? "> " : ">= ") + FormatReal(min);
  if (!has_min) return std::string(max_exclusive ? "< " : "<= ") + FormatReal(max);
  return std::string("in ") + (min_exclusive ? "(" : "[") + FormatReal(min) + ", " +
         FormatReal(max) + (max_exclusive ? ")" : "]");
}

const char* ToString(KeyKind kind) {
  switch (kind) {
    case KeyKind::kReal:
      return "real";
    case KeyKind::kInteger:
      return "integer";
    case KeyKind::kBool:
      return "bool";
    case KeyKind::kString:
      return "string";
    case KeyKind::kPath:
      return "path";
    case KeyKind::kChoice:
      return "choice";
    case KeyKind::kRealList:
      return "list of reals";
    case KeyKind::kStringList:
      return "list of strings";
  }
  return "?";
}

std::string FormatReal(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> previous(b.size() + 1), current(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) previous[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    current[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

namespace detail {

std::string ScalarText(const YAML::Node& value) {
  if (value.IsScalar()) return value.Scalar();
  if (value.IsSequence()) return "[list]";
  if (value.IsMap()) return "{map}";
  return "(empty)";
}

void ThrowBadChoice(const std::string& where, const std::string& name, const std::string& text,
                    const std::vector<std::string>& choices) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  std::string hint;
  int best = 1 << 30;
  for (const auto& c : choices) {
    const int d = EditDistance(text, c);
    if (d < best && d <= std::max<int>(2, static_cast<int>(c.size()) / 3)) {
      best = d;
      hint = " (did you mean '" + c + "'?)";
    }
  }
  throw Error(where + name + " = '" + text + "': must be one of " + list + hint);
}

}  // namespace detail

namespace {

std::string Where(const ValueOrigin& origin) { return origin.source + ": "; }

double ToReal(const YAML::Node& node, const std::string& where, const std::string& name) {
  if (!node.IsScalar())
    throw Error(where + name + " = " + detail::ScalarText(node) + ": expected a number");
  double value = 0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    throw Error(where + name + " = '" + node.Scalar() + "': expected a number");
  }
  // NaN passes no range check and inf passes a one-sided one: neither is a value of anything.
  if (!std::isfinite(value))
    throw Error(where + name + " = " + node.Scalar() + ": must be a finite number");
  return value;
}

void CheckRange(double value, const Range& range, const std::string& where,
                const std::string& name) {
  if (!range.Contains(value))
    throw Error(where + name + " = " + FormatReal(value) + ": must be " + range.Describe());
}

}  // namespace

void KeySchema::Section(const std::string& name, const std::string& doc,
                        const std::string& include_folder) {
  PANTO_ASSERT(!HasSection(name), "section declared twice: ", name);
  sections_.push_back({name, doc, include_folder});
}

void KeySchema::Add(
    KeyInfo info,
    std::function<void(const YAML::Node&, const std::string&, const ValueOrigin&)> assign,
    std::function<std::string()> current) {
  PANTO_ASSERT(Find(info.name) == nullptr, "key declared twice: ", info.name);
  PANTO_ASSERT(HasSection(info.name.substr(0, info.name.find('.'))),
               "key outside a declared section: ", info.name);
  infos_.push_back(info);
  entries_.push_back({std::move(info), std::move(assign), std::move(current), nullptr});
}

void KeySchema::Real(const std::string& name, double* field, const std::string& unit, Range range,
                     const std::string& doc) {
  KeyInfo info{name, KeyKind::kReal, unit, FormatReal(*field), range.Describe(), doc};
  Add(
      std::move(info),
      [field, range, name](const YAML::Node& node, const std::string& where, const ValueOrigin&) {
        const double value = ToReal(node, where, name);
        CheckRange(value, range, where, name);
        *field = value;
      },
      [field] { return FormatReal(*field); });
}

void KeySchema::Integer(const std::string& name, int* field, Range range, const std::string& doc) {
  KeyInfo info{name, KeyKind::kInteger, "", std::to_string(*field), range.Describe(), doc};
  Add(
      std::move(info),
      [field, range, name](const YAML::Node& node, const std::string& where, const ValueOrigin&) {
        const double value = ToReal(node, where, name);
        if (value != std::floor(value) || std::fabs(value) > 2e9)
          throw Error(where + name + " = " + node.Scalar() + ": expected a whole number");
        CheckRange(value, range, where, name);
        *field = static_cast<int>(value);
      },
      [field] { return std::to_string(*field); });
}

void KeySchema::Bool(const std::string& name, bool* field, const std::string& doc) {
  KeyInfo info{name, KeyKind::kBool, "-", *field ? "true" : "false", "true, false", doc};
  Add(
      std::move(info),
      [field, name](const YAML::Node& node, const std::string& where, const ValueOrigin&) {
        const std::string text = detail::ScalarText(node);
        if (text == "true") {
          *field = true;
        } else if (text == "false") {
          *field = false;
        } else {
          throw Error(where + name + " = '" + text + "': expected true or false");
        }
      },
      [field] { return std::string(*field ? "true" : "false"); });
}

void KeySchema::String(const std::string& name, std::string* field, const std::string& doc) {
  KeyInfo info{name, KeyKind::kString, "-", *field, "text", doc};
  Add(
      std::move(info),
      [field, name](const YAML::Node& node, const std::string& where, const ValueOrigin&) {
        if (!node.IsScalar())
          throw Error(where + name + " = " + detail::ScalarText(node) + ": expected text");
        *field = node.Scalar();
      },
      [field] { return *field; });
}

void KeySchema::Path(const std::string& name, std::string* field, const std::string& doc) {
  KeyInfo info{name,
               KeyKind::kPath,
               "-",
               field->empty() ? "(none)" : *field,
               "file path (relative to the case file)",
               doc};
  Add(
      std::move(info),
      [field, name](const YAML::Node& node, const std::string& where, const ValueOrigin& origin) {
        if (!node.IsScalar())
          throw Error(where + name + " = " + detail::ScalarText(node) + ": expected a file path");
        std::filesystem::path path(node.Scalar());
        if (!path.empty() && path.is_relative() && !origin.directory.empty())
          path = std::filesystem::path(origin.directory) / path;
        *field = path.lexically_normal().string();
      },
      [field] { return field->empty() ? std::string("(none)") : *field; });
}

void KeySchema::RealList(const std::string& name, std::vector<double>* field,
                         const std::string& unit, Range element_range, const std::string& doc) {
  auto text = [field] {
    std::string s = "[";
    for (size_t i = 0; i < field->size(); ++i) s += (i ? ", " : "") + FormatReal((*field)[i]);
    return s + "]";
  };
  KeyInfo info{name, KeyKind::kRealList, unit, text(), "each " + element_range.Describe(), doc};
  Add(
      std::move(info),
      [field, element_range, name](const YAML::Node& node, const std::string& where,
                                   const ValueOrigin&) {
        if (!node.IsSequence())
          throw Error(where + name + " = " + detail::ScalarText(node) +
                      ": expected a list such as [1.0, 2.0]");
        if (node.size() == 0) throw Error(where + name + " = []: must not be empty");
        std::vector<double> values;
        for (size_t i = 0; i < node.size(); ++i) {
          const std::string element = name + "[" + std::to_string(i) + "]";
          const double value = ToReal(node[i], where, element);
          CheckRange(value, element_range, where, element);
          values.push_back(value);
        }
        *field = std::move(values);
      },
      text);
  // One element, `name[i]`, of the list as it stands (the file's, then earlier overrides').
  entries_.back().assign_element =
      [field, element_range, name](size_t index, const YAML::Node& node, const std::string& where) {
        const std::string element = name + "[" + std::to_string(index) + "]";
        if (index >= field->size())
          throw Error(where + element + ": the list has " + std::to_string(field->size()) +
                      " element" + (field->size() == 1 ? "" : "s") + " (indices from 0)");
        const double value = ToReal(node, where, element);
        CheckRange(value, element_range, where, element);
        (*field)[index] = value;
      };
}

void KeySchema::StringList(const std::string& name, std::vector<std::string>* field,
                           const std::string& doc) {
  auto text = [field] {
    std::string s = "[";
    for (size_t i = 0; i < field->size(); ++i) s += (i ? ", " : "") + (*field)[i];
    return s + "]";
  };
  KeyInfo info{name, KeyKind::kStringList, "-", text(), "names", doc};
  Add(
      std::move(info),
      [field, name](const YAML::Node& node, const std::string& where, const ValueOrigin&) {
        if (!node.IsSequence())
          throw Error(where + name + " = " + detail::ScalarText(node) +
                      ": expected a list such as [inlet, outlet]");
        std::vector<std::string> values;
        for (size_t i = 0; i < node.size(); ++i) {
          if (!node[i].IsScalar() || node[i].Scalar().empty())
            throw Error(where + name + "[" + std::to_string(i) +
                        "] = " + detail::ScalarText(node[i]) + ": expected a name");
          values.push_back(node[i].Scalar());
        }
        *field = std::move(values);
      },
      text);
}

const KeySchema::Entry* KeySchema::Find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.info.name == name) return &e;
  return nullptr;
}

bool KeySchema::HasKey(const std::string& name) const { return Find(name) != nullptr; }

bool KeySchema::HasSection(const std::string& name) const {
  return std::any_of(sections_.begin(), sections_.end(),
                     [&](const SectionInfo& s) { return s.name == name; });
}

std::string KeySchema::IncludeFolder(const std::string& section) const {
  for (const auto& s : sections_)
    if (s.name == section) return s.include_folder;
  return "";
}

std::string KeySchema::Nearest(const std::string& name) const {
  std::string best;
  int best_distance = 1 << 30;
  const std::string leaf = name.substr(name.rfind('.') + 1);
  for (const auto& e : entries_) {
    const std::string& candidate = e.info.name;
    int d = EditDistance(name, candidate);
    // A right key name in the wrong section is also a near miss.
    const std::string candidate_leaf = candidate.substr(candidate.rfind('.') + 1);
    d = std::min(d, EditDistance(leaf, candidate_leaf) + 1);
    // A name without its unit suffix ("run.speed" for "run.speed_mps") is a near miss too.
    if (candidate.rfind(name + "_", 0) == 0) d = std::min(d, 1);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  const int allowed = std::max<int>(3, static_cast<int>(leaf.size()) / 3);
  return best_distance <= allowed ? best : "";
}

bool SplitElementKey(const std::string& name, std::string* base, size_t* index) {
  const size_t open = name.find('[');
  if (open == std::string::npos || open == 0 || name.back() != ']') return false;
  const std::string digits = name.substr(open + 1, name.size() - open - 2);
  if (digits.empty() || digits.size() > 6 ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    return false;
  *base = name.substr(0, open);
  *index = static_cast<size_t>(std::stoul(digits));
  return true;
}

const KeyInfo* KeySchema::Lookup(const std::string& name, long* element) const {
  if (element) *element = -1;
  if (const Entry* e = Find(name)) return &e->info;
  std::string base;
  size_t index = 0;
  if (!SplitElementKey(name, &base, &index)) return nullptr;
  const Entry* e = Find(base);
  if (e == nullptr || !e->assign_element) return nullptr;
  if (element) *element = static_cast<long>(index);
  return &e->info;
}

std::string KeySchema::Current(const std::string& name) const {
  const Entry* e = Find(name);
  PANTO_ASSERT(e != nullptr, "no such key: ", name);
  return e->current();
}

void KeySchema::Assign(const std::string& name, const YAML::Node& value,
                       const ValueOrigin& origin) const {
  const Entry* entry = Find(name);
  std::string base;
  size_t index = 0;
  if (entry == nullptr && SplitElementKey(name, &base, &index)) {
    const Entry* list = Find(base);
    if (list != nullptr && list->assign_element) {
      if (!value.IsDefined() || value.IsNull()) throw Error(Where(origin) + name + " has no value");
      list->assign_element(index, value, Where(origin));
      return;
    }
    if (list != nullptr)
      throw Error(Where(origin) + name + ": " + base + " is a " + ToString(list->info.kind) +
                  " key, not a list of reals (only those take an element index)");
  }
  if (entry == nullptr) {
    const std::string section = name.substr(0, name.find('.'));
    std::string message = Where(origin) + "unknown key '" + name + "'";
    std::string near = Nearest(name);
    if (!HasSection(section) && name.find('.') == std::string::npos) {
      message = Where(origin) + "unknown section '" + name + "'";
      near.clear();
      int best = 3;  // sections are short words: suggest only close ones
      for (const auto& s : sections_) {
        const int d = EditDistance(name, s.name);
        if (d < best) {
          best = d;
          near = s.name;
        }
      }
    }
    if (!near.empty())
      message += " (did you mean '" + near + "'?)";
    else
      message += " (see `panto keys` for the valid keys)";
    throw Error(message);
  }
  if (!value.IsDefined() || value.IsNull()) throw Error(Where(origin) + name + " has no value");
  entry->assign(value, Where(origin), origin);
}

std::string KeySchema::EffectiveText() const {
  std::string out;
  size_t width = 0;
  for (const auto& e : entries_) width = std::max(width, e.info.name.size());
  for (const auto& e : entries_) {
    std::string line = "  " + e.info.name;
    line.resize(width + 3, ' ');
    line += "= " + e.current();
    if (!e.info.unit.empty() && e.info.unit != "-") line += " " + e.info.unit;
    out += line + "\n";
  }
  return out;
}

std::string KeySchema::Markdown() const {
  std::string out;
  for (const auto& s : sections_) {
    out += "## `" + s.name + "`\n\n" + s.doc + "\n";
    if (!s.include_folder.empty())
      out += "\nTakes `include: NAME` to start from the parameter set `data/" + s.include_folder +
             "/NAME.yaml`; keys written beside it override the set.\n";
    out += "\n| key | kind | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
    for (const auto& e : entries_) {
      if (e.info.name.rfind(s.name + ".", 0) != 0) continue;
      out += "| `" + e.info.name + "` | " + ToString(e.info.kind) + " | " +
             (e.info.unit.empty() ? "1" : e.info.unit) + " | `" + e.info.default_text + "` | " +
             e.info.allowed_text + " | " + e.info.doc + " |\n";
    }
    out += "\n";
  }
  return out;
}

}  // namespace panto
