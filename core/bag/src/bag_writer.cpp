// Writing ROS 1 bags: grey images (mono8, bgr8 or PNG-compressed), odometry and stamped poses.
#include "lineloc/bag/bag.h"

#include "ros_messages.h"
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lineloc::bag {
namespace {

using core::Status;
using internal::FromNanoseconds;

geometry_msgs::Pose ToPose(const core::Rigid3d& pose) {
  geometry_msgs::Pose p;
  p.position.x = pose.translation.x();
  p.position.y = pose.translation.y();
  p.position.z = pose.translation.z();
  p.orientation.w = pose.rotation.w();
  p.orientation.x = pose.rotation.x();
  p.orientation.y = pose.rotation.y();
  p.orientation.z = pose.rotation.z();
  return p;
}

// rosbag refuses stamps before ros::TIME_MIN (1 ns).
Status CheckStamp(const std::string& topic, std::int64_t stamp_ns) {
  if (stamp_ns >= 1) return Status::Ok();
  return Status::InvalidArgument(topic + ": stamp " + std::to_string(stamp_ns) +
                                 " ns; a bag needs stamps >= 1 ns");
}

}  // namespace

struct BagWriter::Impl {
  std::string path;
  rosbag::Bag bag;
  bool open = false;

  // Writes one message; rosbag's exceptions become a Status naming the bag and topic.
  template <typename Message>
  Status Write(const std::string& topic, std::int64_t stamp_ns, const Message& message) {
    LINELOC_RETURN_IF_ERROR(CheckStamp(topic, stamp_ns));
    if (!open) return Status::Internal(path + ": write after Close()");
    try {
      bag.write(topic, FromNanoseconds(stamp_ns), message);
    } catch (const std::exception& e) {
      return Status::IoError(path + ": cannot write " + topic + " (" + e.what() + ")");
    }
    return Status::Ok();
  }
};

BagWriter::BagWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

BagWriter::~BagWriter() {
  if (impl_ && impl_->open) (void)Close();
}

Status BagWriter::Open(const std::filesystem::path& path, std::unique_ptr<BagWriter>* writer) {
  auto impl = std::make_unique<Impl>();
  impl->path = path.string();
  try {
    impl->bag.open(impl->path, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    return Status::IoError(impl->path + ": cannot create the bag (" + e.what() + ")");
  }
  impl->open = true;
  writer->reset(new BagWriter(std::move(impl)));
  return Status::Ok();
}

Status BagWriter::WriteImage(const std::string& topic, std::int64_t stamp_ns,
                             const std::string& frame_id, const core::GrayImage& image,
                             ImageEncoding encoding) {
  const cv::Mat grey(image.height, image.width, CV_8UC1,
                     const_cast<std::uint8_t*>(image.pixels.data()));
  if (encoding == ImageEncoding::kPng) {
    sensor_msgs::CompressedImage msg;
    msg.header.stamp = FromNanoseconds(stamp_ns);
    msg.header.frame_id = frame_id;
    msg.format = "mono8; png compressed";
    if (!cv::imencode(".png", grey, msg.data)) {
      return Status::Internal(topic + ": PNG encoding failed");
    }
    return impl_->Write(topic, stamp_ns, msg);
  }
  sensor_msgs::Image msg;
  msg.header.stamp = FromNanoseconds(stamp_ns);
  msg.header.frame_id = frame_id;
  msg.width = static_cast<std::uint32_t>(image.width);
  msg.height = static_cast<std::uint32_t>(image.height);
  if (encoding == ImageEncoding::kBgr8) {
    cv::Mat bgr;
    cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
    msg.encoding = "bgr8";
    msg.step = msg.width * 3;
    msg.data.assign(bgr.datastart, bgr.dataend);
  } else {
    msg.encoding = "mono8";
    msg.step = msg.width;
    msg.data = image.pixels;
  }
  return impl_->Write(topic, stamp_ns, msg);
}

Status BagWriter::WriteOdometry(const std::string& topic, std::int64_t stamp_ns,
                                const std::string& frame_id, const std::string& child_frame_id,
                                const core::Rigid3d& frame_from_child) {
  nav_msgs::Odometry msg;
  msg.header.stamp = FromNanoseconds(stamp_ns);
  msg.header.frame_id = frame_id;
  msg.child_frame_id = child_frame_id;
  msg.pose.pose = ToPose(frame_from_child);
  return impl_->Write(topic, stamp_ns, msg);
}

Status BagWriter::WritePoseStamped(const std::string& topic, std::int64_t stamp_ns,
                                   const std::string& frame_id,
                                   const core::Rigid3d& frame_from_body) {
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = FromNanoseconds(stamp_ns);
  msg.header.frame_id = frame_id;
  msg.pose = ToPose(frame_from_body);
  return impl_->Write(topic, stamp_ns, msg);
}

Status BagWriter::Close() {
  if (!impl_->open) return Status::Ok();
  impl_->open = false;
  try {
    impl_->bag.close();
  } catch (const std::exception& e) {
    return Status::IoError(impl_->path + ": cannot finish the bag (" + e.what() + ")");
  }
  return Status::Ok();
}

}  // namespace lineloc::bag
