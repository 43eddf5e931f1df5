cmake_minimum_required(VERSION 3.20)
project(lineloc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LINELOC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LINELOC_BUILD_BENCH "Build lineloc-bench" ON)
# libFuzzer harnesses of the readers (clang only; a build dir of its own: scripts/fuzz.sh). This
# build then holds the harnesses and nothing else.
option(LINELOC_FUZZ "Build only the libFuzzer harnesses (tests/fuzz)" OFF)
set(LINELOC_DATA_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/data"
    CACHE PATH "Default location of the real test data (overridden at run time by LINELOC_DATA)")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Every find_package lives here; targets take what they need PRIVATE.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d line_descriptor ximgproc)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(PCL QUIET COMPONENTS common kdtree search features segmentation filters io surface sample_consensus octree)
find_package(glfw3 QUIET)
# Python bindings: Debian's pybind11 and the system python3 (with python3-numpy), not a python3
# that happens to come first on PATH.
find_program(LINELOC_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT Python3_EXECUTABLE AND LINELOC_SYSTEM_PYTHON3)
  set(Python3_EXECUTABLE ${LINELOC_SYSTEM_PYTHON3})
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
option(LINELOC_BUILD_PYTHON "Build the Python module (pybind11)" ${pybind11_FOUND})
include(cmake/LinelocRosbag.cmake)
option(LINELOC_WITH_ROSBAG "Read and write ROS 1 bags (lineloc_bag)" ${LINELOC_ROSBAG_FOUND})
if(LINELOC_WITH_ROSBAG AND NOT LINELOC_ROSBAG_FOUND)
  message(FATAL_ERROR "LINELOC_WITH_ROSBAG is ON but rosbag_storage was not found")
endif()

include(cmake/LinelocHelpers.cmake)

if(LINELOC_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(shaders)
add_subdirectory(core)
add_subdirectory(render)
add_subdirectory(app)

if(LINELOC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(LINELOC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
include(cmake/LinelocInstall.cmake)
