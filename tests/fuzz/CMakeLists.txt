# Fuzzing (tests/fuzz): the entry functions are one library, used by
#   - the libFuzzer targets fuzz_<target> (GTFORGE_FUZZ=ON, clang), one per parser, and
#   - fuzz_regression_test (normal builds), which feeds every file of regressions/<target>/ and
#     corpus/<target>/ to the same entry function.
add_library(gtforge_fuzz_entries STATIC fuzz_entries.cc)
target_link_libraries(gtforge_fuzz_entries PUBLIC gtforge_formats)
target_include_directories(gtforge_fuzz_entries PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(gtforge_fuzz_entries PRIVATE GTFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtforge_warnings(gtforge_fuzz_entries)

if(GTFORGE_FUZZ)
  set(GTFORGE_FUZZ_TARGETS scene_spec ply mesh_obj mesh_gltf sens bop_json scannet det_inputs board_spec npy)
  foreach(t ${GTFORGE_FUZZ_TARGETS})
    add_executable(fuzz_${t} fuzz_${t}.cc)
    target_link_libraries(fuzz_${t} PRIVATE gtforge_fuzz_entries)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    gtforge_warnings(fuzz_${t})
  endforeach()
else()
  add_executable(fuzz_regression_test fuzz_regression_test.cc)
  target_link_libraries(fuzz_regression_test PRIVATE gtforge_fuzz_entries GTest::gtest_main)
  target_compile_definitions(fuzz_regression_test PRIVATE GTFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtforge_warnings(fuzz_regression_test)
  gtest_discover_tests(fuzz_regression_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()
