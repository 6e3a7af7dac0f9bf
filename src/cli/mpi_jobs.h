#pragma once
// The CLI side of `mpirun -np K terrainfo channel|bestviews` (docs/mpi.md); compiled only with
// -DTERRAINFO_MPI=ON (TERRAINFO_WITH_MPI).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "channel/channel.h"
#include "cli/keep_channel.h"
#include "core/mesh.h"
#include "core/output_dir.h"

namespace terrainfo::cli {

// The channel across the ranks (src/mpi/channel_mpi.h). Rank 0 creates `out` only after every rank
// has finished both passes, so that a rank failing in them leaves no output behind; with
// --keep-channel rank 0 then writes channel.tfc from the rows the ranks send in view order
// (`metadata_json`: ChannelFileMetadata). The viewpoint measures are complete on rank 0 only.
// `mpi_json` gets summary.json's "mpi" block (ranks, views per rank, reduction).
ChannelResult ComputeChannelAcrossRanks(const ChannelArgs& args, const std::vector<Camera>& cameras,
                                        const Mesh& mesh, const VisibilityEngine& engine,
                                        const ChannelOptions& options,
                                        const std::string& metadata_json,
                                        std::optional<OutputDir>& out, KeptChannel& kept,
                                        nlohmann::json& mpi_json);

}  // namespace terrainfo::cli
