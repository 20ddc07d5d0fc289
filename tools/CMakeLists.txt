# The top layer (DESIGN.md §1), in three targets:
#   pipelines/  gtforge_pipelines  whole jobs as functions (render a BOP dataset from a spec, ScanNet
#                                  export, fruxel pass, ...), reporting through ProgressReporter
#   bench/      gtforge_bench      the `gtforge bench ...` measurements, each against its reference
#   cli/        gtforge_cli        CLI11 subcommands: options, help, exit codes, progress bars, one
#                                  pipeline call each; plus the `gtforge` binary (main.cc)
file(GLOB GTFORGE_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pipelines/*.cc)
add_library(gtforge_pipelines STATIC ${GTFORGE_PIPELINE_SOURCES})
target_link_libraries(gtforge_pipelines
  PUBLIC gtforge_annotate gtforge_formats gtforge_render gtforge_data
  PRIVATE opencv_core opencv_imgproc)
gtforge_warnings(gtforge_pipelines)

file(GLOB GTFORGE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
# libspng: only `bench codecs`' reference for the 16-bit PNG encoder (Debian libspng-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
add_library(gtforge_bench STATIC ${GTFORGE_BENCH_SOURCES})
target_link_libraries(gtforge_bench
  PUBLIC gtforge_pipelines CLI11::CLI11
  PRIVATE embree opencv_core opencv_imgproc opencv_imgcodecs assimp::assimp PkgConfig::SPNG)
gtforge_warnings(gtforge_bench)

# Everything but main() is a library, so tests can run the commands without a process.
file(GLOB GTFORGE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
list(REMOVE_ITEM GTFORGE_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cc)
add_library(gtforge_cli STATIC ${GTFORGE_CLI_SOURCES})
target_link_libraries(gtforge_cli
  PUBLIC gtforge_pipelines gtforge_bench CLI11::CLI11
  PRIVATE opencv_core opencv_imgproc)
gtforge_warnings(gtforge_cli)

add_executable(gtforge cli/main.cc)
target_link_libraries(gtforge PRIVATE gtforge_cli)
gtforge_warnings(gtforge)
