find_package(benchmark REQUIRED)

# Google Benchmark of the visibility channel on synthetic terrains (docs/performance.md).
add_executable(channel_bench channel_bench.cpp)
target_link_libraries(channel_bench PRIVATE terrainfo_channel terrainfo_viewsets terrainfo_testutil
  benchmark::benchmark terrainfo_warnings)

# Writes a synthetic GeoTIFF DEM for end-to-end timings of `terrainfo channel`.
add_executable(make_synthetic_dem make_synthetic_dem.cpp)
target_link_libraries(make_synthetic_dem PRIVATE terrainfo_testutil GDAL::GDAL terrainfo_warnings)
