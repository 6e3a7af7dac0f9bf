#include "core/error.h"

namespace terrainfo {

void ThrowInput(const std::string& file, const std::string& what) {
  throw InputError(file + ": " + what);
}

}  // namespace terrainfo
