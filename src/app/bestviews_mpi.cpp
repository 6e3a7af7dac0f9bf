// The bestviews selection across MPI ranks behind app::BestviewsDistribution (docs/mpi.md).
#include "src/app/bestviews_mpi.h"

#include <utility>

#include "src/core/error.h"
#include "src/mpi/best_views_mpi.h"
#include "src/mpi/session.h"

namespace terrainfo::app {

namespace {

class MpiBestviewsDistribution : public BestviewsDistribution {
 public:
  bool Spreads(const BestviewsOptions& o) const override {
    const bool whole_channel = !o.compare.empty() || o.chapter5 || !o.candidates.empty();
    if (mpi::Size() > 1 && whole_channel) {
      throw InputError(OptionName("compare") + ", " + OptionName("chapter5") + " and " +
                       OptionName("candidates") +
                       " run in one process: start them without mpirun (docs/mpi.md)");
    }
    return !whole_channel;
  }

  bool Leader() const override { return mpi::Rank() == 0; }

  ChannelFile Read(const std::string& path) override {
    channel_ = mpi::ReadDistributedChannel(path);
    ChannelFile header_only;  // the rows stay in `channel_`, each rank with its own
    header_only.header = channel_.file.header;
    header_only.file_bytes = channel_.file.file_bytes;
    header_only.channel.num_triangles = channel_.file.channel.num_triangles;
    return header_only;
  }

  DistributedSelection Select(const BestViewsOptions& o) override {
    DistributedSelection s;
    s.stats = std::move(channel_.stats);
    s.importance = ScaledImportance(s.stats, o.score);
    s.result = mpi::SelectBestViewsDistributed(channel_, s.stats, s.importance, o);
    s.views_in_channel = channel_.num_views;
    s.nonzeros = channel_.nonzeros;
    s.mpi = {{"ranks", mpi::Size()}, {"rows", "view v on rank v mod ranks"}};
    return s;
  }

 private:
  mpi::DistributedChannel channel_;
};

}  // namespace

std::shared_ptr<BestviewsDistribution> BestviewsAcrossRanks() {
  if (!mpi::Active()) return nullptr;
  return std::make_shared<MpiBestviewsDistribution>();
}

}  // namespace terrainfo::app
