#include "lineloc/app/dataset_bag.h"

#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"

#ifdef LINELOC_HAVE_ROSBAG
#include "lineloc/bag/bag.h"
#endif

#include <memory>
#include <system_error>

namespace lineloc::app {

#ifdef LINELOC_HAVE_ROSBAG
namespace {

core::Status WriteBagFrames(const core::Dataset& dataset, const std::filesystem::path& path,
                            const DatasetBagTopics& topics) {
  std::unique_ptr<bag::BagWriter> writer;
  LINELOC_RETURN_IF_ERROR(bag::BagWriter::Open(path, &writer));
  for (const core::DatasetFrame& frame : dataset.frames) {
    core::GrayImage image;
    LINELOC_RETURN_IF_ERROR(core::ReadGrayImage(frame.image_path, &image));
    LINELOC_RETURN_IF_ERROR(writer->WriteImage(topics.image, frame.timestamp_ns, "cam0", image));
    if (!dataset.prior) continue;
    const auto prior = dataset.prior->Interpolated(frame.time_s);
    if (!prior) continue;
    LINELOC_RETURN_IF_ERROR(
        writer->WriteOdometry(topics.prior, frame.timestamp_ns, "world", "body", *prior));
  }
  return writer->Close();
}

}  // namespace

// Written as `bag.partial` and renamed into place; a failure removes the partial file and keeps
// an old bag.
core::Status WriteDatasetBag(const std::filesystem::path& dataset_dir,
                             const std::filesystem::path& bag, const DatasetBagTopics& topics) {
  core::Dataset dataset;
  LINELOC_RETURN_IF_ERROR(core::LoadDataset(dataset_dir, &dataset));
  if (dataset.frames.empty())
    return core::Status::InvalidArgument(dataset_dir.string() + ": no frames");
  std::filesystem::path partial = bag;
  partial += ".partial";
  core::Status status = WriteBagFrames(dataset, partial, topics);
  std::error_code ec;
  if (status.ok()) {
    std::filesystem::rename(partial, bag, ec);
    if (ec)
      status = core::Status::IoError(bag.string() + ": cannot replace the file: " + ec.message());
  }
  if (!status.ok()) std::filesystem::remove(partial, ec);
  return status;
}
#else
core::Status WriteDatasetBag(const std::filesystem::path&, const std::filesystem::path& bag,
                             const DatasetBagTopics&) {
  return core::Status::Unavailable(bag.string() +
                                   ": this build has no ROS bag support (librosbag-storage-dev)");
}
#endif

}  // namespace lineloc::app
