#pragma once

#include "lineloc/core/status.h"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace lineloc::core {

// One row of an enum's name table: the value and its spelling in config files, on the command
// line and in messages. Every enum used in options has one table, e.g.
//   inline constexpr EnumName<SolverMode> kSolverModeNames[] = {{SolverMode::kFast, "fast"}, ...};
template <typename E>
struct EnumName {
  E value;
  const char* name;
};

// The table's spelling of `value` ("unknown" when it is not in the table).
template <typename E, std::size_t N>
const char* NameOf(const EnumName<E> (&table)[N], E value) {
  for (const EnumName<E>& row : table) {
    if (row.value == value) return row.name;
  }
  return "unknown";
}

// The value spelled `text` (exact match); false, leaving *value alone, for anything else.
template <typename E, std::size_t N>
bool ParseEnum(const EnumName<E> (&table)[N], const std::string& text, E* value) {
  for (const EnumName<E>& row : table) {
    if (text == row.name) {
      *value = row.value;
      return true;
    }
  }
  return false;
}

// The allowed spellings joined with `separator`: "fast | reference".
template <typename E, std::size_t N>
std::string AllowedNames(const EnumName<E> (&table)[N], const char* separator = " | ") {
  std::string out;
  for (const EnumName<E>& row : table)
    out += (out.empty() ? "" : separator) + std::string(row.name);
  return out;
}

// An enum option as a FieldVisitor sees it: the allowed names, the index of the current value
// among them (-1 when the value is not in the table) and a setter taking an index.
struct EnumField {
  std::vector<const char*> names;
  int current = -1;
  std::function<void(int)> set;
};

// Reflection for Options structs, so one config file can read and write every component's
// options without each component knowing YAML. An Options struct implements
//
//   void VisitFields(FieldVisitor* v) {
//     v->Field("max_angle_deg", &max_angle_deg, "angle gate theta0, degrees");
//     ...
//   }
class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  virtual void Field(const char* name, double* value, const char* doc) = 0;
  virtual void Field(const char* name, int* value, const char* doc) = 0;
  virtual void Field(const char* name, bool* value, const char* doc) = 0;
  virtual void Field(const char* name, std::string* value, const char* doc) = 0;
  virtual void Field(const char* name, const EnumField& value, const char* doc) = 0;

  // An enum field with its name table: `v->Field("solver", &solver, kSolverModeNames, doc)`.
  // Read and written by name; a name outside the table is an error listing the allowed ones.
  template <typename E, std::size_t N>
  void Field(const char* name, E* value, const EnumName<E> (&table)[N], const char* doc) {
    EnumField field;
    for (std::size_t i = 0; i < N; ++i) {
      field.names.push_back(table[i].name);
      if (table[i].value == *value) field.current = static_cast<int>(i);
    }
    field.set = [value, &table](int index) { *value = table[index].value; };
    Field(name, field, doc);
  }
};

// One named section of the config file, e.g. "matcher".
struct ConfigSection {
  std::string name;
  std::string doc;
  // Visits the fields of the live options object the section is bound to.
  std::function<void(FieldVisitor*)> visit;
};

template <typename Options>
ConfigSection MakeSection(std::string name, std::string doc, Options* options) {
  return {std::move(name), std::move(doc), [options](FieldVisitor* v) { options->VisitFields(v); }};
}

// lineloc's own YAML config: `section: {key: value}`. Sections and keys not bound are errors
// (file:line named); keys left out keep their defaults.
class ConfigFile {
 public:
  ConfigFile();
  ~ConfigFile();
  ConfigFile(ConfigFile&&) noexcept;
  ConfigFile& operator=(ConfigFile&&) noexcept;

  Status Load(const std::filesystem::path& path);
  bool loaded() const;
  const std::filesystem::path& path() const { return path_; }
  // Fills the section's fields from the file; unknown keys in that section are errors.
  Status Apply(const ConfigSection& section) const;
  // Fills only `key` of the section (when the file sets it).
  Status ApplyKey(const ConfigSection& section, const std::string& key) const;
  // Every `section.key` the file sets, in file order, with its 1-based line.
  struct KeyLine {
    std::string section, key;
    int line = 0;
  };
  std::vector<KeyLine> Keys() const;
  // Errors for any top-level section of the file that is not among `known`.
  Status CheckSections(const std::vector<ConfigSection>& known) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_;
};

// YAML text of the sections with their current values, each key commented with its doc.
std::string DumpSections(const std::vector<ConfigSection>& sections);

}  // namespace lineloc::core
