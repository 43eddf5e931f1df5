#include "lineloc/core/options.h"

#include "lineloc/core/option_text.h"

#include "yaml_util.h"

#include <cmath>
#include <cstdio>
#include <set>

namespace lineloc::core {

struct ConfigFile::Impl {
  YAML::Node root;
};

ConfigFile::ConfigFile() = default;
ConfigFile::~ConfigFile() = default;
ConfigFile::ConfigFile(ConfigFile&&) noexcept = default;
ConfigFile& ConfigFile::operator=(ConfigFile&&) noexcept = default;

Status ConfigFile::Load(const std::filesystem::path& path) {
  auto impl = std::make_unique<Impl>();
  LINELOC_RETURN_IF_ERROR(internal::LoadYamlFile(path, &impl->root));
  for (const auto& entry : impl->root) {
    // YAML allows any node as a key (`? {a: 1}`, `[a, b]: 1`); section names and option keys are
    // plain names, checked here once so that nothing later converts a key that is not one.
    if (!entry.first.IsScalar()) {
      return Status::ParseError(path, internal::LineOf(entry.first),
                                "a section name must be a plain name");
    }
    const std::string section = entry.first.as<std::string>();
    if (!entry.second.IsMap()) {
      return Status::ParseError(path, internal::LineOf(entry.first),
                                "section '" + section + "' must be a mapping of option: value");
    }
    for (const auto& key : entry.second) {
      if (!key.first.IsScalar()) {
        return Status::ParseError(path, internal::LineOf(key.first),
                                  "a key in section '" + section + "' must be a plain name");
      }
    }
  }
  impl_ = std::move(impl);
  path_ = path;
  return Status::Ok();
}

bool ConfigFile::loaded() const { return impl_ != nullptr; }

namespace {

// Reads the keys of one YAML section into the visited fields, remembering the first error.
class YamlReader final : public FieldVisitor {
 public:
  // With `only` set, the other keys are left alone (but still count as known).
  YamlReader(const std::filesystem::path& path, const YAML::Node& node, std::string section,
             std::string only = {})
      : path_(path), node_(node), section_(std::move(section)), only_(std::move(only)) {}

  // Scalars parse as their text, by the rules every option reader shares (option_text.h).
  void Field(const char* name, double* value, const char* /*doc*/) override {
    Read(
        name, [&](const YAML::Node& n) { return ParseOptionText(n.Scalar(), value); },
        OptionExpectation("double"));
  }
  void Field(const char* name, int* value, const char* /*doc*/) override {
    Read(
        name, [&](const YAML::Node& n) { return ParseOptionText(n.Scalar(), value); },
        OptionExpectation("int"));
  }
  void Field(const char* name, bool* value, const char* /*doc*/) override {
    Read(
        name, [&](const YAML::Node& n) { return ParseOptionText(n.Scalar(), value); },
        OptionExpectation("bool"));
  }
  void Field(const char* name, std::string* value, const char* /*doc*/) override {
    Read(
        name,
        [&](const YAML::Node& n) {
          *value = n.Scalar();
          return true;
        },
        OptionExpectation("string"));
  }
  void Field(const char* name, const EnumField& value, const char* /*doc*/) override {
    std::string text;
    Read(
        name,
        [&](const YAML::Node& n) {
          text = n.Scalar();
          return ParseOptionText(text, value);
        },
        OptionExpectation(value),
        [&] { return text.empty() ? std::string() : ", not '" + text + "'"; });
  }

  const std::set<std::string>& seen() const { return seen_; }
  const Status& status() const { return status_; }

