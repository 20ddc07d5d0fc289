file(GLOB GTFORGE_DATA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gtforge_data STATIC ${GTFORGE_DATA_SOURCES})
target_include_directories(gtforge_data PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gtforge_data PUBLIC Eigen3::Eigen)
gtforge_warnings(gtforge_data)
# The voting kernels' square roots vectorise only without errno (no other effect on the results).
set_source_files_properties(voting_kernels.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
