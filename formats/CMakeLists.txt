file(GLOB GTFORGE_FORMATS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
find_package(JPEG REQUIRED)  # libjpeg(-turbo), which OpenCV decodes with: full JPEG checks
add_library(gtforge_formats STATIC ${GTFORGE_FORMATS_SOURCES})
target_link_libraries(gtforge_formats
  PUBLIC gtforge_data nlohmann_json::nlohmann_json
  PRIVATE ZLIB::ZLIB yaml-cpp assimp::assimp opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio OpenEXR::OpenEXR TinyGLTF::TinyGLTF JPEG::JPEG)
gtforge_warnings(gtforge_formats)
