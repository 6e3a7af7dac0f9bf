#include "src/mpi/session.h"

#include <mpi.h>
#include <sched.h>

#include <cstring>

#include <cstdio>
#include <cstdlib>

namespace terrainfo::mpi {

namespace {

bool g_started = false;
int g_provided = MPI_THREAD_SINGLE;

}  // namespace

bool LaunchedByMpi() {
  // Open MPI's mpirun, PMIx (Open MPI 5, prrte), MPICH/Hydra (PMI), Slurm's srun.
  for (const char* name :
       {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "SLURM_PROCID"}) {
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

std::vector<int> CpusOfThisNode() {
  if (!g_started) return {};
  cpu_set_t mine;
  CPU_ZERO(&mine);
  const bool known = sched_getaffinity(0, sizeof mine, &mine) == 0;
  // Every rank takes part in the collective, whether or not it could read its mask.
  std::vector<unsigned char> bits(sizeof(cpu_set_t) + 1, 0);
  std::memcpy(bits.data(), &mine, sizeof mine);
  bits.back() = known ? 1 : 0;
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int ranks = 1;
  MPI_Comm_size(node, &ranks);
  std::vector<unsigned char> all(bits.size() * static_cast<size_t>(ranks));
  MPI_Allgather(bits.data(), static_cast<int>(bits.size()), MPI_UNSIGNED_CHAR, all.data(),
                static_cast<int>(bits.size()), MPI_UNSIGNED_CHAR, node);
  MPI_Comm_free(&node);
  cpu_set_t any;
  CPU_ZERO(&any);
  for (int r = 0; r < ranks; ++r) {
    const unsigned char* rank_bits = all.data() + bits.size() * static_cast<size_t>(r);
    if (rank_bits[sizeof(cpu_set_t)] == 0) return {};  // one mask unknown: claim nothing
    cpu_set_t theirs;
    std::memcpy(&theirs, rank_bits, sizeof theirs);
    CPU_OR(&any, &any, &theirs);
  }
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &any)) cpus.push_back(c);
  }
  return cpus;
}

void RunOn(const std::vector<int>& cpus) {
  if (cpus.empty()) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c : cpus) {
    if (c >= 0 && c < CPU_SETSIZE) CPU_SET(c, &set);
  }
  (void)sched_setaffinity(0, sizeof set, &set);  // best effort: on failure the old mask holds
}

bool ThreadsSerialized() { return g_started && g_provided >= MPI_THREAD_SERIALIZED; }

void AbortJob(const std::string& message, int exit_code) {
  std::fprintf(stderr, "terrainfo: rank %d: error: %s\n", Rank(), message.c_str());
  std::fflush(stderr);
  if (g_started) MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::exit(exit_code);
}

}  // namespace terrainfo::mpi
