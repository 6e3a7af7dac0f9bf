// An MPI build (-DTERRAINFO_MPI=ON): the channel across the ranks when mpirun started this
// process (src/mpi/channel_runner_mpi.h, docs/mpi.md), else in this process.
#include "src/app/channel_job.h"
#include "src/mpi/channel_runner_mpi.h"

namespace terrainfo::app {

std::shared_ptr<ChannelRunner> ThisProcessChannelRunner(const std::string& accumulation) {
  return mpi::MakeChannelRunner(mpi::ParseAccumulation(accumulation));
}

bool CanDistribute() { return true; }

}  // namespace terrainfo::app
