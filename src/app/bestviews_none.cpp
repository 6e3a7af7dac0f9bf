// A build without MPI: bestviews always runs in this process.
#include "src/app/bestviews_mpi.h"

namespace terrainfo::app {

std::shared_ptr<BestviewsDistribution> BestviewsAcrossRanks() { return nullptr; }

}  // namespace terrainfo::app
