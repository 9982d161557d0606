# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets, one per parser (AGRONAV_FUZZ=ON, clang). scripts/fuzz.sh builds their seed
# corpora and runs them; tests/fuzz/corpus/regressions holds the inputs that once failed.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AGRONAV_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

function(agronav_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE agronav::agronav)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  agronav_target_warnings(${name})
endfunction()

agronav_add_fuzzer(fuzz_pcd fuzz_cloud.cpp)
target_compile_definitions(fuzz_pcd PRIVATE AGRONAV_FUZZ_EXT=".pcd")
agronav_add_fuzzer(fuzz_ply fuzz_cloud.cpp)
target_compile_definitions(fuzz_ply PRIVATE AGRONAV_FUZZ_EXT=".ply")
agronav_add_fuzzer(fuzz_nav2 fuzz_nav2.cpp)
target_link_libraries(fuzz_nav2 PRIVATE ZLIB::ZLIB)  # crc32, to write PNG chunk CRCs anew
agronav_add_fuzzer(fuzz_mapdir fuzz_mapdir.cpp)
agronav_add_fuzzer(fuzz_tree_csv fuzz_tree_csv.cpp)
agronav_add_fuzzer(fuzz_geojson fuzz_geojson.cpp)
agronav_add_fuzzer(fuzz_config fuzz_config.cpp)
agronav_add_fuzzer(fuzz_tmap fuzz_tmap.cpp)

# Seeds PCL writes that agronav does not (binary_compressed, ascii with extra fields).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE ${PCL_LIBRARIES})
target_include_directories(fuzz_make_seeds SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
