#pragma once

// A dataset folder (EuRoC layout, e.g. `lineloc synth`'s output) as a ROS 1 bag: what
// `lineloc synth --bag-out` writes, so the sequence can be replayed by ROS tools or read back
// with `--bag`. Needs the bag library (LINELOC_HAVE_ROSBAG); without it the call says so.

#include "lineloc/core/status.h"

#include <filesystem>
#include <string>

namespace lineloc::app {

struct DatasetBagTopics {
  std::string image = "/cam0/image_raw";           // sensor_msgs/Image, mono8
  std::string prior = "/vins_estimator/odometry";  // nav_msgs/Odometry, the folder's prior.tum
};

// Writes every frame's raw image (stamp = its timestamp_ns, frame id "cam0") and, when the
// folder has a VIO prior, that prior interpolated at each frame stamp (frame "world", child
// "body"). The bag is written beside `bag` and renamed into place when complete.
core::Status WriteDatasetBag(const std::filesystem::path& dataset_dir,
                             const std::filesystem::path& bag, const DatasetBagTopics& topics = {});

}  // namespace lineloc::app
