// A build without MPI: the channel always runs in this process.
#include "src/app/channel_job.h"

namespace terrainfo::app {

std::shared_ptr<ChannelRunner> ThisProcessChannelRunner(const std::string&) {
  return MakeLocalChannelRunner();
}

bool CanDistribute() { return false; }

}  // namespace terrainfo::app
