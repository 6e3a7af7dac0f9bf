# channel and bestviews across MPI ranks (docs/mpi.md); only with -DTERRAINFO_MPI=ON. MPI stays a
# PRIVATE dependency: no MPI type appears in these headers.
add_library(terrainfo_mpi
  session.cpp
  channel_mpi.cpp
  best_views_mpi.cpp)
target_include_directories(terrainfo_mpi PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(terrainfo_mpi PUBLIC terrainfo_core terrainfo_channel terrainfo_select
  PRIVATE MPI::MPI_CXX terrainfo_warnings)
target_compile_definitions(terrainfo_mpi PUBLIC TERRAINFO_WITH_MPI)
