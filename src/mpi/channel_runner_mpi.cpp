#include "src/mpi/channel_runner_mpi.h"

#include <utility>
#include <vector>

#include "src/core/error.h"
#include "src/mpi/session.h"

namespace terrainfo::mpi {

namespace {

class DistributedChannelRunner final : public ChannelRunner {
 public:
  explicit DistributedChannelRunner(Accumulation accumulation)
      : accumulation_(accumulation),
        rank_(Rank()),
        node_ranks_(RanksOnThisNode()),
        node_cpus_(CpusOfThisNode()) {}

  bool distributed() const override { return true; }
  bool leader() const override { return rank_ == 0; }
  int processes_on_node() const override { return node_ranks_; }

  ChannelResult Run(const std::vector<Camera>& cameras, size_t num_triangles,
                    const VisibilityEngine& engine, const ChannelOptions& options,
                    const ChannelRowSink* rows, ChannelRunInfo* info) override {
    const bool want_rows = rows != nullptr || options.on_row;
    DistributedChannelInfo distributed;
    std::unique_ptr<RowGather> gather;
    ChannelResult result =
        ComputeChannelDistributed(cameras, num_triangles, engine, options, accumulation_,
                                  &distributed, want_rows ? &gather : nullptr);
    if (want_rows) {
      if (leader() && rows != nullptr && rows->open) rows->open();
      gather->ForEachRow([&](size_t v, const ViewHits& hits) {  // called on rank 0 only
        if (options.on_row) options.on_row(v, hits);
        if (rows != nullptr && rows->row) rows->row(v, hits);
      });
    }
    if (info != nullptr) {
      *info = ChannelRunInfo{};
      info->ranks = distributed.ranks;
      info->views_per_rank = std::move(distributed.views_per_rank);
      info->accumulation = AccumulationName(accumulation_);
      info->distribution = "dynamic: views claimed one at a time from a shared counter";
      info->reduction =
          accumulation_ == Accumulation::kOwners
              ? "rows cut by triangle owner, each range accumulated in view order by its owner; "
                "ranges gathered"
          : accumulation_ == Accumulation::kRows
              ? "rows sent to rank 0, accumulated in view order; sums broadcast"
              : "per-rank sums in double, fixed-order binomial tree; broadcast";
      info->sums_bytes = distributed.reduce_bytes;
      info->seconds_reduce = distributed.seconds_reduce;
    }
    return result;
  }

  void UseNodeCores() override { RunOn(node_cpus_); }

 private:
  const Accumulation accumulation_;
  const int rank_;
  const int node_ranks_;
  const std::vector<int> node_cpus_;
};

}  // namespace

Accumulation ParseAccumulation(const std::string& name) {
  if (name == "owners") return Accumulation::kOwners;
  if (name == "rows") return Accumulation::kRows;
  if (name == "sums") return Accumulation::kSums;
  throw FieldError("mpi_accumulate", name, "expected owners, rows or sums");
}

const char* AccumulationName(Accumulation accumulation) {
  switch (accumulation) {
    case Accumulation::kOwners: return "owners";
    case Accumulation::kRows: return "rows";
    case Accumulation::kSums: return "sums";
  }
  return "owners";
}

std::unique_ptr<ChannelRunner> MakeDistributedChannelRunner(Accumulation accumulation) {
  return std::make_unique<DistributedChannelRunner>(accumulation);
}

std::unique_ptr<ChannelRunner> MakeChannelRunner(Accumulation accumulation) {
  if (Active()) return MakeDistributedChannelRunner(accumulation);
  return MakeLocalChannelRunner();
}

}  // namespace terrainfo::mpi
