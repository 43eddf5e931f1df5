#pragma once

// Options from text, one rule for every reader: the config file (YAML scalars), GUI scripts
// (`set SECTION.KEY VALUE`) and GUI sessions all set a visited field through these.

#include "lineloc/core/options.h"
#include "lineloc/core/status.h"

#include <string>

namespace lineloc::core {

// The value of `text` as the field's type would read it; false (value untouched) when it does
// not parse. Numbers: the whole text, finite; integers: a whole number within +-2e9; booleans:
// true/false, yes/no, on/off, y/n (lower, Capitalised or UPPER case, as YAML 1.1); enums: one
// of the table's names exactly.
bool ParseOptionText(const std::string& text, double* value);
bool ParseOptionText(const std::string& text, int* value);
bool ParseOptionText(const std::string& text, bool* value);
bool ParseOptionText(const std::string& text, const EnumField& value);

// What a field of each type expects, for messages: "a finite number", "an integer", "true or
// false", "a string", "one of fast, reference".
std::string OptionExpectation(const char* type);
std::string OptionExpectation(const EnumField& value);

// Sets the one field `key` of `section` (its visitor) from `text`. Errors: NotFound-style
// InvalidArgument "no option SECTION.KEY" or "SECTION.KEY must be EXPECTATION, not 'TEXT'".
[[nodiscard]] Status SetOptionFromText(const ConfigSection& section, const std::string& key,
                                       const std::string& text);

}  // namespace lineloc::core
