#pragma once
// terrainfo enhance as a library call (docs/enhance.md): a polygonal measure (or obscurances)
// blended into the model's own textures, baked into its atlas, and exported as enhanced.obj/.mtl,
// enhanced.ply, enhanced.glb, frame.json, the enhanced textures (PNG) and, for a DEM with an
// orthophoto, orthophoto_enhanced.tif.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/app/channel_job.h"
#include "src/app/job.h"

namespace terrainfo::app {

struct EnhanceOptions {
  EnhanceOptions() { channel_job.views.clear(); }  // no view set unless one is given

  // The output folder of an earlier terrainfo channel run (its summary.json names the input,
  // polygonal.csv holds the measures). Empty: the channel job runs first, into out/channel.
  std::string channel;
  // Without `channel`: the input, the view set and the channel job's settings (its texture and out
  // are the enhance job's). Its threads are the whole job's worker threads (0 = every core); its
  // quiet is the front end's, for the JobProgress it passes.
  ChannelJobOptions channel_job;
  std::string texture;         // orthophoto draped on a DEM ("": the channel run's, if any)
  std::string measure = "i2";  // i1, i2, i3, i1_tsallis, i2_tsallis or obscurance
  double power = 4.0;          // grey exponent p of g = (1 - s)^p, > 0
  double weight = 1.0;         // blend weight w of grey and thermal, 0 to 1
  double opacity = 1.0;        // opacity of multiply, overlay, softlight, luminosity, equalize
  std::string mode = "grey";   // grey, thermal, multiply, overlay, softlight, luminosity, equalize
  std::string interpolation = "vertex";  // vertex (barycentric over vertex values) or face
  double clip = 0.001;                   // clip fraction c of the display scaling, 0 <= c < 1
  int obscurance_rays = 64;              // obscurance: rays per triangle
  double obscurance_distance = 0.25;     // obscurance: d_max as a fraction of the bounding radius
  int texture_size = 8192;               // largest side of the orthophoto texture draped on a DEM
  std::string obj_up =
      "z";          // enhanced.obj's up axis: z (the CRS's axes) or y ((x, z, -y), as .glb)
  std::string out;  // the output folder (created; written only on success)

  // FieldError naming the first wrong field (mode, measure, interpolation, power, clip, weight,
  // opacity, the obscurance settings, texture_size, obj_up, out).
  void Check() const;
};

struct EnhanceResult {
  std::string out;                    // the output folder as given
  std::string measure;                // the measure blended
  std::string mode;                   // the blend mode's name
  double mean_grey = 0;               // L, the area-weighted mean grey
  size_t triangles = 0;               // of the model
  bool textured = false;              // some triangle has a texture baked
  std::vector<std::string> textures;  // the enhanced textures written (PNG), in order
  bool orthophoto = false;            // orthophoto_enhanced.tif written
  bool ran_channel = false;           // the channel job ran into out/channel
  double seconds = 0;
  nlohmann::json summary;  // what summary.json holds
};

// Runs the whole job and commits the output folder. Throws InputError (FieldError for an option)
// for bad input before any output exists, IoError when writing fails.
EnhanceResult RunEnhance(const EnhanceOptions& options, const JobProgress& progress);

}  // namespace terrainfo::app
