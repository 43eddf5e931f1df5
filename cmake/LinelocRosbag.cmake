# Debian's ROS 1 bag storage (librosbag-storage-dev + the message packages), found by hand:
# its pkg-config file requires a `pluginlib.pc` Debian does not ship, and its catkin config
# drags catkin in. Debian puts the ROS 2 pluginlib / class_loader / rcutils headers one folder
# deeper (/usr/include/<pkg>/<pkg>/...), hence the extra include directories.
# Result: LINELOC_ROSBAG_FOUND and, when found, the INTERFACE target lineloc_rosbag_storage.
set(LINELOC_ROSBAG_FOUND FALSE)
find_path(LINELOC_ROSBAG_INCLUDE_DIR rosbag/bag.h)
find_path(LINELOC_ROS_MSGS_INCLUDE_DIR sensor_msgs/Image.h)
find_path(LINELOC_NAV_MSGS_INCLUDE_DIR nav_msgs/Odometry.h)
find_path(LINELOC_GEOMETRY_MSGS_INCLUDE_DIR geometry_msgs/PoseStamped.h)
set(_lineloc_ros_dirs)
foreach(pkg pluginlib class_loader rcutils rcpputils ament_index_cpp)
  find_path(LINELOC_ROS_${pkg}_DIR ${pkg} PATH_SUFFIXES ${pkg} NO_CACHE)
  if(EXISTS "${LINELOC_ROS_${pkg}_DIR}/${pkg}")
    list(APPEND _lineloc_ros_dirs "${LINELOC_ROS_${pkg}_DIR}")
  endif()
endforeach()
set(_lineloc_ros_libs)
foreach(lib rosbag_storage roscpp_serialization rostime cpp_common console_bridge roslz4
            boost_filesystem)
  find_library(LINELOC_ROS_LIB_${lib} ${lib})
  if(LINELOC_ROS_LIB_${lib})
    list(APPEND _lineloc_ros_libs ${LINELOC_ROS_LIB_${lib}})
  else()
    set(_lineloc_ros_missing ${lib})
  endif()
endforeach()
list(LENGTH _lineloc_ros_dirs _lineloc_ros_dir_count)
if(LINELOC_ROSBAG_INCLUDE_DIR AND LINELOC_ROS_MSGS_INCLUDE_DIR AND LINELOC_NAV_MSGS_INCLUDE_DIR
   AND LINELOC_GEOMETRY_MSGS_INCLUDE_DIR AND _lineloc_ros_dir_count EQUAL 5
   AND NOT _lineloc_ros_missing)
  set(LINELOC_ROSBAG_FOUND TRUE)
  add_library(lineloc_rosbag_storage INTERFACE)
  target_include_directories(lineloc_rosbag_storage SYSTEM INTERFACE ${LINELOC_ROSBAG_INCLUDE_DIR}
                             ${_lineloc_ros_dirs})
  target_link_libraries(lineloc_rosbag_storage INTERFACE ${_lineloc_ros_libs})
  message(STATUS "ROS 1 bags: rosbag_storage found (${LINELOC_ROS_LIB_rosbag_storage})")
else()
  message(STATUS "ROS 1 bags: rosbag_storage or a message package not found "
                 "(librosbag-storage-dev, libsensor-msgs-dev, libnav-msgs-dev, "
                 "libgeometry-msgs-dev, librcpputils-dev): bag support off")
endif()
