#pragma once
// The channel across MPI ranks behind the ChannelRunner interface (channel/channel_runner.h), so
// that a front end chooses between one process and the ranks of a job once, where it starts.
// No MPI type appears in this header.
#include <memory>
#include <string>

#include "src/channel/channel_runner.h"
#include "src/mpi/channel_mpi.h"

namespace terrainfo::mpi {

// "owners", "rows" or "sums"; anything else throws FieldError("mpi_accumulate", name, "expected
// owners, rows or sums").
Accumulation ParseAccumulation(const std::string& name);
const char* AccumulationName(Accumulation accumulation);

// ComputeChannelDistributed over the ranks of MPI_COMM_WORLD. Collective: every rank makes it at
// the same point of the job (it asks which ranks share its node, and their cores). The leader is
// rank 0; the rows for a ChannelRowSink (and options.on_row) come after both passes, gathered
// from the ranks that rendered them.
std::unique_ptr<ChannelRunner> MakeDistributedChannelRunner(Accumulation accumulation);

// The runner of this process: MakeDistributedChannelRunner when an MPI launcher started it and
// MPI is initialised (Active(), session.h), else MakeLocalChannelRunner(). Collective in the first
// case.
std::unique_ptr<ChannelRunner> MakeChannelRunner(Accumulation accumulation = Accumulation::kOwners);

}  // namespace terrainfo::mpi
