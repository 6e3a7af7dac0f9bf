// libFuzzer target of the texture image reader (texture/image_io.h, OpenImageIO underneath): the
// input is written to a file and read back with ReadImage. It may reject input only with
// terrainfo::InputError; any crash, other exception, sanitizer report or allocation beyond the
// memory budget (run with -rss_limit_mb) is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "src/core/error.h"
#include "texture/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string p = std::string(tmp && *tmp ? tmp : "/tmp") + "/terrainfo-fuzz-image-" +
                    std::to_string(::getpid());
    ::setenv("TERRAINFO_MAX_MEMORY_MB", "256", 1);  // the budget the reader must keep to
    return p;
  }();
  // The format is chosen by the file's first bytes (OpenImageIO probes them); the name says PNG.
  std::FILE* f = std::fopen((path + ".png").c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    terrainfo::ReadImage(path + ".png");
  } catch (const terrainfo::InputError&) {}
  return 0;
}
