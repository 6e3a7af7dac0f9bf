#include "src/cli/view_options.h"

#include <cerrno>
#include <cstdlib>

#include "src/app/view_loading.h"

namespace terrainfo::cli {

void AddResolutionOption(CLI::App& cmd, int& resolution_px, const std::string& what) {
  using app::kMaxResolution;
  using app::kMinResolution;
  cmd.add_option("--resolution", resolution_px, what)
      ->transform(CLI::Validator(
          [](std::string& v) -> std::string {
            if (v == "full") {
              v = "0";
              return "";
            }
            char* end = nullptr;
            errno = 0;
            const long n = std::strtol(v.c_str(), &end, 10);
            if (v.empty() || *end != '\0' || errno != 0 || n < kMinResolution ||
                n > kMaxResolution) {
              return "expected a side in pixels from " + std::to_string(kMinResolution) + " to " +
                     std::to_string(kMaxResolution) + ", or full (got " + v + ")";
            }
            return "";
          },
          "PIXELS|full"));
}

}  // namespace terrainfo::cli
