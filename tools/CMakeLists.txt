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

# Example of the C++ training API (README, "Training batches").
add_executable(print_batches examples/print_batches.cc)
target_link_libraries(print_batches PRIVATE gtforge_pipelines)
gtforge_warnings(print_batches)

# The Python module `gtforge` (tools/python, pybind11): build/python/gtforge*.so, `import gtforge`
# with PYTHONPATH=build/python. Needs Debian's python3-dev and pybind11-dev; the libraries it
# links are built position-independent.
option(GTFORGE_PYTHON "Build the Python module (Debian: python3-dev pybind11-dev)" ON)
if(GTFORGE_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, which has python3-numpy / python3-torch
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(NOT Python3_Development.Module_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "The Python module needs Python 3 headers and pybind11 (Debian: apt-get install "
                        "python3-dev pybind11-dev, as scripts/install-deps.sh does); or configure with "
                        "-DGTFORGE_PYTHON=OFF to build without it")
  endif()
  set_target_properties(gtforge_data gtforge_formats gtforge_render gtforge_pipelines PROPERTIES POSITION_INDEPENDENT_CODE ON)
  pybind11_add_module(gtforge_python python/gtforge_module.cc python/keypoint_bindings.cc python/render_bindings.cc)
  set_target_properties(gtforge_python PROPERTIES OUTPUT_NAME gtforge
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
  target_link_libraries(gtforge_python PRIVATE gtforge_pipelines)
  gtforge_warnings(gtforge_python)
endif()
