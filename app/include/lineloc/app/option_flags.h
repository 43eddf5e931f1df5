#pragma once

// One `--kebab-case` command-line flag per field of an options struct (VisitFields), documented
// by the field's doc string: `FlagAdder flags(sub); options.VisitFields(&flags);`.

#include "lineloc/core/options.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace lineloc::app {

class FlagAdder final : public core::FieldVisitor {
 public:
  explicit FlagAdder(CLI::App* app) : app_(app) {}
  void Field(const char* name, double* value, const char* doc) override { Add(name, value, doc); }
  void Field(const char* name, int* value, const char* doc) override { Add(name, value, doc); }
  void Field(const char* name, bool* value, const char* doc) override { Add(name, value, doc); }
  void Field(const char* name, std::string* value, const char* doc) override {
    Add(name, value, doc);
  }
  // An enum flag takes one of the table's names.
  void Field(const char* name, const core::EnumField& value, const char* doc) override {
    std::vector<std::string> names(value.names.begin(), value.names.end());
    app_->add_option_function<std::string>(
            FlagName(name),
            [value, names](const std::string& text) {
              const auto it = std::find(names.begin(), names.end(), text);
              value.set(static_cast<int>(it - names.begin()));
            },
            doc)
        ->check(CLI::IsMember(names));
  }

 private:
  static std::string FlagName(const char* name) {
    std::string flag = std::string("--") + name;
    for (char& c : flag) c = c == '_' ? '-' : c;
    return flag;
  }
  template <typename T>
  void Add(const char* name, T* value, const char* doc) {
    app_->add_option(FlagName(name), *value, doc)->capture_default_str();
  }
  CLI::App* app_;
};

}  // namespace lineloc::app
