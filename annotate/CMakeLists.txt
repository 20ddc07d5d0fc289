file(GLOB GTFORGE_ANNOTATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gtforge_annotate STATIC ${GTFORGE_ANNOTATE_SOURCES})
target_link_libraries(gtforge_annotate
  PUBLIC gtforge_data gtforge_render
  PRIVATE CGAL::CGAL opencv_core opencv_imgproc opencv_calib3d opencv_aruco)
gtforge_warnings(gtforge_annotate)
# CGAL's oriented_bounding_box (annotate/instance_boxes.cc) needs its Eigen support enabled.
target_compile_definitions(gtforge_annotate PRIVATE CGAL_EIGEN3_ENABLED)
