#include "mpi/session.h"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>

namespace terrainfo::mpi {

namespace {

bool g_started = false;
int g_provided = MPI_THREAD_SINGLE;

}  // namespace

bool LaunchedByMpi() {
  // Open MPI's mpirun, PMIx (Open MPI 5, prrte), MPICH/Hydra (PMI), Slurm's srun.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE",
                           "SLURM_PROCID"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

Session::Session(int* argc, char*** argv) {
  if (!LaunchedByMpi()) return;
  // Pass 1 renders with several threads per rank and they claim views through MPI: one at a time
  // (under a mutex) is enough.
  if (MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &g_provided) != MPI_SUCCESS) {
    std::fprintf(stderr, "terrainfo: error: MPI_Init_thread failed\n");
    std::exit(1);
  }
  g_started = true;
}

Session::~Session() {
  if (!g_started) return;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

bool Active() { return g_started; }

int Rank() {
  if (!g_started) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int Size() {
  if (!g_started) return 1;
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

int RanksOnThisNode() {
  if (!g_started) return 1;
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int s = 1;
  MPI_Comm_size(node, &s);
  MPI_Comm_free(&node);
  return s;
}

bool ThreadsSerialized() { return g_started && g_provided >= MPI_THREAD_SERIALIZED; }

void AbortJob(const std::string& message, int exit_code) {
  std::fprintf(stderr, "terrainfo: rank %d: error: %s\n", Rank(), message.c_str());
  std::fflush(stderr);
  if (g_started) MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::exit(exit_code);
}

}  // namespace terrainfo::mpi
