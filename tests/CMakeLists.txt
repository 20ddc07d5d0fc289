# One test binary; every tests/*_test.cc is part of it. Tests find the built CLI and the
# repository through these definitions.
file(GLOB GTFORGE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(gtforge_tests ${GTFORGE_TEST_SOURCES} test_util.cc)
target_link_libraries(gtforge_tests PRIVATE gtforge_cli GTest::gtest GTest::gtest_main
  CGAL::CGAL embree opencv_core opencv_imgcodecs)
target_compile_definitions(gtforge_tests PRIVATE
  GTFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GTFORGE_BINARY="$<TARGET_FILE:gtforge>"
  ASSIMP_TESTMODELS_DIR="/usr/share/assimp/models")
add_dependencies(gtforge_tests gtforge)
gtforge_warnings(gtforge_tests)
include(GoogleTest)
gtest_discover_tests(gtforge_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
