// A build without MPI: the channel is always computed in this process.
#include "app/channel_job.h"

namespace terrainfo::app {

std::shared_ptr<ChannelDistribution> ThisProcessDistribution() { return nullptr; }

bool CanDistribute() { return false; }

}  // namespace terrainfo::app
