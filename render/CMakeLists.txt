file(GLOB GTFORGE_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gtforge_render STATIC ${GTFORGE_RENDER_SOURCES})
target_link_libraries(gtforge_render PUBLIC gtforge_data Threads::Threads PRIVATE embree)
gtforge_warnings(gtforge_render)
