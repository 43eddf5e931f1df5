#include "lineloc/app/track_inputs.h"

#include "lineloc/core/config.h"
#include "lineloc/core/io.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/projection.h"
#include "lineloc/core/sensor_yaml.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lineloc::app {
namespace {

namespace fs = std::filesystem;
using core::Status;

// The prior may lag or lead a frame by up to this much at the sequence ends (VIO at camera rate).
constexpr double kPriorTimeToleranceS = 0.02;
constexpr double kPriorMaxGapS = 0.5;

Status LoadConfig(const TrackArgs& args, TrackInputs* inputs) {
  core::LinelocConfig config;
  if (!args.config.empty()) LINELOC_RETURN_IF_ERROR(config.Load(args.config));
  inputs->options = config.tracker;
  inputs->detector_options = config.detector;
  inputs->registration_options = config.registration;
  inputs->pnp_options = config.pnp;
  inputs->dataset_options = config.dataset;
  inputs->register_first = args.register_first;
  if (!args.detector.empty()) {
    LINELOC_RETURN_IF_ERROR(
        core::ParseDetectorKind(args.detector, &inputs->detector_options.detector)
            .WithContext("--detector: "));
  }
  inputs->options.record_candidates = false;  // nobody reads them headless
  if (!args.solver.empty()) {
    if (!core::ParseSolverMode(args.solver, &inputs->options.solver)) {
      return Status::InvalidArgument("--solver '" + args.solver + "': expected one of " +
                                     core::AllowedNames(core::kSolverModeNames, ", "));
    }
  }
  return Status::Ok();
}

// --detect: every frame's image must exist (lines come from the detector).
Status CheckImages(const TrackArgs& args, TrackInputs* inputs) {
  if (!args.lines_dir.empty()) {
    return Status::InvalidArgument("give either --lines DIR or --detect, not both");
  }
  for (size_t k = 0; k < inputs->frames.size(); ++k) {
    const core::DatasetFrame& frame = inputs->frames[k];
    std::error_code ec;
    const bool exists = inputs->images->Has(k) &&
                        (frame.image_path.empty() || fs::is_regular_file(frame.image_path, ec));
    if (!exists) {
      return Status::NotFound("frame " + std::to_string(frame.index) + " (timestamp " +
                              std::to_string(frame.timestamp_ns) + "): image " +
                              (inputs->images->Has(k)
                                   ? inputs->images->Describe(k)
                                   : std::string("(none: the dataset has no images)")) +
                              " does not exist; --detect needs one image per frame");
    }
  }
  inputs->detect = true;
  return Status::Ok();
}

// The frames and their images: a dataset folder's, or (--bag) an image topic's, the calibration
// then from --camera or the dataset (whose ground truth is kept).
Status LoadSequence(const TrackArgs& args, TrackInputs* inputs) {
  if (args.dataset.empty() && args.bag.empty()) {
    return Status::InvalidArgument("give --dataset DIR or --bag FILE.bag (with --camera FILE)");
  }
  if (!args.dataset.empty()) {
    // Tracking on lines files reads no images: dataset.check_images_exist applies to --detect.
    core::DatasetLoadOptions load_options = inputs->dataset_options;
    load_options.check_images_exist &= args.detect || !args.detector.empty();
    LINELOC_RETURN_IF_ERROR(core::LoadDataset(args.dataset, &inputs->dataset, load_options));
  }
  if (!args.camera.empty()) {
    LINELOC_RETURN_IF_ERROR(core::ReadCameraCalibration(args.camera, &inputs->dataset.calibration));
  }
  if (args.bag.empty()) {
    inputs->frames = std::move(inputs->dataset.frames);
    inputs->dataset.frames.clear();
    return Status::Ok();
  }
  if (args.dataset.empty() && args.camera.empty()) {
    return Status::InvalidArgument(
        "--bag " + args.bag +
        ": a bag carries no usable calibration; give --camera FILE "
        "(Kalibr or paper sensor.yaml), or --dataset DIR for the camera and ground truth");
  }
  LINELOC_RETURN_IF_ERROR(
      OpenBagImages(args.bag, args.image_topic, &inputs->frames, &inputs->images));
  inputs->dataset.kind = core::Dataset::Kind::kEuroc;  // a bag carries no 2D lines
  if (inputs->dataset.root.empty()) inputs->dataset.root = fs::path(args.bag).parent_path();
  return Status::Ok();
}

Status LoadFrames(const TrackArgs& args, TrackInputs* inputs) {
  LINELOC_RETURN_IF_ERROR(LoadSequence(args, inputs));
  if (args.max_frames > 0 && static_cast<int>(inputs->frames.size()) > args.max_frames) {
    inputs->frames.resize(args.max_frames);
    inputs->frames.shrink_to_fit();
  }
  if (!inputs->images) inputs->images = MakeFolderImages(inputs->frames);
  const bool simulated = inputs->dataset.kind == core::Dataset::Kind::kSimulated;
  if (args.detect || !args.detector.empty()) return CheckImages(args, inputs);
  if (args.lines_dir.empty() && !simulated) {
    return Status::InvalidArgument(
        (args.bag.empty() ? args.dataset + ": an EuRoC folder" : args.bag + ": a bag") +
        " carries no 2D lines; give --lines DIR with "
        "<timestamp_ns>.txt per frame, or --detect");
  }
  inputs->lines_dir = args.lines_dir;
  for (size_t k = 0; k < inputs->frames.size(); ++k) {
    const core::DatasetFrame& frame = inputs->frames[k];
    const fs::path file = LinesFile(*inputs, k);
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      return Status::NotFound("frame " + std::to_string(frame.index) + " (timestamp " +
                              std::to_string(frame.timestamp_ns) + "): lines file " +
                              file.string() + " does not exist; expected one file per frame");
    }
  }
  return Status::Ok();
}

