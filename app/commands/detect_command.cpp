// `lineloc detect`: 2D line segments of one image or of every frame of a dataset, written in
// undistorted pixels (`x1 y1 x2 y2` per line, the layout `lineloc track --lines` reads), with
// optional overlay PNGs of the lines drawn on the raw images.
#include "lineloc/app/command.h"
#include "lineloc/app/frame_images.h"
#include "lineloc/core/config.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/io.h"
#include "lineloc/core/output.h"
#include "lineloc/core/sensor_yaml.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <functional>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;

struct DetectArgs {
  std::string image, dataset, camera, config, detector, undistortion, out, overlay, json;
  std::string bag, image_topic = "/cam0/image_raw";

  // The one input given (the command checks there is exactly one).
  const std::string& Input() const {
    return !image.empty() ? image : !dataset.empty() ? dataset : bag;
  }
};

// Sums over the frames of a run: printed, and written by --json (field names: docs/json.md).
struct DetectTotals {
  int frames = 0, raw_segments = 0, after_merge = 0, after_length = 0, final_segments = 0;
  double detect_ms = 0.0, postprocess_ms = 0.0;

  void Add(const core::DetectionSummary& s) {
    ++frames;
    raw_segments += s.raw_segments;
    after_merge += s.after_merge;
    after_length += s.after_length;
    final_segments += s.final_segments;
    detect_ms += s.detect_ms;
    postprocess_ms += s.postprocess_ms;
  }
  double PerFrame(double total) const { return frames ? total / frames : 0.0; }
};

core::Status WriteDetectJson(const DetectArgs& args, const core::LineDetectorOptions& options,
                             const DetectTotals& t) {
  if (args.json.empty()) return core::Status::Ok();
  const nlohmann::ordered_json json = {
      {"input", args.Input()},
      {"detector", core::DetectorName(options.detector)},
      {"undistortion", core::UndistortionModeName(options.undistortion)},
      {"frames", t.frames},
      {"lines_per_frame", t.PerFrame(t.final_segments)},
      {"ms_per_frame", t.PerFrame(t.detect_ms + t.postprocess_ms)},
      {"detect_ms_per_frame", t.PerFrame(t.detect_ms)},
      {"postprocess_ms_per_frame", t.PerFrame(t.postprocess_ms)},
      {"raw_segments", t.raw_segments},
      {"after_merge", t.after_merge},
      {"after_length", t.after_length},
      {"final_segments", t.final_segments}};
  return core::WriteFileAtomic(args.json, json.dump(2) + "\n");
}

// The lines of one image: detection, then the files asked for. `name` is the output stem,
// `source` names the image in messages.
core::Status ProcessImage(const core::GrayImage& image, const std::string& source,
                          const std::string& name, const core::Camera* camera,
                          core::LineDetector* detector, const DetectArgs& args,
                          core::DetectionSummary* summary, std::vector<core::Segment2d>* lines) {
  if (camera && (image.width != camera->width || image.height != camera->height)) {
    return core::Status::InvalidArgument(
        source + ": image is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
        " but the camera expects " + std::to_string(camera->width) + "x" +
        std::to_string(camera->height));
  }
  LINELOC_RETURN_IF_ERROR(
      detector->Detect(image.View(), lines, summary).WithContext(source + ": "));
  if (!args.out.empty()) {
    LINELOC_RETURN_IF_ERROR(core::WriteLines2d(fs::path(args.out) / (name + ".txt"), *lines));
  }
  if (!args.overlay.empty()) {
    const bool undistorted = detector->options().undistortion != core::UndistortionMode::kNone;
    LINELOC_RETURN_IF_ERROR(core::WriteLineOverlayPng(fs::path(args.overlay) / (name + ".png"),
                                                      image.View(), *lines,
                                                      undistorted ? camera : nullptr));
  }
  return core::Status::Ok();
}

core::Status MakeOutputFolders(const DetectArgs& args) {
  for (const std::string& dir : {args.out, args.overlay}) {
    if (dir.empty()) continue;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
      return core::Status::Unavailable(dir + ": cannot create the output folder");
    }
  }
  return core::Status::Ok();
}

// --config's sections detector and dataset, then --detector / --undistortion on top.
core::Status LoadOptions(const DetectArgs& args, core::LinelocConfig* config) {
  if (!args.config.empty()) LINELOC_RETURN_IF_ERROR(config->Load(args.config));
  core::LineDetectorOptions& options = config->detector;
  if (!args.detector.empty()) {
    LINELOC_RETURN_IF_ERROR(
        core::ParseDetectorKind(args.detector, &options.detector).WithContext("--detector: "));
  }
  if (!args.undistortion.empty()) {
    LINELOC_RETURN_IF_ERROR(core::ParseUndistortionMode(args.undistortion, &options.undistortion)
                                .WithContext("--undistortion: "));
  }
  std::string error;
  if (!options.IsValid(&error)) return core::Status::InvalidArgument(error);
  return core::Status::Ok();
}

