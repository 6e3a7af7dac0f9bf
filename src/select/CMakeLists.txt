# N best views, the chapter-5 merged-view selections and coverage (docs/bestviews.md).
add_library(terrainfo_select
  best_views.cpp
  merged_views.cpp)
target_include_directories(terrainfo_select PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_select PUBLIC terrainfo_core terrainfo_channel PRIVATE terrainfo_warnings)