// --prior-topic: the prior from a bag (--prior-bag, else --bag).
Status LoadBagPrior(const TrackArgs& args, TrackInputs* inputs) {
  if (!args.prior.empty()) {
    return Status::InvalidArgument("give either --prior FILE or --prior-topic TOPIC, not both");
  }
  const std::string& bag = args.prior_bag.empty() ? args.bag : args.prior_bag;
  if (bag.empty()) {
    return Status::InvalidArgument("--prior-topic " + args.prior_topic +
                                   ": give the bag with --prior-bag FILE (or --bag FILE)");
  }
  core::Trajectory prior;
  LINELOC_RETURN_IF_ERROR(ReadBagTrajectory(bag, args.prior_topic, &prior));
  inputs->prior = std::move(prior);
  inputs->prior_source = bag + ":" + args.prior_topic;
  return Status::Ok();
}

Status LoadPrior(const TrackArgs& args, TrackInputs* inputs) {
  if (!args.prior_bag.empty() && args.prior_topic.empty()) {
    return Status::InvalidArgument("--prior-bag " + args.prior_bag +
                                   ": give the pose topic with --prior-topic TOPIC");
  }
  if (args.prior == "none") return Status::Ok();  // constant velocity, even on a simulated folder
  if (!args.prior_topic.empty()) {
    LINELOC_RETURN_IF_ERROR(LoadBagPrior(args, inputs));
  } else if (!args.prior.empty()) {
    core::Trajectory prior;
    LINELOC_RETURN_IF_ERROR(core::ReadTrajectory(args.prior, &prior));
    inputs->prior = std::move(prior);
    inputs->prior_source = args.prior;
  } else if (inputs->dataset.prior) {
    inputs->prior = std::move(inputs->dataset.prior);  // held once
    inputs->dataset.prior.reset();
    inputs->prior_source = (inputs->dataset.root / "prior.tum").string();
  }
  if (!inputs->prior) return Status::Ok();
  if (inputs->prior->empty()) return Status::InvalidArgument(inputs->prior_source + ": no poses");
  for (const core::DatasetFrame& frame : inputs->frames) {
    const double t = std::clamp(frame.time_s, inputs->prior->StartTime(), inputs->prior->EndTime());
    const bool near = std::abs(t - frame.time_s) <= kPriorTimeToleranceS;
    if (!near || !inputs->prior->Interpolated(t, kPriorMaxGapS)) {
      char text[320];
      std::snprintf(text, sizeof(text),
                    "%s: the prior covers %.3f .. %.3f s but frame %d is at %.3f s; expected a "
                    "prior covering every frame (or use --max-frames)",
                    inputs->prior_source.c_str(), inputs->prior->StartTime(),
                    inputs->prior->EndTime(), frame.index, frame.time_s);
      return Status::OutOfRange(text);
    }
  }
  return Status::Ok();
}

Status LoadGroundTruth(const TrackArgs& args, TrackInputs* inputs) {
  if (!inputs->dataset.groundtruth) return Status::Ok();
  // The ground truth is held once, in the map frame (dataset.groundtruth is released).
  if (inputs->dataset.kind == core::Dataset::Kind::kSimulated) {
    inputs->groundtruth_in_map = std::move(inputs->dataset.groundtruth);
    inputs->dataset.groundtruth.reset();
    return Status::Ok();
  }
  core::Rigid3d map_from_gt_world;
  if (!args.bias.empty()) {
    core::CameraCalibration unused;
    core::PaperSettings settings;
    LINELOC_RETURN_IF_ERROR(core::ReadPaperSensorYaml(args.bias, &unused, &settings));
    map_from_gt_world = settings.map_from_gt_world;
  }
  inputs->groundtruth_in_map =
      inputs->dataset.groundtruth->Transformed(map_from_gt_world, core::Rigid3d(), "map", "body");
  inputs->dataset.groundtruth.reset();
  return Status::Ok();
}

