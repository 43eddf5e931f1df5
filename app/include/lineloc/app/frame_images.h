#pragma once

#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/status.h"

#include <memory>
#include <string>
#include <vector>

namespace lineloc::app {

// Where the images of a sequence's frames come from: the files a dataset folder names, or a
// topic of a ROS 1 bag. Frame k is TrackInputs::frames[k].
class FrameImages {
 public:
  virtual ~FrameImages() = default;
  // False when frame k has no image (a simulated sequence).
  virtual bool Has(size_t k) const = 0;
  // Frame k in grey; bad files or messages name themselves.
  virtual core::Status Read(size_t k, core::GrayImage* image) const = 0;
  // The image's name for messages: its file, or "bag:topic@stamp".
  virtual std::string Describe(size_t k) const = 0;
};

// The images named by the frames' image_path.
std::shared_ptr<const FrameImages> MakeFolderImages(std::vector<core::DatasetFrame> frames);

// Frames and images of a ROS 1 bag's image topic (sensor_msgs/Image or CompressedImage): one
// frame per message, stamped with its header stamp. Unavailable when lineloc was built without
// bag support (LINELOC_WITH_ROSBAG).
core::Status OpenBagImages(const std::string& bag, const std::string& topic,
                           std::vector<core::DatasetFrame>* frames,
                           std::shared_ptr<const FrameImages>* images);

// Poses of a bag's nav_msgs/Odometry or geometry_msgs/PoseStamped topic (same availability).
core::Status ReadBagTrajectory(const std::string& bag, const std::string& topic,
                               core::Trajectory* trajectory);

}  // namespace lineloc::app
