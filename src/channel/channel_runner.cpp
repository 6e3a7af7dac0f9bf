#include "src/channel/channel_runner.h"

namespace terrainfo {

namespace {

class LocalChannelRunner final : public ChannelRunner {
 public:
  bool distributed() const override { return false; }
  bool leader() const override { return true; }
  int processes_on_node() const override { return 1; }

  ChannelResult Run(const std::vector<Camera>& cameras, size_t num_triangles,
                    const VisibilityEngine& engine, const ChannelOptions& options,
                    const ChannelRowSink* rows, ChannelRunInfo* info) override {
    ChannelResult result;
    if (rows == nullptr) {
      result = ComputeChannel(cameras, num_triangles, engine, options);
    } else {
      options.Check();  // before the sink opens anything
      if (rows->open) rows->open();
      ChannelOptions with_rows = options;
      with_rows.on_row = [&](size_t v, const ViewHits& hits) {
        if (options.on_row) options.on_row(v, hits);
        if (rows->row) rows->row(v, hits);
      };
      result = ComputeChannel(cameras, num_triangles, engine, with_rows);
    }
    if (info != nullptr) {
      *info = ChannelRunInfo{};
      info->views_per_rank = {cameras.size()};
    }
    return result;
  }
};

}  // namespace

std::unique_ptr<ChannelRunner> MakeLocalChannelRunner() {
  return std::make_unique<LocalChannelRunner>();
}

}  // namespace terrainfo
