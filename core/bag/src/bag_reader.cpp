// Reading ROS 1 bags: topic summaries, image topics (raw and compressed) and pose topics.
// rosbag_storage throws; every call into it is wrapped here and turned into a Status naming the
// bag (STYLE 11: exceptions only inside adapters around throwing libraries).
#include "lineloc/bag/bag.h"
#include "lineloc/core/limits.h"

#include "ros_messages.h"
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

namespace lineloc::bag {
namespace {

namespace fs = std::filesystem;
using core::Status;
using internal::SensorStamp;

Status OpenBag(const fs::path& path, rosbag::Bag* bag) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Status::NotFound(path.string() + ": no such bag file");
  try {
    bag->open(path.string(), rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    return Status::InvalidArgument(path.string() + ": not a readable ROS 1 bag (" + e.what() +
                                   "); expected a .bag written by rosbag 2.0");
  }
  return Status::Ok();
}

// The type of `topic`, or "" when the bag has no such topic; `same_kind` lists the bag's topics
// whose type is one of `wanted`, sorted (for the error message).
std::string TopicType(const rosbag::Bag& bag, const std::string& topic,
                      const std::vector<std::string>& wanted, std::string* same_kind) {
  rosbag::View view(bag);
  std::string type;
  std::set<std::string> topics;
  for (const rosbag::ConnectionInfo* c : view.getConnections()) {
    if (c->topic == topic) type = c->datatype;
    if (std::find(wanted.begin(), wanted.end(), c->datatype) != wanted.end()) {
      topics.insert(c->topic);
    }
  }
  for (const std::string& t : topics) *same_kind += (same_kind->empty() ? "" : ", ") + t;
  return type;
}

// A missing topic or one of another type: the error names the bag, the topic and the
// alternatives of the right type.
Status CheckTopic(const fs::path& path, const rosbag::Bag& bag, const std::string& topic,
                  const std::vector<std::string>& wanted, std::string* type) {
  std::string same_kind;
  *type = TopicType(bag, topic, wanted, &same_kind);
  std::string expected;
  for (const std::string& w : wanted) expected += (expected.empty() ? "" : " or ") + w;
  const std::string others =
      same_kind.empty() ? "the bag has no topic of that type" : "topics of that type: " + same_kind;
  if (type->empty()) {
    return Status::NotFound(path.string() + ": no topic " + topic + "; expected a " + expected +
                            " topic (" + others + ")");
  }
  if (std::find(wanted.begin(), wanted.end(), *type) == wanted.end()) {
    return Status::InvalidArgument(path.string() + ": topic " + topic + " is " + *type +
                                   "; expected " + expected + " (" + others + ")");
  }
  return Status::Ok();
}

// sensor_msgs/Image -> grey. Encodings: mono8, mono16 (top byte), bgr8, rgb8 (and bgra8/rgba8).
Status ConvertImage(const sensor_msgs::Image& msg, core::GrayImage* image) {
  const std::string& e = msg.encoding;
  const int channels = e == "mono8"                     ? 1
                       : e == "mono16"                  ? 2
                       : (e == "bgr8" || e == "rgb8")   ? 3
                       : (e == "bgra8" || e == "rgba8") ? 4
                                                        : 0;
  if (channels == 0) {
    return Status::InvalidArgument("image encoding '" + e +
                                   "'; expected mono8, mono16, bgr8, rgb8, bgra8 or rgba8");
  }
  LINELOC_RETURN_IF_ERROR(core::limits::CheckImageSize(msg.width, msg.height, "the image"));
  const std::size_t row_bytes = static_cast<std::size_t>(msg.width) * channels;
  if (msg.width == 0 || msg.height == 0 || msg.step < row_bytes ||
      msg.data.size() < static_cast<std::size_t>(msg.step) * msg.height) {
    return Status::InvalidArgument(
        "image of " + std::to_string(msg.width) + "x" + std::to_string(msg.height) + " " + e +
        " with step " + std::to_string(msg.step) + " has " + std::to_string(msg.data.size()) +
        " bytes; expected step * height");
  }
  const int type = channels == 2 ? CV_16UC1 : CV_8UC(channels);
  const cv::Mat in(static_cast<int>(msg.height), static_cast<int>(msg.width), type,
                   const_cast<std::uint8_t*>(msg.data.data()), msg.step);
  cv::Mat grey;
  if (channels == 1) {
    grey = in;
  } else if (channels == 2) {
    if (msg.is_bigendian) return Status::InvalidArgument("big-endian mono16 is not supported");
    in.convertTo(grey, CV_8U, 1.0 / 256.0);
  } else {
    const bool bgr = e[0] == 'b';
    const int code = channels == 3 ? (bgr ? cv::COLOR_BGR2GRAY : cv::COLOR_RGB2GRAY)
                                   : (bgr ? cv::COLOR_BGRA2GRAY : cv::COLOR_RGBA2GRAY);
    cv::cvtColor(in, grey, code);
  }
  image->width = grey.cols;
  image->height = grey.rows;
  image->pixels.resize(static_cast<std::size_t>(grey.cols) * grey.rows);
  for (int y = 0; y < grey.rows; ++y) {
    std::copy_n(grey.ptr<std::uint8_t>(y), grey.cols,
                image->pixels.data() + std::size_t(y) * grey.cols);
  }
  return Status::Ok();
}

Status DecodeCompressed(const sensor_msgs::CompressedImage& msg, core::GrayImage* image) {
  const cv::Mat grey = cv::imdecode(msg.data, cv::IMREAD_GRAYSCALE);
  if (grey.empty()) {
    return Status::InvalidArgument("compressed image (format '" + msg.format +
                                   "') could not be decoded; expected PNG or JPEG data");
  }
  LINELOC_RETURN_IF_ERROR(
      core::limits::CheckImageSize(grey.cols, grey.rows, "the decoded compressed image"));
  image->width = grey.cols;
  image->height = grey.rows;
  image->pixels.assign(grey.datastart, grey.dataend);
  return Status::Ok();
}

}  // namespace

Status ReadBagInfo(const fs::path& path, BagInfo* info) {
  rosbag::Bag bag;
  LINELOC_RETURN_IF_ERROR(OpenBag(path, &bag));
  *info = BagInfo();
  try {
    std::map<std::string, std::string> types;
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) types[c->topic] = c->datatype;
    for (const auto& [topic, type] : types) {
      rosbag::View view(bag, rosbag::TopicQuery(topic));
      TopicInfo t{topic, type, view.size(), view.getBeginTime().toSec(), view.getEndTime().toSec()};
      info->messages += t.messages;
      info->topics.push_back(std::move(t));
    }
    if (info->messages > 0) {
      info->start_s = all.getBeginTime().toSec();
      info->end_s = all.getEndTime().toSec();
    }
  } catch (const std::exception& e) {
    return Status::InvalidArgument(path.string() + ": cannot read the bag's index (" + e.what() +
                                   ")");
  }
  return Status::Ok();
}

