add_library(terrainfo_channel
  rasterizer.cpp
  measures.cpp
  sparse_store.cpp
  channel_file.cpp
  agreement.cpp
  channel.cpp)
target_include_directories(terrainfo_channel PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(terrainfo_channel PUBLIC terrainfo_core PRIVATE terrainfo_warnings)
# The rasterizer's vector and scalar sample tests must round alike: no fused multiply-adds.
set_source_files_properties(rasterizer.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
