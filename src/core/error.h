#pragma once
// One exception family for the whole project (CONVENTIONS.md "Errors").
// InputError: the user's input is wrong (exit code 3). IoError: the system failed us (exit 1).
#include <stdexcept>
#include <string>

namespace terrainfo {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input: a file, field or option the user supplied. The message names the file (or option),
// the line or field where it applies, and what was expected. CLI exit code 3.
class InputError : public Error {
 public:
  using Error::Error;
};

// Bad value of one field of an options struct (the library's name for it, e.g. "area", "near_m",
// "max_views"): what() is "FIELD VALUE: EXPECTED" ("FIELD: EXPECTED" when value is empty). The
// library never knows how the value was given; a front end that took it from a flag or a keyword
// reports it under that name (the CLI: cli::ReportedMessage, "--area foo: ...").
class FieldError : public InputError {
 public:
  FieldError(std::string field, std::string value, std::string expected);
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& expected() const { return expected_; }
  // The message with `name` in place of the field: "NAME VALUE: EXPECTED".
  std::string MessageAs(const std::string& name) const;

 private:
  std::string field_, value_, expected_;
};

// The name under which an options field is reported in a composed message ("--out DIR would
// replace NAME's input"): the field itself ("out", "near_m") unless a front end set a namer (the
// CLI sets its flags: "--out", "--near"). Set once, at start-up, before any job runs.
std::string OptionName(const std::string& field);
void SetOptionNamer(std::string (*namer)(const std::string& field));

// Failure to read or write for reasons outside the input's content (disk full, permissions).
class IoError : public Error {
 public:
  using Error::Error;
};

// "FILE: what is wrong" — the one-line shape of every input error.
[[noreturn]] void ThrowInput(const std::string& file, const std::string& what);

// Process exit codes used by the CLI.
enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitUsage = 2, kExitBadInput = 3 };

}  // namespace terrainfo
