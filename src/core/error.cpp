#include "src/core/error.h"

#include <utility>

namespace terrainfo {

void ThrowInput(const std::string& file, const std::string& what) {
  throw InputError(file + ": " + what);
}

namespace {
std::string Compose(const std::string& name, const std::string& value,
                    const std::string& expected) {
  return name + (value.empty() ? "" : " " + value) + ": " + expected;
}
}  // namespace

FieldError::FieldError(std::string field, std::string value, std::string expected)
    : InputError(Compose(field, value, expected)),
      field_(std::move(field)),
      value_(std::move(value)),
      expected_(std::move(expected)) {}

namespace {
std::string (*g_namer)(const std::string&) = nullptr;
}  // namespace

std::string OptionName(const std::string& field) { return g_namer ? g_namer(field) : field; }
void SetOptionNamer(std::string (*namer)(const std::string& field)) { g_namer = namer; }

std::string FieldError::MessageAs(const std::string& name) const {
  return Compose(name, value_, expected_);
}

}  // namespace terrainfo
