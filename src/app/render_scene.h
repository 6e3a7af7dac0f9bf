#pragma once
// What terrainfo render draws (app/render.h): the model with its colours (materials, or a measure
// of a channel folder), the viewpoints of a channel folder, and the cameras.
#include <array>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/app/input.h"
#include "src/app/render.h"
#include "src/core/camera.h"
#include "src/core/image.h"
#include "src/render/renderer.h"

namespace terrainfo::app {

// The model and its colours: textures and images live here while the scene borrows them.
struct RenderModel {
  JobInput input;
  std::vector<Image8> textures;
  RenderScene scene;
  nlohmann::json summary;  // the channel folder's summary.json (with options.channel)
};

// Loads the model of `o` (enhanced, channel or input) coloured by its measure or its materials;
// missing textures become notes.
std::unique_ptr<RenderModel> LoadRenderModel(const RenderJobOptions& o,
                                             std::vector<std::string>& notes);

// The viewpoints of channel's viewpoints.csv as markers coloured by `measure` (the values returned
// in `values`), radius_m in size.
std::vector<RenderMarker> ViewSphereMarkers(const std::filesystem::path& csv,
                                            const std::string& measure, const Frame& frame,
                                            double radius_m, std::vector<double>& values);

// "X,Y,Z"-style lists of n numbers; FieldError of `field` otherwise.
std::vector<double> ParseNumbers(const std::string& text, size_t n, const std::string& field);
Vec3d ParseVec(const std::string& text, const std::string& field);
// "WxH", 1 to 16384 a side; FieldError of size otherwise.
std::array<int, 2> ParseSize(const std::string& text);

// The cameras to render: the free camera, the named views of `views`, or an overview framing the
// model and its markers.
std::vector<Camera> RenderCameras(const RenderJobOptions& o, const Mesh& mesh,
                                  const std::vector<RenderMarker>& markers);

}  // namespace terrainfo::app
