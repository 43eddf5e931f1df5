#pragma once

#include "lineloc/app/frame_images.h"
#include "lineloc/core/dataset.h"
#include "lineloc/core/detection/line_detector.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/pnp/pnp.h"
#include "lineloc/core/registration/registration.h"
#include "lineloc/core/status.h"
#include "lineloc/core/tracking/tracker.h"
#include "lineloc/core/trajectory.h"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace lineloc::app {

// The command line of `lineloc track`.
struct TrackArgs {
  std::string dataset;  // EuRoC folder or a `lineloc simulate` folder
  std::string bag;      // ROS 1 bag: the frames are --image-topic's messages
  std::string image_topic = "/cam0/image_raw";
  std::string prior_bag;    // the bag of --prior-topic (default: --bag)
  std::string prior_topic;  // nav_msgs/Odometry or geometry_msgs/PoseStamped: the VIO prior
  std::string camera;       // camera file (Kalibr or paper sensor.yaml); needed with --bag alone
  std::string map;          // line_3d.txt
  std::string prior;        // TUM, VIO body poses in the VIO frame; default: the dataset's prior;
                            // "none": constant velocity
  std::string lines_dir;    // <timestamp_ns>.txt per frame; default: the dataset's lines
  bool detect = false;      // detect 2D lines on the dataset's images (config section detector)
  std::string detector;     // --detector: overrides detector.detector and implies --detect
  std::string init = "gt";  // gt | pnp:FILE | tum:FILE
  std::string config;       // lineloc config (tracker sections, detector, registration, pnp,
                            // dataset)
  std::string bias;         // paper sensor_original.yaml: EuRoC ground-truth world -> map
  std::string solver;       // overrides tracker.solver when set
  std::string out, stats;
  std::string format = "tum";   // of --out: tum | euroc | kitti
  std::string json;             // --json: the run's summary
  int max_frames = 0;           // 0 = all
  bool register_first = false;  // widen the start: register frame 0 (RegisterFrame) from --init
};

// Everything a run needs, checked before the first frame is tracked.
struct TrackInputs {
  core::Dataset dataset;
  core::LineMap map;
  std::filesystem::path map_path;
  core::TrackerOptions options;
  // The frames to track (max_frames applied), moved out of dataset.frames: a long sequence's
  // frame list is held once (issue 15: memory flat in the frames tracked).
  std::vector<core::DatasetFrame> frames;
  std::shared_ptr<const FrameImages> images;  // frame k's image: dataset files or a bag
  std::filesystem::path lines_dir;            // --lines DIR: <timestamp_ns>.txt per frame
  bool detect = false;                        // lines from the images instead
  core::LineDetectorOptions detector_options;
  std::optional<core::Trajectory> prior;               // body in the VIO frame
  std::string prior_source;                            // file name or "dataset"
  std::optional<core::Trajectory> groundtruth_in_map;  // body in map, when known
  core::Rigid3d initial_map_from_body;
  std::string init_description;
  bool register_first = false;                     // register frame 0 before tracking
  core::RegistrationOptions registration_options;  // config section registration
  core::PnpOptions pnp_options;                    // config section pnp (--init pnp:FILE)
  core::DatasetLoadOptions dataset_options;        // config section dataset
};

// Reads and cross-checks every input: a missing lines file, a prior that does not cover every
// frame, an empty map, an unknown --init all fail here with the file and the expectation named.
core::Status LoadTrackInputs(const TrackArgs& args, TrackInputs* inputs);

// Frame k's tracker input: its 2D lines (detected on its image with `detector` when
// inputs.detect, else read from LinesFile(inputs, k)) and its VIO prior.
// Frame k's 2D lines file: --lines DIR's <timestamp_ns>.txt, else the dataset's.
std::filesystem::path LinesFile(const TrackInputs& inputs, size_t k);
core::Status LoadFrameInput(const TrackInputs& inputs, size_t k, core::LineDetector* detector,
                            core::FrameInput* input);
// The detector for inputs.detect (nullptr otherwise).
core::Status MakeFrameDetector(const TrackInputs& inputs,
                               std::unique_ptr<core::LineDetector>* detector);

// Registers frame `first` (its lines) from `map_from_body` with the wide-basin RegisterFrame
// (rotation search + distance-field alignment + line refinement): for a rough start (`--init`
// a few degrees / decimetres off) or to recover a lost frame. `report` gets the summary.
core::Status RegisterBodyPose(const TrackInputs& inputs, const core::FrameInput& frame,
                              core::Rigid3d* map_from_body, std::string* report);

// The input options shared by `lineloc track` and `lineloc gui` (--dataset, --map, --prior,
// --lines, --detect, --init, --config, --bias, --solver, --max-frames). `required` marks
// --dataset/--map.
void AddTrackInputOptions(CLI::App* sub, TrackArgs* args, bool required);

}  // namespace lineloc::app