struct ImageTopic::Impl {
  fs::path path;
  std::string topic;
  bool compressed = false;
  rosbag::Bag bag;
  std::vector<rosbag::MessageInstance> messages;  // refer to `bag`, which outlives them
  std::vector<std::size_t> order;                 // messages in stamp order
};

ImageTopic::ImageTopic(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ImageTopic::~ImageTopic() = default;

Status ImageTopic::Open(const fs::path& path, const std::string& topic,
                        std::unique_ptr<ImageTopic>* reader) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->topic = topic;
  LINELOC_RETURN_IF_ERROR(OpenBag(path, &impl->bag));
  std::vector<std::int64_t> stamps;
  try {
    std::string type;
    LINELOC_RETURN_IF_ERROR(
        CheckTopic(path, impl->bag, topic, {kImageType, kCompressedImageType}, &type));
    impl->compressed = type == kCompressedImageType;
    rosbag::View view(impl->bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) {
      ros::Time header_stamp;
      if (impl->compressed) {
        header_stamp = m.instantiate<sensor_msgs::CompressedImage>()->header.stamp;
      } else {
        header_stamp = m.instantiate<sensor_msgs::Image>()->header.stamp;
      }
      stamps.push_back(SensorStamp(header_stamp, m.getTime()));
      impl->messages.push_back(m);
    }
  } catch (const std::exception& e) {
    return Status::InvalidArgument(path.string() + ": topic " + topic + ": " + e.what());
  }
  if (stamps.empty()) return Status::NotFound(path.string() + ": topic " + topic + " is empty");
  impl->order.resize(stamps.size());
  std::iota(impl->order.begin(), impl->order.end(), 0);
  std::stable_sort(impl->order.begin(), impl->order.end(),
                   [&](std::size_t a, std::size_t b) { return stamps[a] < stamps[b]; });
  std::unique_ptr<ImageTopic> result(new ImageTopic(std::move(impl)));
  for (std::size_t i : result->impl_->order) {
    if (!result->stamps_ns_.empty() && stamps[i] == result->stamps_ns_.back()) {
      return Status::InvalidArgument(path.string() + ": topic " + topic + ": two images stamped " +
                                     std::to_string(stamps[i]) + " ns; expected one per stamp");
    }
    result->stamps_ns_.push_back(stamps[i]);
  }
  *reader = std::move(result);
  return Status::Ok();
}

