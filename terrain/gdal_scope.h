#pragma once
// Private to terrain/: GDAL registration and a scoped error handler. Never include from a public
// header (CONVENTIONS.md: no GDAL types in public headers).
#include <cpl_error.h>
#include <gdal_priv.h>

#include <mutex>
#include <string>

namespace terrainfo::gdal {

// GDALAllRegister is not meant to run concurrently with itself; once per process is enough.
inline void EnsureRegistered() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

// Collapses a (possibly multi-line) message into one line: our errors are always one line.
inline std::string OneLine(std::string text) {
  for (char& ch : text) {
    if (ch == '\n' || ch == '\r' || ch == '\t') ch = ' ';
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// While alive, GDAL's messages on this thread come here instead of stderr (PDAL's ErrorHandler
// does the same). The last failure (or, failing that, the last warning) is kept so that our own
// error can quote it. Debug messages are dropped.
class ErrorScope {
 public:
  ErrorScope() { CPLPushErrorHandlerEx(&Handle, this); }
  ~ErrorScope() { CPLPopErrorHandler(); }
  ErrorScope(const ErrorScope&) = delete;
  ErrorScope& operator=(const ErrorScope&) = delete;

  bool HadFailure() const { return failures_ > 0; }
  // The most useful GDAL message seen so far, one line, "" when none.
  std::string Last() const { return last_failure_.empty() ? last_warning_ : last_failure_; }
  // " (GDAL: message)" when GDAL said something, else "": for appending to our own message.
  std::string Suffix() const {
    const std::string m = Last();
    return m.empty() ? std::string() : " (GDAL: " + m + ")";
  }
  void Clear() {
    failures_ = 0;
    last_failure_.clear();
    last_warning_.clear();
  }

 private:
  static void CPL_STDCALL Handle(CPLErr cls, CPLErrorNum, const char* msg) {
    auto* self = static_cast<ErrorScope*>(CPLGetErrorHandlerUserData());
    if (!self || !msg) return;
    if (cls == CE_Failure || cls == CE_Fatal) {
      ++self->failures_;
      self->last_failure_ = OneLine(msg);
    } else if (cls == CE_Warning) {
      self->last_warning_ = OneLine(msg);
    }
  }

  int failures_ = 0;
  std::string last_failure_, last_warning_;
};

}  // namespace terrainfo::gdal
