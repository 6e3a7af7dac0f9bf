#include "cli/mpi_jobs.h"

#include <chrono>
#include <memory>

#include "channel/channel_file.h"
#include "core/error.h"
#include "mpi/channel_mpi.h"
#include "mpi/session.h"

namespace terrainfo::cli {

ChannelResult ComputeChannelAcrossRanks(const ChannelArgs& args, const std::vector<Camera>& cameras,
                                        const Mesh& mesh, const VisibilityEngine& engine,
                                        const ChannelOptions& options,
                                        const std::string& metadata_json,
                                        std::optional<OutputDir>& out, KeptChannel& kept,
                                        nlohmann::json& mpi_json) {
  mpi::Accumulation accumulation;
  if (args.mpi_accumulate == "owners") {
    accumulation = mpi::Accumulation::kOwners;
  } else if (args.mpi_accumulate == "rows") {
    accumulation = mpi::Accumulation::kRows;
  } else if (args.mpi_accumulate == "sums") {
    accumulation = mpi::Accumulation::kSums;
  } else {
    throw InputError("--mpi-accumulate " + args.mpi_accumulate + ": expected owners, rows or sums");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const bool root = mpi::Rank() == 0;
  mpi::DistributedChannelInfo info;
  std::unique_ptr<mpi::RowGather> gather;
  ChannelResult result =
      mpi::ComputeChannelDistributed(cameras, mesh.NumTriangles(), engine, options, accumulation,
                                     &info, args.keep_channel ? &gather : nullptr);
  if (root) out.emplace(args.out);
  if (args.keep_channel) {
    std::unique_ptr<ChannelFileWriter> writer;
    if (root) {
      ChannelFileHeader header;
      header.num_triangles = mesh.NumTriangles();
      header.num_views = cameras.size();
      header.mesh_fingerprint = MeshFingerprint(mesh);
      header.metadata_json = metadata_json;
      writer = std::make_unique<ChannelFileWriter>(out->File("channel.tfc").string(), header);
    }
    gather->ForEachRow([&](size_t, const ViewHits& hits) { writer->Append(hits); });
    if (root) {
      writer->Finish();
      kept.file_bytes = writer->bytes();
      kept.row_bytes = writer->row_bytes();
      kept.nonzeros = writer->nonzeros();
    }
    kept.seconds_render =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  mpi_json = {
      {"ranks", info.ranks},
      {"threads_per_rank", result.threads},
      {"views_per_rank", info.views_per_rank},
      {"distribution", "dynamic: views claimed one at a time from a shared counter"},
      {"accumulation", args.mpi_accumulate},
      {"reduction", accumulation == mpi::Accumulation::kOwners
                        ? "rows cut by triangle owner, each range accumulated in view order by its "
                          "owner; ranges gathered"
                    : accumulation == mpi::Accumulation::kRows
                        ? "rows sent to rank 0, accumulated in view order; sums broadcast"
                        : "per-rank sums in double, fixed-order binomial tree; broadcast"},
      {"sums_bytes", info.reduce_bytes},
      {"seconds_reduce", info.seconds_reduce}};
  return result;
}

}  // namespace terrainfo::cli
