// The channel across MPI ranks (docs/mpi.md), behind app::ChannelDistribution; compiled only in
// an MPI build (-DTERRAINFO_MPI=ON), where ThisProcessDistribution() returns it under mpirun.
#include <memory>

#include "app/channel_job.h"
#include "app/keep_channel.h"
#include "channel/channel_file.h"
#include "core/error.h"
#include "mpi/channel_mpi.h"
#include "mpi/session.h"

namespace terrainfo::app {

namespace {

using json = nlohmann::json;

class MpiChannelDistribution : public ChannelDistribution {
 public:
  bool Leader() const override { return mpi::Rank() == 0; }

  void Prepare(const ChannelJobOptions& o, ChannelOptions& channel) override {
    if (o.mpi_accumulate == "owners") {
      accumulation_ = mpi::Accumulation::kOwners;
    } else if (o.mpi_accumulate == "rows") {
      accumulation_ = mpi::Accumulation::kRows;
    } else if (o.mpi_accumulate == "sums") {
      accumulation_ = mpi::Accumulation::kSums;
    } else {
      throw FieldError("mpi_accumulate", o.mpi_accumulate, "expected owners, rows or sums");
    }
    // Collective: every rank, before the computation. The automatic store budget (a quarter of
    // the RAM) is shared by the ranks on a node.
    node_ranks_ = mpi::RanksOnThisNode();
    node_cpus_ = mpi::CpusOfThisNode();
    if (o.store_mb == -1) channel.store_budget_bytes /= static_cast<size_t>(node_ranks_);
  }

  ChannelResult Compute(const ChannelJobOptions& o, const std::vector<Camera>& cameras,
                        const Mesh& mesh, const VisibilityEngine& engine,
                        const ChannelOptions& options, const std::string& metadata_json,
                        const std::function<void(OutputDir&)>& on_created,
                        std::optional<OutputDir>& out, KeptChannel& kept, json& mpi_json) override {
    const Stopwatch clock;
    const bool root = Leader();
    mpi::DistributedChannelInfo info;
    std::unique_ptr<mpi::RowGather> gather;
    ChannelResult result =
        mpi::ComputeChannelDistributed(cameras, mesh.NumTriangles(), engine, options, accumulation_,
                                       &info, o.keep_channel ? &gather : nullptr);
    if (root) {
      out.emplace(o.out);
      on_created(*out);
    }
    if (o.keep_channel) {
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
      kept.seconds_render = clock.Seconds();
    }
    mpi_json = {{"ranks", info.ranks},
                {"threads_per_rank", result.threads},
                {"views_per_rank", info.views_per_rank},
                {"distribution", "dynamic: views claimed one at a time from a shared counter"},
                {"accumulation", o.mpi_accumulate},
                {"reduction",
                 accumulation_ == mpi::Accumulation::kOwners
                     ? "rows cut by triangle owner, each range accumulated in view order by its "
                       "owner; ranges gathered"
                 : accumulation_ == mpi::Accumulation::kRows
                     ? "rows sent to rank 0, accumulated in view order; sums broadcast"
                     : "per-rank sums in double, fixed-order binomial tree; broadcast"},
                {"sums_bytes", info.reduce_bytes},
                {"seconds_reduce", info.seconds_reduce}};
    return result;
  }

  int WriteThreads(int run_threads) override {
    mpi::RunOn(node_cpus_);  // rank 0 alone writes: on its node's cores, not just the one it had
    return std::max(1, run_threads) * node_ranks_;
  }

 private:
  mpi::Accumulation accumulation_ = mpi::Accumulation::kOwners;
  int node_ranks_ = 1;
  std::vector<int> node_cpus_;
};

}  // namespace

std::shared_ptr<ChannelDistribution> ThisProcessDistribution() {
  if (!mpi::Active()) return nullptr;
  return std::make_shared<MpiChannelDistribution>();
}

bool CanDistribute() { return true; }

}  // namespace terrainfo::app
