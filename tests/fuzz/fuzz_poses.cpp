// libFuzzer targets for the pose parsers (tests/fuzz/README.md). One source, one target per parser
// (selected by TERRAINFO_FUZZ_TARGET at compile time). A parser may throw InputError for bad input;
// anything else (a crash, another exception, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "src/core/error.h"
#include "viewsets/poses.h"

namespace {

void Run(std::string_view text) {
  using namespace terrainfo;
#if TERRAINFO_FUZZ_TARGET == 1
  ParseCsvPoses(text, "fuzz.csv");
#elif TERRAINFO_FUZZ_TARGET == 2
  // cameras.txt and images.txt from one input, split at the first NUL (or all cameras).
  const size_t cut = text.find('\0');
  const std::string_view cams = text.substr(0, cut);
  const std::string_view images = cut == std::string_view::npos ? "" : text.substr(cut + 1);
  ParseColmapPoses(cams, "cameras.txt", images, "images.txt");
#elif TERRAINFO_FUZZ_TARGET == 3
  ParseMetashapePoses(text, "fuzz.xml");
#elif TERRAINFO_FUZZ_TARGET == 4
  const size_t cut = text.find('\0');
  ParseBundlerPoses(text.substr(0, cut), "bundle.out",
                    cut == std::string_view::npos ? "" : text.substr(cut + 1), "list.txt",
                    [](const std::string&) {
                      return std::optional<std::array<int, 2> >({640, 480});
                    });
#else
  ParseAnchorPoses(text, "anchor.txt", 1024);
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    Run(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const terrainfo::InputError&) {}
  return 0;
}
