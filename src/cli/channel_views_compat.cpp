// Transitional: the ChannelArgs forms of the view loading, forwarding to app/view_loading.h, until
// no command uses them (then this file and its declarations in commands.h go).
#include "app/view_loading.h"
#include "cli/commands.h"

namespace terrainfo::cli {

ChannelArgs WithDefaultResolution(const ChannelArgs& given) {
  ChannelArgs a = given;
  a.resolution_px = app::DefaultedResolution(a.views, a.resolution_px);
  return a;
}

ViewSourceOptions MakeViewSourceOptions(const ChannelArgs& a) {
  return app::MakeViewSourceOptions(a.ViewLoad());
}

ViewSet LoadChannelViews(const ChannelArgs& a, const Mesh& mesh, const ViewSourceOptions& o) {
  return app::LoadJobViews(a.ViewLoad(), mesh, o);
}

int LongestSide(const std::vector<Camera>& cameras) { return app::LongestSide(cameras); }

}  // namespace terrainfo::cli
