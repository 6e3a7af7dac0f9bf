find_package(benchmark REQUIRED)

# Google Benchmark of the visibility channel on synthetic terrains (docs/performance.md).
add_executable(channel_bench channel_bench.cpp)
target_link_libraries(channel_bench PRIVATE terrainfo_channel terrainfo_viewsets terrainfo_testutil
  benchmark::benchmark terrainfo_warnings)

# Writes a synthetic GeoTIFF DEM for end-to-end timings of `terrainfo channel`.
add_executable(make_synthetic_dem make_synthetic_dem.cpp)
target_link_libraries(make_synthetic_dem PRIVATE terrainfo_testutil GDAL::GDAL terrainfo_warnings)

# Google Benchmark of terrainfo bestviews: greedy selection and channel file read (docs/bestviews.md).
add_executable(bestviews_bench bestviews_bench.cpp)
target_link_libraries(bestviews_bench PRIVATE terrainfo_select terrainfo_channel terrainfo_viewsets
  terrainfo_testutil benchmark::benchmark terrainfo_warnings)

# Google Benchmark of atlas baking: an 8192 x 8192 texture for a 1M-triangle model (docs/enhance.md).
add_executable(enhance_bench enhance_bench.cpp)
target_link_libraries(enhance_bench PRIVATE terrainfo_texture terrainfo_testutil benchmark::benchmark
  terrainfo_warnings)

# Google Benchmark of the OSMesa renderer: 1024x1024, 1M textured triangles (docs/render.md).
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE terrainfo_render terrainfo_testutil benchmark::benchmark
  terrainfo_warnings)

# Google Benchmark of the three visibility engines, 100K to 20M triangles (docs/engines.md).
add_executable(engines_bench engines_bench.cpp)
target_link_libraries(engines_bench PRIVATE terrainfo_engines terrainfo_channel terrainfo_viewsets
  terrainfo_testutil benchmark::benchmark terrainfo_warnings)

# Writes the non-DEM meshes of the convergence study (cliff scan, remesh, closed boulder) with CGAL,
# and prints triangle-shape statistics (docs/convergence.md).
add_executable(make_study_mesh make_study_mesh.cpp)
target_link_libraries(make_study_mesh PRIVATE CGAL::CGAL GDAL::GDAL terrainfo_warnings)
# CGAL's triangulation headers trip GCC 12's -Wnull-dereference (as in terrain/mesh_orient.cpp).
set_source_files_properties(make_study_mesh.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
