#pragma once
// Which textures an enhancement bakes (docs/enhance.md): one enhanced copy of every distinct
// texture image a model's materials use, named after it, with the triangles drawn with it.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace terrainfo {

struct TextureBake {
  std::string source;               // the texture image file
  std::string output;               // "STEM_enhanced.png" ("STEM_2_enhanced.png", ... if taken)
  std::vector<uint32_t> triangles;  // the triangles textured with it, in increasing order
};

struct BakePlan {
  std::vector<TextureBake> bakes;             // in the order the materials first use them
  std::vector<std::string> material_outputs;  // per material: its bake's output ("" untextured)
};

// The bakes of a model with materials using `material_textures` (per material the texture file,
// "" when it has none or it was not found), `triangle_material` (per triangle, 0xFFFFFFFF = none)
// and `triangle_uvs` (per triangle its corners' UV indices, 0xFFFFFFFF = none; empty when the model
// has no UVs: nothing is baked). A triangle is baked when its material is textured and all three
// corners have UVs. Bakes without triangles are kept (their output is still the material's).
BakePlan PlanTextureBakes(const std::vector<std::string>& material_textures,
                          const std::vector<uint32_t>& triangle_material,
                          const std::vector<std::array<uint32_t, 3>>& triangle_uvs);

}  // namespace terrainfo
