#pragma once

// The ROS 1 headers lineloc_bag uses, in one place. They need C++17 (std::allocator<void>::rebind
// is gone in C++20), so only lineloc_bag's own sources, built as C++17, include this file.
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <cstdint>

namespace lineloc::bag::internal {

inline std::int64_t ToNanoseconds(const ros::Time& t) {
  return static_cast<std::int64_t>(t.toNSec());
}
inline ros::Time FromNanoseconds(std::int64_t ns) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(ns));
  return t;
}
// The sensor time of a message: its header stamp, else (zero stamp) the time the bag recorded.
inline std::int64_t SensorStamp(const ros::Time& header_stamp, const ros::Time& bag_time) {
  return header_stamp.isZero() ? ToNanoseconds(bag_time) : ToNanoseconds(header_stamp);
}

}  // namespace lineloc::bag::internal
