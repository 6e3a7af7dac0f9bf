#pragma once
// MPI for `mpirun -np K terrainfo channel|bestviews` (docs/mpi.md). Compiled only with
// -DTERRAINFO_MPI=ON; no MPI type appears in this header.
//
// terrainfo initialises MPI only when an MPI launcher started it (the environment names a rank:
// mpirun/mpiexec of Open MPI, MPICH's PMI, PMIx, Slurm). Started any other way, even from an MPI
// build, it never touches MPI and behaves exactly as a build without it.
#include <string>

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

bool LaunchedByMpi();  // the environment of an MPI launcher
bool Active();         // MPI is initialised (a Session started it)
int Rank();            // 0 when not active
int Size();            // 1 when not active
int RanksOnThisNode(); // ranks sharing this node's memory (1 when not active)
// Threads may call MPI one at a time (MPI_THREAD_SERIALIZED or better was provided). When false,
// the distributed channel renders with one thread per rank.
bool ThreadsSerialized();

// Prints "terrainfo: rank R: error: MESSAGE" and aborts the whole job with `exit_code`
// (MPI_Abort): the other ranks are stopped wherever they are, so none waits forever in a
// collective for a rank that failed.
[[noreturn]] void AbortJob(const std::string& message, int exit_code);

}  // namespace terrainfo::mpi
