#pragma once
// The bestviews selection across MPI ranks (docs/mpi.md, src/mpi/best_views_mpi.h): implemented in
// src/app/bestviews_mpi.cpp in an MPI build (-DTERRAINFO_MPI=ON), by bestviews_none.cpp (always
// null) in every other build.
#include <memory>

#include "src/app/bestviews.h"

namespace terrainfo::app {

// The distribution of this process when mpirun started it (view v's row on rank v mod ranks, the
// selection bitwise the single-process one); null otherwise.
std::shared_ptr<BestviewsDistribution> BestviewsAcrossRanks();

}  // namespace terrainfo::app
