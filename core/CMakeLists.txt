# lineloc_core: geometry, cameras, line maps, I/O, detection, extraction, matching, tracking,
# evaluation and simulation. No GL, GLFW or ImGui.
#
# Sources are globbed so that parallel work on separate components never edits one list; each
# component keeps its files under core/src/ (private headers beside them).
file(GLOB_RECURSE LINELOC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# Shared: its heavy dependencies (Ceres, OpenCV, PCL, yaml-cpp) stay private to the library, so
# the installed lineloc::core asks a consumer for Eigen only.
lineloc_add_library(lineloc_core SHARED
  SOURCES ${LINELOC_CORE_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp Ceres::ceres ${OpenCV_LIBS} nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(lineloc_core PRIVATE ${OpenCV_INCLUDE_DIRS})
if(PCL_FOUND)
  target_include_directories(lineloc_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  # Only the PCL component libraries we call; ${PCL_LIBRARIES} would drag VTK and Qt into every
  # link of every executable.
  target_link_libraries(lineloc_core PRIVATE
    ${PCL_COMMON_LIBRARY} ${PCL_KDTREE_LIBRARY} ${PCL_SEARCH_LIBRARY} ${PCL_FEATURES_LIBRARY}
    ${PCL_SEGMENTATION_LIBRARY} ${PCL_FILTERS_LIBRARY} ${PCL_IO_LIBRARY} ${PCL_SURFACE_LIBRARY}
    ${PCL_SAMPLE_CONSENSUS_LIBRARY} ${PCL_OCTREE_LIBRARY})
  target_compile_definitions(lineloc_core PRIVATE LINELOC_HAVE_PCL=1)
endif()

# lineloc_bag: ROS 1 bags through rosbag_storage, its own library so that only its sources see
# ROS headers. Those need C++17 (std::allocator<void>::rebind), so the library is built as C++17
# and its public header names no ROS type.
if(LINELOC_WITH_ROSBAG)
  file(GLOB LINELOC_BAG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bag/src/*.cpp)
  add_library(lineloc_bag STATIC ${LINELOC_BAG_SOURCES})
  target_include_directories(lineloc_bag PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/bag/include>
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bag/src)
  target_link_libraries(lineloc_bag PUBLIC lineloc_core
                                    PRIVATE lineloc_rosbag_storage ${OpenCV_LIBS})
  target_include_directories(lineloc_bag PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(lineloc_bag PUBLIC LINELOC_HAVE_ROSBAG=1)
  set_target_properties(lineloc_bag PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
  lineloc_set_warnings(lineloc_bag)
endif()
