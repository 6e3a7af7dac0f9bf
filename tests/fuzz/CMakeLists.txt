# libFuzzer targets for every pose parser: configure with clang and -DTERRAINFO_FUZZ=ON
# (tests/fuzz/README.md). fuzz_csv, fuzz_colmap, fuzz_metashape, fuzz_bundler, fuzz_anchor, and
# fuzz_image for the texture image reader.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TERRAINFO_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
set(_targets csv colmap metashape bundler anchor)
set(_index 1)
foreach(name IN LISTS _targets)
  add_executable(fuzz_${name} fuzz_poses.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE TERRAINFO_FUZZ_TARGET=${_index})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${name} PRIVATE terrainfo_viewsets terrainfo_warnings)
  math(EXPR _index "${_index} + 1")
endforeach()

# The texture image reader (ReadImage, OpenImageIO underneath): fuzz_image.
add_executable(fuzz_image fuzz_image.cpp)
target_compile_options(fuzz_image PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_image PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_image PRIVATE terrainfo_texture terrainfo_warnings)
