// `lineloc detect`: 2D line segments of one image or of every frame of a dataset, written in
// undistorted pixels (`x1 y1 x2 y2` per line, the layout `lineloc track --lines` reads), with
// optional overlay PNGs of the lines drawn on the raw images.
#include "lineloc/app/command.h"
#include "lineloc/core/config.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/io.h"
#include "lineloc/core/sensor_yaml.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;

struct DetectArgs {
  std::string image, dataset, camera, config, detector, undistortion, out, overlay;
};

// The lines of one image: detection, then the files asked for. `name` is the output stem.
core::Status ProcessImage(const fs::path& image_path, const std::string& name,
                          const core::Camera* camera, core::LineDetector* detector,
                          const DetectArgs& args, core::DetectionSummary* summary,
                          std::vector<core::Segment2d>* lines) {
  core::GrayImage image;
  LINELOC_RETURN_IF_ERROR(core::ReadGrayImage(image_path, &image));
  if (camera && (image.width != camera->width || image.height != camera->height)) {
    return core::Status::InvalidArgument(
        image_path.string() + ": image is " + std::to_string(image.width) + "x" +
        std::to_string(image.height) + " but the camera expects " + std::to_string(camera->width) +
        "x" + std::to_string(camera->height));
  }
  LINELOC_RETURN_IF_ERROR(
      detector->Detect(image.View(), lines, summary).WithContext(image_path.string() + ": "));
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
    if (!status.ok()) return ReportError(status.message());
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
  if (!status.ok()) return ReportError(status.message());
  core::DetectionSummary summary;
  std::vector<core::Segment2d> lines;
  status = ProcessImage(args.image, fs::path(args.image).stem().string(), camera, detector.get(),
                        args, &summary, &lines);
  if (!status.ok()) return ReportError(status.message());
  std::printf("%s: %s (%s)\n", args.image.c_str(), summary.BriefReport().c_str(),
              core::DetectorName(options.detector));
  if (args.out.empty()) {
    for (const core::Segment2d& s : lines) {
      std::printf("%.3f %.3f %.3f %.3f\n", s.p1.x(), s.p1.y(), s.p2.x(), s.p2.y());
    }
  }
  return kExitOk;
}

int RunOnDataset(const DetectArgs& args, const core::LinelocConfig& config) {
  const core::LineDetectorOptions& options = config.detector;
  core::Dataset dataset;
  core::Status status = core::LoadDataset(args.dataset, &dataset, config.dataset);
  if (!status.ok()) return ReportError(status.message());
  if (!args.camera.empty()) {
    status = core::ReadCameraCalibration(args.camera, &dataset.calibration);
    if (!status.ok()) return ReportError(status.message());
  }
  const core::Camera* camera = &dataset.camera();
  std::unique_ptr<core::LineDetector> detector;
  status = core::LineDetector::Create(options, camera, &detector);
  if (status.ok()) status = MakeOutputFolders(args);
  if (!status.ok()) return ReportError(status.message());
  int frames = 0;
  double total_lines = 0.0, total_ms = 0.0;
  for (const core::DatasetFrame& frame : dataset.frames) {
    if (frame.image_path.empty()) {
      return ReportError(args.dataset + ": frame " + std::to_string(frame.timestamp_ns) +
                         " has no image (a simulated sequence?)");
    }
    core::DetectionSummary summary;
    std::vector<core::Segment2d> lines;
    status = ProcessImage(frame.image_path, std::to_string(frame.timestamp_ns), camera,
                          detector.get(), args, &summary, &lines);
    if (!status.ok()) return ReportError(status.message());
    ++frames;
    total_lines += static_cast<double>(lines.size());
    total_ms += summary.detect_ms + summary.postprocess_ms;
  }
  std::printf("%s: %d frames, %.1f lines per frame, %.2f ms per frame (%s)\n", args.dataset.c_str(),
              frames, frames ? total_lines / frames : 0.0, frames ? total_ms / frames : 0.0,
              core::DetectorName(options.detector));
  return kExitOk;
}

std::function<int()> SetupDetect(CLI::App* sub) {
  auto args = std::make_shared<DetectArgs>();
  auto* image = sub->add_option("--image", args->image, "one image file");
  auto* dataset = sub->add_option("--dataset", args->dataset, "a dataset folder (EuRoC ASL)");
  image->excludes(dataset);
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
  return [args] {
    if (args->image.empty() == args->dataset.empty()) {
      return ReportError("lineloc detect: give --image FILE or --dataset DIR");
    }
    core::LinelocConfig config;
    const core::Status status = LoadOptions(*args, &config);
    if (!status.ok()) return ReportError(status.message());
    return args->image.empty() ? RunOnDataset(*args, config) : RunOnImage(*args, config.detector);
  };
}

const bool kRegistered = RegisterCommand(
    {"detect", "2D line detection on an image or a dataset (FLD, EDLines, LSD)", 40, &SetupDetect});

}  // namespace
}  // namespace lineloc::app
