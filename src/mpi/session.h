#pragma once
// MPI for `mpirun -np K terrainfo channel|bestviews` (docs/mpi.md). Compiled only with
// -DTERRAINFO_MPI=ON; no MPI type appears in this header.
//
// terrainfo initialises MPI only when an MPI launcher started it (the environment names a rank:
// mpirun/mpiexec of Open MPI, MPICH's PMI, PMIx, Slurm). Started any other way, even from an MPI
// build, it never touches MPI and behaves exactly as a build without it.
#include <string>
#include <vector>

namespace terrainfo::mpi {

// RAII: MPI_Init_thread (MPI_THREAD_SERIALIZED requested) when launched by MPI, MPI_Finalize at
// the end. One per process, in main.
class Session {
 public:
  Session(int* argc, char*** argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

bool LaunchedByMpi();   // the environment of an MPI launcher
bool Active();          // MPI is initialised (a Session started it)
int Rank();             // 0 when not active
int Size();             // 1 when not active
int RanksOnThisNode();  // ranks sharing this node's memory (1 when not active)
// The CPUs this node's ranks may run on: the union of their affinity masks (collective: every
// rank calls it; empty when not active or when the masks cannot be read). A launcher binds each
// rank to its own core (Open MPI does by default for two ranks), so a rank that works on alone
// after the others finished (rank 0 writing the outputs) can take theirs with RunOn.
std::vector<int> CpusOfThisNode();
// Lets the calling thread, and the threads it starts from then on, run on any of `cpus` (nothing
// when empty; a failure leaves the binding as it was).
void RunOn(const std::vector<int>& cpus);
// Threads may call MPI one at a time (MPI_THREAD_SERIALIZED or better was provided). When false,
// the distributed channel renders with one thread per rank.
bool ThreadsSerialized();

// Prints "terrainfo: rank R: error: MESSAGE" and aborts the whole job with `exit_code`
// (MPI_Abort): the other ranks are stopped wherever they are, so none waits forever in a
// collective for a rank that failed.
[[noreturn]] void AbortJob(const std::string& message, int exit_code);

}  // namespace terrainfo::mpi
