add_library(terrainfo_channel
  raster_options.cpp
  rasterizer.cpp
  raster_clusters.cpp
  centre_snapper.cpp
  analytic_areas.cpp
  analytic_avx512.cpp
  item_worker.cpp
  measures.cpp
  sparse_store.cpp
  channel_file.cpp
  agreement.cpp
  ordered_views.cpp
  channel.cpp
  channel_runner.cpp)
target_include_directories(terrainfo_channel PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_channel PUBLIC terrainfo_core PRIVATE ZLIB::ZLIB terrainfo_warnings)
# The analytic areas' AVX-512 kernels must round as the scalar code they mirror
# (analytic_areas.cpp): no fused multiply-adds in them. Only their target("avx512f") functions have
# FMA instructions to contract into (the other files are built for the x86-64 baseline), so this is
# the one file that needs the flag.
set_source_files_properties(analytic_avx512.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
