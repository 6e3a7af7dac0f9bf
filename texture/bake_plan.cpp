#include "texture/bake_plan.h"

#include <filesystem>
#include <map>
#include <set>

namespace terrainfo {

namespace {

constexpr uint32_t kNone = 0xFFFFFFFFu;  // no material, no UV
constexpr size_t kNoBake = static_cast<size_t>(-1);

std::string UniqueName(const std::string& stem, std::set<std::string>& used) {
  std::string name = stem + "_enhanced.png";
  for (int k = 2; used.count(name); ++k) name = stem + "_" + std::to_string(k) + "_enhanced.png";
  used.insert(name);
  return name;
}

}  // namespace

BakePlan PlanTextureBakes(const std::vector<std::string>& material_textures,
                          const std::vector<uint32_t>& triangle_material,
                          const std::vector<std::array<uint32_t, 3>>& triangle_uvs) {
  BakePlan plan;
  std::set<std::string> used;
  std::map<std::string, size_t> bake_of;  // texture file -> bake
  std::vector<size_t> material_bake;      // per material: its bake (kNoBake: none)
  for (const std::string& texture : material_textures) {
    size_t bake = kNoBake;
    if (!texture.empty() && !triangle_uvs.empty()) {
      auto [it, fresh] = bake_of.try_emplace(texture, plan.bakes.size());
      if (fresh) {
        plan.bakes.push_back(
            {texture, UniqueName(std::filesystem::path(texture).stem().string(), used), {}});
      }
      bake = it->second;
    }
    material_bake.push_back(bake);
    plan.material_outputs.push_back(bake == kNoBake ? std::string() : plan.bakes[bake].output);
  }
  if (triangle_uvs.empty() || triangle_material.empty()) return plan;
  for (size_t z = 0; z < triangle_material.size(); ++z) {
    const uint32_t m = triangle_material[z];
    if (m == kNone || material_bake[m] == kNoBake) continue;
    const auto& t = triangle_uvs[z];
    if (t[0] == kNone || t[1] == kNone || t[2] == kNone) continue;
    plan.bakes[material_bake[m]].triangles.push_back(static_cast<uint32_t>(z));
  }
  return plan;
}

}  // namespace terrainfo