 private:
  template <typename F>
  void Read(const char* name, F&& parse, const std::string& expected) {
    Read(name, parse, expected, [] { return std::string(); });
  }
  // `got` says what was found, for the message (enums name the rejected spelling).
  template <typename F, typename G>
  void Read(const char* name, F&& parse, const std::string& expected, G&& got) {
    seen_.insert(name);
    if (!only_.empty() && only_ != name) return;
    const YAML::Node n = node_[name];
    if (!n || !status_.ok()) return;
    bool ok = false;
    try {
      ok = n.IsScalar() && parse(n);
    } catch (const YAML::Exception&) {
      ok = false;
    }
    if (!ok) {
      status_ = Status::ParseError(path_, internal::LineOf(n),
                                   section_ + "." + name + " must be " + expected + got());
    }
  }

  const std::filesystem::path& path_;
  YAML::Node node_;
  std::string section_;
  std::string only_;
  std::set<std::string> seen_;
  Status status_;
};

class YamlWriter final : public FieldVisitor {
 public:
  explicit YamlWriter(std::string* out) : out_(out) {}
  void Field(const char* name, double* value, const char* doc) override {
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), "%.10g", *value);
    std::string text = buffer;
    if (text.find_first_of(".e") == std::string::npos && text.find("inf") == std::string::npos) {
      text += ".0";
    }
    Emit(name, text, doc);
  }
  void Field(const char* name, int* value, const char* doc) override {
    Emit(name, std::to_string(*value), doc);
  }
  void Field(const char* name, bool* value, const char* doc) override {
    Emit(name, *value ? "true" : "false", doc);
  }
  void Field(const char* name, std::string* value, const char* doc) override {
    Emit(name, "\"" + *value + "\"", doc);
  }
  void Field(const char* name, const EnumField& value, const char* doc) override {
    std::string allowed;
    for (const char* n : value.names) allowed += (allowed.empty() ? "" : " | ") + std::string(n);
    const char* current = value.current >= 0 ? value.names[value.current] : "unknown";
    Emit(name, current, (std::string(doc ? doc : "") + " (" + allowed + ")").c_str());
  }

 private:
  void Emit(const char* name, const std::string& value, const char* doc) {
    *out_ += "  " + std::string(name) + ": " + value;
    if (doc && *doc) *out_ += "  # " + std::string(doc);
    *out_ += "\n";
  }
  std::string* out_;
};

}  // namespace

Status ConfigFile::Apply(const ConfigSection& section) const {
  if (!impl_) return Status::Ok();
  const YAML::Node node = impl_->root[section.name];
  if (!node) return Status::Ok();
  YamlReader reader(path_, node, section.name);
  section.visit(&reader);
  LINELOC_RETURN_IF_ERROR(reader.status());
  return internal::CheckKnownKeys(path_, node, reader.seen(), "section '" + section.name + "'");
}

Status ConfigFile::ApplyKey(const ConfigSection& section, const std::string& key) const {
  if (!impl_) return Status::Ok();
  const YAML::Node node = impl_->root[section.name];
  if (!node) return Status::Ok();
  YamlReader reader(path_, node, section.name, key);
  section.visit(&reader);
  return reader.status();
}

std::vector<ConfigFile::KeyLine> ConfigFile::Keys() const {
  std::vector<KeyLine> keys;
  if (!impl_) return keys;
  for (const auto& section : impl_->root) {
    for (const auto& entry : section.second) {
      keys.push_back({section.first.as<std::string>(), entry.first.as<std::string>(),
                      internal::LineOf(entry.first)});
    }
  }
  return keys;
}

Status ConfigFile::CheckSections(const std::vector<ConfigSection>& known) const {
  if (!impl_) return Status::Ok();
  std::set<std::string> names;
  for (const ConfigSection& s : known) names.insert(s.name);
  return internal::CheckKnownKeys(path_, impl_->root, names, "the lineloc config");
}

std::string DumpSections(const std::vector<ConfigSection>& sections) {
  std::string out = "# lineloc configuration: every option with its default.\n";
  for (const ConfigSection& section : sections) {
    out += "\n# " + section.doc + "\n" + section.name + ":\n";
    YamlWriter writer(&out);
    section.visit(&writer);
  }
  return out;
}

}  // namespace lineloc::core
