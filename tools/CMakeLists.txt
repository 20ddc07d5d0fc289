# Everything but main() is a library, so tests can run the commands without a process.
file(GLOB GTFORGE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM GTFORGE_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(gtforge_cli STATIC ${GTFORGE_CLI_SOURCES})
target_link_libraries(gtforge_cli
  PUBLIC gtforge_annotate gtforge_formats gtforge_render gtforge_data CLI11::CLI11
  PRIVATE embree opencv_core opencv_imgproc)
gtforge_warnings(gtforge_cli)

add_executable(gtforge main.cc)
target_link_libraries(gtforge PRIVATE gtforge_cli)
gtforge_warnings(gtforge)
