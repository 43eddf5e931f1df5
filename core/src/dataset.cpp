#include "lineloc/core/dataset.h"

#include "lineloc/core/io.h"
#include "lineloc/core/options.h"

#include "text_parse.h"

namespace lineloc::core {

void DatasetLoadOptions::VisitFields(FieldVisitor* v) {
  v->Field("check_images_exist", &check_images_exist,
           "every image named in cam0/data.csv must exist when the dataset is opened (track and "
           "gui read images only with --detect)");
  v->Field("allow_paths_outside", &allow_paths_outside,
           "file names in data.csv / frames.csv may be absolute or leave the dataset folder (..)");
}

namespace {

namespace fs = std::filesystem;

std::optional<fs::path> FindMav0(const fs::path& path) {
  std::error_code ec;
  if (fs::exists(path / "mav0" / "cam0" / "data.csv", ec)) return path / "mav0";
  if (fs::exists(path / "cam0" / "data.csv", ec)) return path;
  return std::nullopt;
}

// True when `name` (relative, no `..` leaving it) stays inside the folder it is resolved against.
bool StaysInside(const fs::path& name) {
  if (name.empty() || name.is_absolute() || name.has_root_name()) return false;
  int depth = 0;
  for (const fs::path& part : name.lexically_normal()) {
    if (part == "..")
      --depth;
    else if (part != ".")
      ++depth;
    if (depth < 0) return false;
  }
  return depth > 0;
}

// `timestamp_ns,file` rows; files are resolved against `dir` and must stay inside it unless
// `options.allow_paths_outside`.
Status ReadFrameList(const fs::path& csv, const fs::path& dir, bool check_exist, bool lines,
                     const DatasetLoadOptions& options, std::vector<DatasetFrame>* frames) {
  internal::LineReader reader(csv);
  LINELOC_RETURN_IF_ERROR(reader.Open());
  frames->clear();
  std::string line;
  while (reader.Next(&line)) {
    std::vector<std::string_view> fields;
    size_t empty = 0;
    long long stamp = 0;
    if (!internal::SplitCsvFields(line, &fields, &empty)) {
      return reader.Error("field " + std::to_string(empty) +
                          " is empty; expected `timestamp_ns,filename`");
    }
    if (fields.size() != 2 || !internal::ParseInt64(fields[0], &stamp)) {
      return reader.Error("expected `timestamp_ns,filename`, got " + std::to_string(fields.size()) +
                          " fields");
    }
    if (!frames->empty() && stamp <= frames->back().timestamp_ns) {
      return reader.Error(
          "timestamp " + std::to_string(stamp) +
          " is not after the previous one; expected strictly increasing timestamps");
    }
    DatasetFrame frame;
    frame.index = static_cast<int>(frames->size());
    frame.timestamp_ns = stamp;
    frame.time_s = static_cast<double>(stamp) * 1e-9;
    const fs::path name = std::string(fields[1]);
    if (!options.allow_paths_outside && !StaysInside(name)) {
      return reader.Error("names " + name.string() + ", which is outside " + dir.string() +
                          "; expected a file name inside the dataset (or set "
                          "dataset.allow_paths_outside: true)");
    }
    const fs::path file = dir / name;
    std::error_code ec;
    if (check_exist && !fs::exists(file, ec)) {
      return reader.Error("names " + file.string() + ", which does not exist");
    }
    (lines ? frame.lines_path : frame.image_path) = file.string();
    frames->push_back(std::move(frame));
  }
  LINELOC_RETURN_IF_ERROR(reader.EndStatus());
  if (frames->empty())
    return Status::ParseError(csv, 0, "no frames; expected `timestamp_ns,filename` rows");
  return Status::Ok();
}

Status LoadEuroc(const fs::path& mav0, Dataset* dataset, const DatasetLoadOptions& options) {
  dataset->kind = Dataset::Kind::kEuroc;
  LINELOC_RETURN_IF_ERROR(ReadKalibrCamera(mav0 / "cam0" / "sensor.yaml", &dataset->calibration));
  LINELOC_RETURN_IF_ERROR(ReadFrameList(mav0 / "cam0" / "data.csv", mav0 / "cam0" / "data",
                                        options.check_images_exist, false, options,
                                        &dataset->frames));
  const fs::path gt = mav0 / "state_groundtruth_estimate0" / "data.csv";
  std::error_code ec;
  if (fs::exists(gt, ec)) {
    Trajectory trajectory;
    LINELOC_RETURN_IF_ERROR(ReadEurocGroundTruth(gt, &trajectory));
    dataset->groundtruth = std::move(trajectory);
  }
  return Status::Ok();
}

// A VIO prior beside the EuRoC folder (`lineloc synth` writes DIR/prior.tum, body in map).
Status LoadPriorBeside(const fs::path& root, Dataset* dataset) {
  std::error_code ec;
  if (!fs::exists(root / "prior.tum", ec)) return Status::Ok();
  Trajectory trajectory;
  LINELOC_RETURN_IF_ERROR(ReadTumTrajectory(root / "prior.tum", &trajectory));
  dataset->prior = std::move(trajectory);
  return Status::Ok();
}

Status LoadSimulated(const fs::path& dir, Dataset* dataset, const DatasetLoadOptions& options) {
  dataset->kind = Dataset::Kind::kSimulated;
  LINELOC_RETURN_IF_ERROR(ReadCameraCalibration(dir / "camera.yaml", &dataset->calibration));
  LINELOC_RETURN_IF_ERROR(
      ReadFrameList(dir / "frames.csv", dir / "lines", true, true, options, &dataset->frames));
  for (const char* name : {"groundtruth.tum", "prior.tum"}) {
    std::error_code ec;
    if (!fs::exists(dir / name, ec)) continue;
    Trajectory trajectory;
    LINELOC_RETURN_IF_ERROR(ReadTumTrajectory(dir / name, &trajectory));
    (std::string(name) == "prior.tum" ? dataset->prior : dataset->groundtruth) =
        std::move(trajectory);
  }
  return Status::Ok();
}

}  // namespace

bool IsDatasetFolder(const fs::path& path) {
  std::error_code ec;
  return FindMav0(path).has_value() || fs::exists(path / "frames.csv", ec);
}

Status LoadDataset(const fs::path& path, Dataset* dataset, const DatasetLoadOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) {
    return Status::NotFound(path.string() + ": not a directory; expected a dataset folder");
  }
  *dataset = Dataset();
  dataset->root = path;
  if (const auto mav0 = FindMav0(path)) {
    LINELOC_RETURN_IF_ERROR(LoadEuroc(*mav0, dataset, options));
    return LoadPriorBeside(path, dataset);
  }
  if (fs::exists(path / "frames.csv", ec)) return LoadSimulated(path, dataset, options);
  return Status::NotFound(path.string() +
                          ": not a dataset; expected mav0/cam0/data.csv (EuRoC) or frames.csv "
                          "(lineloc simulate)");
}

}  // namespace lineloc::core
