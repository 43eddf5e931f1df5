#include "lineloc/core/option_text.h"

#include <cmath>
#include <cstdlib>

namespace lineloc::core {

bool ParseOptionText(const std::string& text, double* value) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool ParseOptionText(const std::string& text, int* value) {
  double v = 0.0;
  if (!ParseOptionText(text, &v) || v != std::floor(v) || std::abs(v) > 2e9) return false;
  *value = static_cast<int>(v);
  return true;
}

bool ParseOptionText(const std::string& text, bool* value) {
  static constexpr const char* kTrue[] = {"true", "True", "TRUE", "yes", "Yes", "YES",
                                          "on",   "On",   "ON",   "y",   "Y"};
  static constexpr const char* kFalse[] = {"false", "False", "FALSE", "no", "No", "NO",
                                           "off",   "Off",   "OFF",   "n",  "N"};
  for (const char* t : kTrue) {
    if (text == t) return *value = true, true;
  }
  for (const char* f : kFalse) {
    if (text == f) return *value = false, true;
  }
  return false;
}

bool ParseOptionText(const std::string& text, const EnumField& value) {
  for (size_t i = 0; i < value.names.size(); ++i) {
    if (text == value.names[i]) {
      value.set(static_cast<int>(i));
      return true;
    }
  }
  return false;
}

std::string OptionExpectation(const char* type) {
  const std::string t = type;
  if (t == "double") return "a finite number";
  if (t == "int") return "an integer";
  if (t == "bool") return "true or false";
  return "a string";
}

std::string OptionExpectation(const EnumField& value) {
  std::string allowed;
  for (const char* n : value.names) allowed += (allowed.empty() ? "" : ", ") + std::string(n);
  return "one of " + allowed;
}

namespace {

// Sets the field named `key` from `text`; remembers whether it exists and what it expected.
class TextSetter final : public FieldVisitor {
 public:
  TextSetter(const std::string& key, const std::string& text) : key_(key), text_(text) {}
  void Field(const char* name, double* v, const char*) override { Set(name, v, "double"); }
  void Field(const char* name, int* v, const char*) override { Set(name, v, "int"); }
  void Field(const char* name, bool* v, const char*) override { Set(name, v, "bool"); }
  void Field(const char* name, std::string* v, const char*) override {
    if (key_ == name) found_ = ok_ = true, *v = text_;
  }
  void Field(const char* name, const EnumField& v, const char*) override {
    if (key_ != name) return;
    found_ = true;
    ok_ = ParseOptionText(text_, v);
    expected_ = OptionExpectation(v);
  }
  bool found() const { return found_; }
  bool ok() const { return ok_; }
  const std::string& expected() const { return expected_; }

 private:
  template <typename T>
  void Set(const char* name, T* v, const char* type) {
    if (key_ != name) return;
    found_ = true;
    ok_ = ParseOptionText(text_, v);
    expected_ = OptionExpectation(type);
  }
  const std::string& key_;
  const std::string& text_;
  bool found_ = false, ok_ = false;
  std::string expected_;
};

}  // namespace

Status SetOptionFromText(const ConfigSection& section, const std::string& key,
                         const std::string& text) {
  TextSetter setter(key, text);
  section.visit(&setter);
  const std::string name = section.name + "." + key;
  if (!setter.found()) return Status::InvalidArgument("no option " + name);
  if (!setter.ok()) {
    return Status::InvalidArgument(name + " must be " + setter.expected() + ", not '" + text + "'");
  }
  return Status::Ok();
}

}  // namespace lineloc::core