Status ImageTopic::Read(std::size_t k, core::GrayImage* image) const {
  if (k >= impl_->order.size()) {
    return Status::OutOfRange(Describe(k) + ": past the topic's " +
                              std::to_string(impl_->order.size()) + " images");
  }
  const rosbag::MessageInstance& m = impl_->messages[impl_->order[k]];
  Status status;
  try {
    status = impl_->compressed
                 ? DecodeCompressed(*m.instantiate<sensor_msgs::CompressedImage>(), image)
                 : ConvertImage(*m.instantiate<sensor_msgs::Image>(), image);
  } catch (const std::exception& e) {
    status = Status::InvalidArgument(e.what());
  }
  return status.WithContext(Describe(k) + ": ");
}

std::string ImageTopic::Describe(std::size_t k) const {
  const std::string stamp = k < stamps_ns_.size() ? std::to_string(stamps_ns_[k]) : "?";
  return impl_->path.string() + ":" + impl_->topic + "@" + stamp;
}

Status ReadBagPoses(const fs::path& path, const std::string& topic, core::Trajectory* trajectory) {
  rosbag::Bag bag;
  LINELOC_RETURN_IF_ERROR(OpenBag(path, &bag));
  struct Stamped {
    std::int64_t stamp_ns;
    geometry_msgs::Pose pose;
  };
  std::vector<Stamped> poses;
  std::string frame_id, child_frame_id;
  try {
    std::string type;
    LINELOC_RETURN_IF_ERROR(CheckTopic(path, bag, topic, {kOdometryType, kPoseStampedType}, &type));
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) {
      if (type == kOdometryType) {
        const auto odometry = m.instantiate<nav_msgs::Odometry>();
        poses.push_back({SensorStamp(odometry->header.stamp, m.getTime()), odometry->pose.pose});
        frame_id = odometry->header.frame_id;
        child_frame_id = odometry->child_frame_id;
      } else {
        const auto stamped = m.instantiate<geometry_msgs::PoseStamped>();
        poses.push_back({SensorStamp(stamped->header.stamp, m.getTime()), stamped->pose});
        frame_id = stamped->header.frame_id;
      }
    }
  } catch (const std::exception& e) {
    return Status::InvalidArgument(path.string() + ": topic " + topic + ": " + e.what());
  }
  if (poses.empty()) return Status::NotFound(path.string() + ": topic " + topic + " is empty");
  std::stable_sort(poses.begin(), poses.end(),
                   [](const Stamped& a, const Stamped& b) { return a.stamp_ns < b.stamp_ns; });
  *trajectory = core::Trajectory();
  trajectory->target_frame = frame_id.empty() ? "vio" : frame_id;
  trajectory->source_frame = child_frame_id.empty() ? "body" : child_frame_id;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto& p = poses[i].pose;
    const Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
    const std::string where = path.string() + ": topic " + topic + " message " +
                              std::to_string(i + 1) + " (stamp " +
                              std::to_string(poses[i].stamp_ns) + " ns): ";
    if (q.norm() < 0.5 || q.norm() > 1.5) {
      return Status::InvalidArgument(where + "orientation has norm " + std::to_string(q.norm()) +
                                     "; expected a unit quaternion");
    }
    if (i > 0 && poses[i].stamp_ns == poses[i - 1].stamp_ns) {
      return Status::InvalidArgument(where + "a second pose at this stamp; expected one per stamp");
    }
    trajectory->poses.push_back(
        {static_cast<double>(poses[i].stamp_ns) * 1e-9,
         core::Rigid3d(q.normalized(), Eigen::Vector3d(p.position.x, p.position.y, p.position.z))});
  }
  return Status::Ok();
}

}  // namespace lineloc::bag