Status LoadInitialPose(const TrackArgs& args, TrackInputs* inputs) {
  const double t0 = inputs->frames.front().time_s;
  const std::string& init = args.init;
  if (init == "gt") {
    if (!inputs->groundtruth_in_map) {
      return Status::InvalidArgument(
          "--init gt: " + (args.dataset.empty() ? std::string("no --dataset") : args.dataset) +
          " has no ground truth; give --init tum:FILE or pnp:FILE");
    }
    const auto pose = core::GroundTruthAt(*inputs->groundtruth_in_map, t0);
    if (!pose)
      return Status::OutOfRange("--init gt: the ground truth has no pose at the first frame");
    inputs->initial_map_from_body = *pose;
    inputs->init_description = "ground truth at the first frame";
    return Status::Ok();
  }
  if (init.rfind("tum:", 0) == 0) {
    core::Trajectory trajectory;
    LINELOC_RETURN_IF_ERROR(core::ReadTrajectory(init.substr(4), &trajectory));
    const auto pose = core::GroundTruthAt(trajectory, t0);
    if (!pose) {
      return Status::OutOfRange(init.substr(4) + ": no pose within 50 ms of the first frame (" +
                                std::to_string(t0) + " s); expected body in map");
    }
    inputs->initial_map_from_body = *pose;
    inputs->init_description = init.substr(4);
    return Status::Ok();
  }
  if (init.rfind("pnp:", 0) == 0) {
    core::PointPairSet pairs;
    LINELOC_RETURN_IF_ERROR(core::ReadPointPairs(init.substr(4), &pairs));
    const core::PnpOptions& pnp_options = inputs->pnp_options;
    LINELOC_RETURN_IF_ERROR(
        core::CheckPairsAgainstMap(pairs, inputs->map, init.substr(4), pnp_options));
    core::Rigid3d cam_from_map;
    core::PnpSummary summary;
    LINELOC_RETURN_IF_ERROR(
        core::SolvePnp(pairs, inputs->dataset.camera(), pnp_options, &cam_from_map, &summary)
            .WithContext(init.substr(4) + ": "));
    inputs->initial_map_from_body =
        core::MapFromBody(cam_from_map, inputs->dataset.body_from_cam());
    inputs->init_description = "PnP on " + init.substr(4) + " (" + summary.BriefReport() + ")";
    return Status::Ok();
  }
  return Status::InvalidArgument("--init '" + init + "': expected gt, pnp:FILE or tum:FILE");
}

}  // namespace

Status LoadTrackInputs(const TrackArgs& args, TrackInputs* inputs) {
  LINELOC_RETURN_IF_ERROR(LoadConfig(args, inputs));
  LINELOC_RETURN_IF_ERROR(core::ReadLineMap(args.map, &inputs->map));
  inputs->map_path = args.map;
  if (inputs->map.empty()) {
    return Status::InvalidArgument(args.map +
                                   ": the line map has no segments; expected "
                                   "`x1 y1 z1 x2 y2 z2` lines");
  }
  LINELOC_RETURN_IF_ERROR(LoadFrames(args, inputs));
  std::string error;
  if (!inputs->dataset.camera().IsValid(&error)) {
    return Status::InvalidArgument(args.dataset + ": camera: " + error);
  }
  LINELOC_RETURN_IF_ERROR(LoadPrior(args, inputs));
  LINELOC_RETURN_IF_ERROR(LoadGroundTruth(args, inputs));
  return LoadInitialPose(args, inputs);
}

}  // namespace lineloc::app