int RunOnImage(const DetectArgs& args, core::LineDetectorOptions options) {
  core::CameraCalibration calibration;
  const core::Camera* camera = nullptr;
  if (!args.camera.empty()) {
    const core::Status status = core::ReadCameraCalibration(args.camera, &calibration);
    if (!status.ok()) return ReportError(status);
    if (!calibration.has_image_size) {
      return ReportError(args.camera + ": the camera file gives no image size (resolution)");
    }
    camera = &calibration.camera;
  } else if (options.undistortion != core::UndistortionMode::kNone) {
    std::fprintf(stderr, "lineloc detect: no --camera: lines stay in raw (distorted) pixels\n");
    options.undistortion = core::UndistortionMode::kNone;
  }
  std::unique_ptr<core::LineDetector> detector;
  core::Status status = core::LineDetector::Create(options, camera, &detector);
  if (status.ok()) status = MakeOutputFolders(args);
  if (!status.ok()) return ReportError(status);
  core::DetectionSummary summary;
  std::vector<core::Segment2d> lines;
  core::GrayImage image;
  status = core::ReadGrayImage(args.image, &image);
  if (status.ok()) {
    status = ProcessImage(image, args.image, fs::path(args.image).stem().string(), camera,
                          detector.get(), args, &summary, &lines);
  }
  if (!status.ok()) return ReportError(status);
  std::printf("%s: %s (%s)\n", args.image.c_str(), summary.BriefReport().c_str(),
              core::DetectorName(options.detector));
  DetectTotals totals;
  totals.Add(summary);
  status = WriteDetectJson(args, options, totals);
  if (!status.ok()) return ReportError(status);
  if (args.out.empty()) {
    for (const core::Segment2d& s : lines) {
      std::printf("%.3f %.3f %.3f %.3f\n", s.p1.x(), s.p1.y(), s.p2.x(), s.p2.y());
    }
  }
  return kExitOk;
}

// The frames of --dataset (its image files) or of --bag (its --image-topic).
core::Status LoadFrames(const DetectArgs& args, const core::DatasetLoadOptions& dataset_options,
                        core::Dataset* dataset, std::shared_ptr<const FrameImages>* images) {
  if (!args.dataset.empty()) {
    LINELOC_RETURN_IF_ERROR(core::LoadDataset(args.dataset, dataset, dataset_options));
    *images = MakeFolderImages(dataset->frames);
  } else if (args.camera.empty()) {
    return core::Status::InvalidArgument("--bag " + args.bag +
                                         ": give the camera with --camera FILE (sensor.yaml)");
  } else {
    LINELOC_RETURN_IF_ERROR(OpenBagImages(args.bag, args.image_topic, &dataset->frames, images));
  }
  if (!args.camera.empty()) {
    LINELOC_RETURN_IF_ERROR(core::ReadCameraCalibration(args.camera, &dataset->calibration));
  }
  return core::Status::Ok();
}

// Written into every --out / --overlay folder of a dataset run: such a folder is this command's
// output and a later run may replace it whole; any other non-empty folder is refused.
constexpr const char* kDetectMarker = "detect_output.json";

core::Status WriteDetectMarker(const fs::path& dir, const DetectArgs& args) {
  const nlohmann::ordered_json json = {{"written_by", "lineloc detect"}, {"input", args.Input()}};
  return core::WriteFileAtomic(dir / kDetectMarker, json.dump(2) + "\n");
}

// Runs `write` with --out and --overlay pointing at folders built beside them (ReplaceFolder):
// they are renamed into place only when every frame is written, so a kill, a full disk or a bad
// frame leaves the old folders whole, never a mix of two runs.
core::Status WithStagedFolders(const DetectArgs& args,
                               const std::function<core::Status(const DetectArgs&)>& write) {
  const auto stage_overlay = [&](DetectArgs staged) -> core::Status {
    if (args.overlay.empty()) return write(staged);
    if (args.overlay == args.out) {  // one folder for both: already staged
      staged.overlay = staged.out;
      return write(staged);
    }
    return core::ReplaceFolder(args.overlay, kDetectMarker, [&](const fs::path& tmp) {
      staged.overlay = tmp.string();
      LINELOC_RETURN_IF_ERROR(WriteDetectMarker(tmp, args));
      return write(staged);
    });
  };
  if (args.out.empty()) return stage_overlay(args);
  return core::ReplaceFolder(args.out, kDetectMarker, [&](const fs::path& tmp) {
    DetectArgs staged = args;
    staged.out = tmp.string();
    LINELOC_RETURN_IF_ERROR(WriteDetectMarker(tmp, args));
    return stage_overlay(staged);
  });
}

