#pragma once

// One `--kebab-case` command-line flag per field of an options struct (VisitFields), documented
// by the field's doc string: `FlagAdder flags(sub); options.VisitFields(&flags);`.

#include "lineloc/core/options.h"

#include <CLI/CLI.hpp>

#include <string>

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

 private:
  template <typename T>
  void Add(const char* name, T* value, const char* doc) {
    std::string flag = std::string("--") + name;
    for (char& c : flag) c = c == '_' ? '-' : c;
    app_->add_option(flag, *value, doc)->capture_default_str();
  }
  CLI::App* app_;
};

}  // namespace lineloc::app
