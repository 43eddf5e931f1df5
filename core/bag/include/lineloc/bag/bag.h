#pragma once

// ROS 1 bags without ROS: read and write through Debian's rosbag_storage (no roscore, no catkin).
// This header names no ROS type, so code that includes it compiles as C++20; the ROS message
// headers (which need C++17) stay inside lineloc_bag's sources.

#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/rigid3.h"
#include "lineloc/core/status.h"
#include "lineloc/core/trajectory.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace lineloc::bag {

// Message types lineloc reads and writes, by their ROS names.
inline constexpr const char* kImageType = "sensor_msgs/Image";
inline constexpr const char* kCompressedImageType = "sensor_msgs/CompressedImage";
inline constexpr const char* kOdometryType = "nav_msgs/Odometry";
inline constexpr const char* kPoseStampedType = "geometry_msgs/PoseStamped";

struct TopicInfo {
  std::string topic;
  std::string type;  // e.g. sensor_msgs/Image
  std::size_t messages = 0;
  double start_s = 0.0, end_s = 0.0;  // bag (receive) times of the first and last message
};

struct BagInfo {
  std::vector<TopicInfo> topics;  // sorted by topic name
  std::size_t messages = 0;
  double start_s = 0.0, end_s = 0.0;
};

// Topics, types, message counts and time span. A file that is not a bag: error naming it.
core::Status ReadBagInfo(const std::filesystem::path& path, BagInfo* info);

// The images of one topic (sensor_msgs/Image with encoding mono8, bgr8, rgb8 or mono16, or
// sensor_msgs/CompressedImage that OpenCV decodes), read one at a time, in grey.
// Stamps: the message's header.stamp; a zero header stamp falls back to the bag time.
// Messages are ordered by stamp; two images with one stamp are an error.
class ImageTopic {
 public:
  // A missing topic, or a topic of another type, is an error naming the bag, the topic, and
  // the image topics the bag does have.
  static core::Status Open(const std::filesystem::path& path, const std::string& topic,
                           std::unique_ptr<ImageTopic>* reader);
  ~ImageTopic();

  const std::vector<std::int64_t>& stamps_ns() const { return stamps_ns_; }
  // Image k (0-based, in stamp order), converted to grey.
  core::Status Read(std::size_t k, core::GrayImage* image) const;
  // "bag.bag:/cam0/image_raw@<stamp_ns>", for messages.
  std::string Describe(std::size_t k) const;

 private:
  struct Impl;
  explicit ImageTopic(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  std::vector<std::int64_t> stamps_ns_;
};

// Poses of a nav_msgs/Odometry (pose.pose) or geometry_msgs/PoseStamped (pose) topic as a
// trajectory target_from_source, times from header.stamp (bag time when zero). Frames: the
// header's frame_id (else "vio") and the odometry's child_frame_id (else "body").
core::Status ReadBagPoses(const std::filesystem::path& path, const std::string& topic,
                          core::Trajectory* trajectory);

// Writes a bag (replacing the file). Used by tests and by `lineloc synth --bag-out`.
//   BagWriter writer;
//   LINELOC_RETURN_IF_ERROR(BagWriter::Open("out.bag", &writer));
//   writer->WriteImage("/cam0/image_raw", stamp_ns, "cam0", image);
//   writer->WriteOdometry("/vins_estimator/odometry", stamp_ns, "world", "body", world_from_body);
//   LINELOC_RETURN_IF_ERROR(writer->Close());
class BagWriter {
 public:
  enum class ImageEncoding { kMono8, kBgr8, kPng };  // kPng: sensor_msgs/CompressedImage
  static core::Status Open(const std::filesystem::path& path, std::unique_ptr<BagWriter>* writer);
  ~BagWriter();

  core::Status WriteImage(const std::string& topic, std::int64_t stamp_ns,
                          const std::string& frame_id, const core::GrayImage& image,
                          ImageEncoding encoding = ImageEncoding::kMono8);
  core::Status WriteOdometry(const std::string& topic, std::int64_t stamp_ns,
                             const std::string& frame_id, const std::string& child_frame_id,
                             const core::Rigid3d& frame_from_child);
  core::Status WritePoseStamped(const std::string& topic, std::int64_t stamp_ns,
                                const std::string& frame_id, const core::Rigid3d& frame_from_body);
  core::Status Close();

 private:
  struct Impl;
  explicit BagWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineloc::bag