core::Status DetectFrames(const core::Dataset& dataset, const FrameImages& images,
                          core::LineDetector* detector, const DetectArgs& args,
                          DetectTotals* totals) {
  const std::string& input = args.Input();
  for (size_t k = 0; k < dataset.frames.size(); ++k) {
    const core::DatasetFrame& frame = dataset.frames[k];
    if (!images.Has(k)) {
      return core::Status::InvalidArgument(input + ": frame " + std::to_string(frame.timestamp_ns) +
                                           " has no image (a simulated sequence?)");
    }
    core::DetectionSummary summary;
    std::vector<core::Segment2d> lines;
    core::GrayImage image;
    LINELOC_RETURN_IF_ERROR(images.Read(k, &image));
    LINELOC_RETURN_IF_ERROR(ProcessImage(image, images.Describe(k),
                                         std::to_string(frame.timestamp_ns), &dataset.camera(),
                                         detector, args, &summary, &lines));
    totals->Add(summary);
  }
  return core::Status::Ok();
}

int RunOnDataset(const DetectArgs& args, const core::LinelocConfig& config) {
  const core::LineDetectorOptions& options = config.detector;
  core::Dataset dataset;
  std::shared_ptr<const FrameImages> images;
  core::Status status = LoadFrames(args, config.dataset, &dataset, &images);
  if (!status.ok()) return ReportError(status);
  std::unique_ptr<core::LineDetector> detector;
  status = core::LineDetector::Create(options, &dataset.camera(), &detector);
  if (!status.ok()) return ReportError(status);
  DetectTotals totals;
  status = WithStagedFolders(args, [&](const DetectArgs& staged) {
    return DetectFrames(dataset, *images, detector.get(), staged, &totals);
  });
  if (!status.ok()) return ReportError(status);
  std::printf("%s: %d frames, %.1f lines per frame, %.2f ms per frame (%s)\n", args.Input().c_str(),
              totals.frames, totals.PerFrame(totals.final_segments),
              totals.PerFrame(totals.detect_ms + totals.postprocess_ms),
              core::DetectorName(options.detector));
  status = WriteDetectJson(args, options, totals);
  if (!status.ok()) return ReportError(status);
  return kExitOk;
}

std::function<int()> SetupDetect(CLI::App* sub) {
  auto args = std::make_shared<DetectArgs>();
  auto* image = sub->add_option("--image", args->image, "one image file");
  auto* dataset = sub->add_option("--dataset", args->dataset, "a dataset folder (EuRoC ASL)");
  auto* bag = sub->add_option("--bag", args->bag, "a ROS 1 bag (its --image-topic; give --camera)");
  sub->add_option("--image-topic", args->image_topic, "image topic of --bag")
      ->capture_default_str();
  image->excludes(dataset);
  image->excludes(bag);
  dataset->excludes(bag);
  sub->add_option("--detector", args->detector,
                  core::AllowedNames(core::kDetectorKindNames) + " (default: detector.detector)");
  sub->add_option("--camera", args->camera,
                  "camera file (Kalibr or paper sensor.yaml) to undistort with; a dataset's own "
                  "camera is used otherwise");
  sub->add_option(
      "--undistortion", args->undistortion,
      core::AllowedNames(core::kUndistortionModeNames) + " (default: detector.undistortion)");
  sub->add_option("--config", args->config, "lineloc config file (sections `detector`, `dataset`)");
  sub->add_option("--out", args->out,
                  "folder for the lines: <timestamp_ns>.txt per frame, <stem>.txt for an image");
  sub->add_option("--overlay", args->overlay, "folder for PNGs with the lines on the raw images");
  sub->add_option("--json", args->json, "write the run's summary as JSON here (docs/json.md)");
  return [args] {
    const int inputs = !args->image.empty() + !args->dataset.empty() + !args->bag.empty();
    if (inputs != 1) {
      return ReportError("lineloc detect: give --image FILE, --dataset DIR or --bag FILE.bag");
    }
    core::LinelocConfig config;
    const core::Status status = LoadOptions(*args, &config);
    if (!status.ok()) return ReportError(status);
    return args->image.empty() ? RunOnDataset(*args, config) : RunOnImage(*args, config.detector);
  };
}

const bool kRegistered = RegisterCommand(
    {"detect", "2D line detection on an image or a dataset (FLD, EDLines, LSD)", 40, &SetupDetect});

}  // namespace
}  // namespace lineloc::app
