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
