#pragma once
// The channel kept (ChannelJobOptions::keep_channel, `terrainfo channel --keep-channel`): pass 1 of
// the channel also streams every view's row, in view order, into the channel file
// (src/channel/channel_file.h, docs/bestviews.md) through ChannelOptions::on_row: no extra
// rendering, and the measures are bitwise those of a run without keep_channel (tested).
#include <string>
#include <vector>

#include "src/channel/channel.h"
#include "src/channel/channel_file.h"
#include "src/channel/rasterizer.h"
#include "src/app/input.h"
#include "viewsets/viewsets.h"

namespace terrainfo::app {

struct ChannelJobOptions;

struct KeptChannel {
  size_t file_bytes = 0, row_bytes = 0, nonzeros = 0;
  double seconds_render = 0;  // the channel computation that wrote the file (both passes)
};

// The file's metadata block: input (absolute path and import flags), view set, raster options,
// resolution and every camera (docs/bestviews.md).
std::string ChannelFileMetadata(const ChannelJobOptions& options, const JobInput& input,
                                const ViewSet& views, bool photos, const RasterOptions& raster);

// The channel file's header for this mesh, view count and metadata block.
ChannelFileHeader ChannelFileHeaderOf(const Mesh& mesh, size_t num_views,
                                      const std::string& metadata_json);

}  // namespace terrainfo::app