namespace lineloc::app {

core::Status MakeFrameDetector(const TrackInputs& inputs,
                               std::unique_ptr<core::LineDetector>* detector) {
  detector->reset();
  if (!inputs.detect) return core::Status::Ok();
  return core::LineDetector::Create(inputs.detector_options, &inputs.dataset.camera(), detector);
}

fs::path LinesFile(const TrackInputs& inputs, size_t k) {
  const core::DatasetFrame& frame = inputs.frames[k];
  if (inputs.lines_dir.empty()) return frame.lines_path;
  return inputs.lines_dir / (std::to_string(frame.timestamp_ns) + ".txt");
}

core::Status LoadFrameInput(const TrackInputs& inputs, size_t k, core::LineDetector* detector,
                            core::FrameInput* input) {
  if (k >= inputs.frames.size()) {
    return core::Status::OutOfRange("frame " + std::to_string(k) + " is past the sequence's " +
                                    std::to_string(inputs.frames.size()) + " frames");
  }
  const core::DatasetFrame& frame = inputs.frames[k];
  *input = core::FrameInput();
  input->time_s = frame.time_s;
  if (inputs.detect) {
    if (!detector || !inputs.images) {
      return core::Status::Internal("LoadFrameInput: --detect without a detector or images");
    }
    core::GrayImage image;
    LINELOC_RETURN_IF_ERROR(inputs.images->Read(k, &image));
    LINELOC_RETURN_IF_ERROR(detector->Detect(image.View(), &input->lines)
                                .WithContext(inputs.images->Describe(k) + ": "));
  } else {
    LINELOC_RETURN_IF_ERROR(core::ReadLines2d(LinesFile(inputs, k), &input->lines));
  }
  if (inputs.prior) {
    input->prior_map_from_body = inputs.prior->Interpolated(
        std::clamp(frame.time_s, inputs.prior->StartTime(), inputs.prior->EndTime()), 0.5);
  }
  return core::Status::Ok();
}

core::Status RegisterBodyPose(const TrackInputs& inputs, const core::FrameInput& frame,
                              core::Rigid3d* map_from_body, std::string* report) {
  const core::Rigid3d& body_from_cam = inputs.dataset.body_from_cam();
  core::Rigid3d cam_from_map = core::CamFromMap(*map_from_body, body_from_cam);
  core::RegistrationSummary summary;
  LINELOC_RETURN_IF_ERROR(core::RegisterFrame(inputs.map, inputs.dataset.camera(), frame.lines,
                                              inputs.registration_options, &cam_from_map,
                                              &summary));
  *map_from_body = core::MapFromBody(cam_from_map, body_from_cam);
  if (report) *report = summary.BriefReport();
  return core::Status::Ok();
}

void AddTrackInputOptions(CLI::App* sub, TrackArgs* args, bool required) {
  sub->add_option("--dataset", args->dataset,
                  "EuRoC folder (then --lines) or a `lineloc simulate` folder");
  auto* map = sub->add_option("--map", args->map, "line map (line_3d.txt)");
  if (required) map->required();  // and --dataset or --bag, checked when loading
  sub->add_option("--bag", args->bag,
                  "ROS 1 bag: the frames are --image-topic's images (mono8, bgr8, rgb8, mono16 or "
                  "compressed), stamped by their header; give --camera (or --dataset)");
  sub->add_option("--image-topic", args->image_topic, "image topic of --bag")
      ->capture_default_str();
  sub->add_option("--prior-bag", args->prior_bag, "bag of --prior-topic (default: --bag)");
  sub->add_option("--prior-topic", args->prior_topic,
                  "VIO prior from a bag topic: nav_msgs/Odometry or geometry_msgs/PoseStamped "
                  "(e.g. /vins_estimator/odometry), interpolated at the frame stamps");
  sub->add_option("--camera", args->camera,
                  "camera file (Kalibr or paper sensor.yaml); overrides the dataset's");
  sub->add_option("--prior", args->prior,
                  "VIO poses of the body (TUM or EuRoC csv, its own frame: only relative motion "
                  "is used); default: the dataset's prior.tum; `none` (or no prior at all): "
                  "constant velocity");
  sub->add_option("--lines", args->lines_dir,
                  "folder of 2D lines per frame, <timestamp_ns>.txt, undistorted px");
  sub->add_flag("--detect", args->detect,
                "detect the 2D lines on the dataset's images (config section detector)");
  sub->add_option("--detector", args->detector,
                  "detect on the fly with this detector: fld | edlines | lsd | edgedrawing");
  sub->add_option("--init", args->init,
                  "initial pose: gt | pnp:PAIRS_FILE | tum:FILE (body in map)")
      ->capture_default_str();
  sub->add_option("--config", args->config, "lineloc config (see `lineloc config --dump`)");
  sub->add_option("--bias", args->bias,
                  "the paper's sensor_original.yaml: maps EuRoC ground truth into the map");
  sub->add_option("--solver", args->solver, "fast | reference (overrides tracker.solver)");
  sub->add_flag("--register-first", args->register_first,
                "register the first frame from --init with the wide-basin registration (a start a "
                "few degrees / decimetres off; config section registration)");
  sub->add_option("--max-frames", args->max_frames, "track only the first N frames")
      ->check(CLI::NonNegativeNumber);
}

}  // namespace lineloc::app
