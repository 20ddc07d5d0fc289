# One test binary per tests/*_test.cc (so a change rebuilds only its own test), all linked
# against the whole suite. Tests find the built CLI and the repository through definitions.
add_library(gtforge_test_util STATIC test_util.cc)
target_link_libraries(gtforge_test_util PUBLIC gtforge_cli GTest::gtest)
target_compile_definitions(gtforge_test_util PRIVATE
  GTFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GTFORGE_BINARY="$<TARGET_FILE:gtforge>"
  ASSIMP_TESTMODELS_DIR="/usr/share/assimp/models")
include(GoogleTest)
file(GLOB GTFORGE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(source ${GTFORGE_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE gtforge_test_util GTest::gtest_main
    CGAL::CGAL embree opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_aruco opencv_videoio)
  add_dependencies(${name} gtforge)
  gtforge_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()
add_subdirectory(fuzz)
# A real one-node Slurm (slurm-wlm + munge, started and stopped by the script): gtforge slurm
# render's 4-task array and merge job against the unsharded render (issue 14). Needs root.
add_test(NAME slurm_cluster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh
  $<TARGET_FILE:gtforge> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_cluster PROPERTIES TIMEOUT 420)

# The Python module under a torch DataLoader with 2 workers (Debian's python3-torch, CPU).
if(TARGET gtforge_python AND NOT GTFORGE_SANITIZE)
  add_test(NAME python_dataloader
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_dataloader_test.py
                   $<TARGET_FILE:gtforge> $<TARGET_FILE_DIR:gtforge_python> ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_dataloader PROPERTIES TIMEOUT 300)
  # gtforge.BopDataset (pose and fruxel samples) under a DataLoader with 2 workers, checked in numpy.
  add_test(NAME python_bop
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_bop_test.py
                   $<TARGET_FILE:gtforge> $<TARGET_FILE_DIR:gtforge_python> ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_bop PROPERTIES TIMEOUT 300)
  # The keypoint targets and voting decoders through the module (issue 17).
  add_test(NAME python_keypoints
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_keypoints_test.py $<TARGET_FILE_DIR:gtforge_python>)
  set_tests_properties(python_keypoints PROPERTIES TIMEOUT 120)
endif()
