#include "lineloc/app/frame_images.h"

#if LINELOC_HAVE_ROSBAG
#include "lineloc/bag/bag.h"
#endif

namespace lineloc::app {
namespace {

class FolderImages : public FrameImages {
 public:
  explicit FolderImages(std::vector<core::DatasetFrame> frames) : frames_(std::move(frames)) {}
  bool Has(size_t k) const override { return k < frames_.size() && !frames_[k].image_path.empty(); }
  core::Status Read(size_t k, core::GrayImage* image) const override {
    if (!Has(k)) return core::Status::NotFound("frame " + std::to_string(k) + " has no image");
    return core::ReadGrayImage(frames_[k].image_path, image);
  }
  std::string Describe(size_t k) const override {
    return k < frames_.size() ? frames_[k].image_path : "frame " + std::to_string(k);
  }

 private:
  std::vector<core::DatasetFrame> frames_;
};

#if LINELOC_HAVE_ROSBAG
class BagImages : public FrameImages {
 public:
  explicit BagImages(std::unique_ptr<bag::ImageTopic> topic) : topic_(std::move(topic)) {}
  bool Has(size_t k) const override { return k < topic_->stamps_ns().size(); }
  core::Status Read(size_t k, core::GrayImage* image) const override {
    return topic_->Read(k, image);
  }
  std::string Describe(size_t k) const override { return topic_->Describe(k); }

 private:
  std::unique_ptr<bag::ImageTopic> topic_;
};
#endif

}  // namespace

std::shared_ptr<const FrameImages> MakeFolderImages(std::vector<core::DatasetFrame> frames) {
  return std::make_shared<FolderImages>(std::move(frames));
}

#if LINELOC_HAVE_ROSBAG
core::Status OpenBagImages(const std::string& bag, const std::string& topic,
                           std::vector<core::DatasetFrame>* frames,
                           std::shared_ptr<const FrameImages>* images) {
  std::unique_ptr<bag::ImageTopic> reader;
  LINELOC_RETURN_IF_ERROR(bag::ImageTopic::Open(bag, topic, &reader));
  frames->clear();
  for (size_t k = 0; k < reader->stamps_ns().size(); ++k) {
    core::DatasetFrame frame;
    frame.index = static_cast<int>(k);
    frame.timestamp_ns = reader->stamps_ns()[k];
    frame.time_s = static_cast<double>(frame.timestamp_ns) * 1e-9;  // as LoadDataset does
    frames->push_back(frame);
  }
  *images = std::make_shared<BagImages>(std::move(reader));
  return core::Status::Ok();
}

core::Status ReadBagTrajectory(const std::string& bag, const std::string& topic,
                               core::Trajectory* trajectory) {
  return bag::ReadBagPoses(bag, topic, trajectory);
}
#else
constexpr const char* kNoBagSupport =
    "this lineloc was built without ROS bag support (install librosbag-storage-dev and the "
    "message packages, see scripts/install_deps.sh, and rebuild)";

core::Status OpenBagImages(const std::string&, const std::string&, std::vector<core::DatasetFrame>*,
                           std::shared_ptr<const FrameImages>*) {
  return core::Status::Unavailable(std::string("--bag: ") + kNoBagSupport);
}

core::Status ReadBagTrajectory(const std::string&, const std::string&, core::Trajectory*) {
  return core::Status::Unavailable(std::string("--prior-topic: ") + kNoBagSupport);
}
#endif

}  // namespace lineloc::app
