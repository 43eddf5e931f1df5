# A project outside the lineloc tree that uses the installed package the way a user would:
#   cmake -S tests/consumer -B B -DCMAKE_PREFIX_PATH=<install prefix> && cmake --build B
# CTest (tests/CMakeLists.txt) installs the build tree into a prefix, then configures, builds and
# runs this project against it.
cmake_minimum_required(VERSION 3.20)
project(lineloc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(lineloc 0.1 CONFIG REQUIRED COMPONENTS core render)

# The contract of lineloc::core: no GL and none of its private dependencies in its interface.
get_target_property(core_links lineloc::core INTERFACE_LINK_LIBRARIES)
foreach(dependency IN ITEMS opencv ceres pcl yaml glfw imgui)
  string(TOLOWER "${core_links}" core_links_lower)
  if(core_links_lower MATCHES "${dependency}")
    message(FATAL_ERROR "lineloc::core passes ${dependency} on to consumers: ${core_links}")
  endif()
endforeach()

add_executable(consumer_core consumer_core.cpp)
target_link_libraries(consumer_core PRIVATE lineloc::core)

add_executable(consumer_render consumer_render.cpp)
target_link_libraries(consumer_render PRIVATE lineloc::render)
