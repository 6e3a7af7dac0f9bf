#include "src/cli/field_flags.h"

#include <algorithm>
#include <map>

namespace terrainfo::cli {

std::string FlagOfField(const std::string& field) {
  // Fields whose flag is not the field's own name.
  static const std::map<std::string, std::string> kFlags = {
      {"near_m", "--near"},
      {"max_views", "--n"},
      {"resolution_px", "--resolution"},
      {"photo_long_side_px", "--resolution"},
      {"distance_factor", "--distance"},
      {"tsallis_alpha", "--alpha"},
      {"coverage_target", "--coverage"},
      {"max_texture_side", "--texture-size"},
      {"view_spec", "--views"},
      {"rays", "--obscurance-rays"},
      {"max_distance_fraction", "--obscurance-distance"},
      {"view_names", "--view"},
      {"fov_deg", "--fov"},
  };
  const auto it = kFlags.find(field);
  if (it != kFlags.end()) return it->second;
  std::string flag = "--" + field;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

std::string ReportedMessage(const FieldError& e) { return e.MessageAs(FlagOfField(e.field())); }

}  // namespace terrainfo::cli
