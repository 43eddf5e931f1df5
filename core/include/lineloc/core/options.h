#pragma once

#include "lineloc/core/status.h"

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace lineloc::core {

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
