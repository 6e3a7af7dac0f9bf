# channel and bestviews across MPI ranks (docs/mpi.md); only with -DTERRAINFO_MPI=ON. MPI stays a
# PRIVATE dependency: no MPI type appears in the public headers (mpi_common.h, which includes
# <mpi.h>, is internal to this folder).
add_library(terrainfo_mpi
  session.cpp
  mpi_common.cpp
  accumulate_rows.cpp
  accumulate_sums.cpp
  accumulate_owners.cpp
  row_gather.cpp
  channel_mpi.cpp
  channel_runner_mpi.cpp
  best_views_mpi.cpp)
target_include_directories(terrainfo_mpi PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_mpi PUBLIC terrainfo_core terrainfo_channel terrainfo_select
  PRIVATE MPI::MPI_CXX terrainfo_warnings)
target_compile_definitions(terrainfo_mpi PUBLIC TERRAINFO_WITH_MPI)
