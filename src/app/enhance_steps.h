#pragma once
// The steps of the enhance job (app/enhance.h): where the measure comes from, what is baked, and
// the files written. Internal to src/app; app/enhance.cpp runs them in order.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/app/enhance.h"
#include "src/app/input.h"
#include "src/core/image.h"
#include "src/core/output_dir.h"
#include "terrain/export_textured.h"
#include "terrain/orthophoto.h"
#include "texture/bake_plan.h"
#include "texture/blend.h"
#include "texture/grey_field.h"

namespace terrainfo::app::enhance {

// What the enhancement is computed from.
struct Source {
  JobInput input;
  std::vector<double> values;  // the measure per triangle (obscurances: filled later)
  std::string texture;         // orthophoto to drape ("" none)
  nlohmann::json channel;      // summary.json "channel": the run the measure came from (null: none)
};

// From the folder of an earlier channel run: its recorded input re-read, the measure's column of
// its polygonal.csv (none for obscurances), the texture given or else the one it draped.
Source LoadChannelFolder(const std::string& dir, const EnhanceOptions& options);
// Without a channel folder the channel job runs first, unless the measure is obscurance and no
// view set is given (then the input alone is read).
bool RunsChannel(const EnhanceOptions& options);
// The input alone (obscurances without a view set).
Source LoadInputOnly(const EnhanceOptions& options);
// The channel job run into `dir` (inside the job's staging folder) and read back.
Source RunChannelInto(const EnhanceOptions& options, const std::string& dir,
                      const JobProgress& progress);

// Obscurances W (1 = open) of every triangle into `values`; returns summary.json "obscurance".
nlohmann::json ComputeObscurances(const EnhanceOptions& options, const Mesh& mesh,
                                  std::vector<double>& values, const JobProgress& progress);

// A texture to bake, its image read (or draped) before anything is written.
struct Bake {
  TextureBake plan;
  std::optional<Image8> image;
};

// What is exported: the input's UVs and materials (a mesh) or the draped orthophoto (a DEM), and
// the textures to bake.
struct Model {
  TexturedMesh exported;
  std::vector<std::array<uint8_t, 3>> given_colours;  // the mesh's vertex colours (empty: none)
  std::vector<Bake> bakes;
  bool textured = false;  // some bake has triangles
};
// `drape`: the orthophoto draped on the DEM (its image moves into the bake).
Model PlanModel(const JobInput& input, const std::string& texture,
                std::optional<DrapedTexture>& drape);

// Bakes (or equalises) every texture with triangles into OUT/OUTPUT (PNG), each image released
// once written, and flags the materials of a texture with transparent texels (texture_alpha);
// returns summary.json "textures". The names must have been asked of `out` already.
nlohmann::json WriteTextures(OutputDir& out, Model& model, const GreyField& field,
                             const BlendOptions& blend, int threads, const JobProgress& progress);
// orthophoto_enhanced.tif: the orthophoto on its own grid blended with the field; returns
// summary.json "orthophoto".
nlohmann::json WriteOrthophoto(OutputDir& out, const std::string& texture, const JobInput& input,
                               const GreyField& field, const BlendOptions& blend, int threads,
                               const JobProgress& progress);
// enhanced.ply (the measure and the grey as scalar fields, the vertex grey also as "quality"),
// enhanced.obj/.mtl (axes `obj_axes`), enhanced.glb (vertex colours in all three only when nothing
// is textured: they would enhance the texture a second time) and frame.json.
void WriteExports(OutputDir& out, const TexturedMesh& exported, const std::string& measure,
                  const std::vector<double>& values, const GreyField& field, bool textured,
                  MeshAxes obj_axes);
// summary.json with "outputs" (set in `summary` too); `channel_folder`: the channel job's folder
// channel/ is listed last as "channel/" (its files are that job's own).
void WriteEnhanceSummary(OutputDir& out, nlohmann::json& summary, bool channel_folder);

}  // namespace terrainfo::app::enhance
