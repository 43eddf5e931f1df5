#pragma once

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/pnp/label_history.h"
#include "lineloc/core/pnp/pnp.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lineloc::app::gui {

// What a click in the map view picks.
enum class MapPickMode {
  kEndpoint,    // the map line's end nearest to the click: a point pair
  kAlongLine,   // the point of the map line nearest to the click ray: a point pair
  kLine,        // the whole map line: a line pair (then a detected line or two clicks)
  kCloudPoint,  // a point of the loaded point cloud (on no map line): a point pair
};
const char* MapPickModeName(MapPickMode mode);

// What a 2D click snapped to.
enum class SnapKind { kNone, kEndpoint, kIntersection };
const char* SnapKindName(SnapKind kind);

struct SnapResult {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // undistorted px
  SnapKind kind = SnapKind::kNone;
  int line = -1;  // the detected line whose end it is (endpoint) or the first of the two
};

// The nearest detected-line end, or intersection of two detected lines (within radius_px of both
// segments), within radius_px of `pixel`; an end wins unless the intersection is over 1 px
// nearer. Undistorted pixels throughout.
SnapResult SnapToDetectedLines(const Eigen::Vector2d& pixel,
                               const std::vector<core::Segment2d>& lines, double radius_px);

// A 3D pick waiting for its image side.
struct PendingPick {
  MapPickMode mode = MapPickMode::kEndpoint;
  Eigen::Vector3d point_in_map = Eigen::Vector3d::Zero();  // point picks
  int map_line_id = -1;                                    // -1 for a cloud point
  int cloud_index = -1;                      // kCloudPoint: the point's index in the cloud
  std::optional<Eigen::Vector2d> first_end;  // line picks: the first clicked end (undistorted)
};

// Manual initial-pose labelling, the model behind the GUI's labelling panel (no ImGui, no GL).
// The user picks a map point or line, then its image: a pixel, a detected line, or two ends.
// Every change is a step of a journaled history (undo / redo of the whole session, recovered
// after a kill) and is saved at once, atomically, to the pairs file. Pairs made on another map
// are never touched: labelling then goes to `<name>.<map-hash>.json` beside them.
class PairLabeller {
 public:
  // `map_path` names the map in messages and in the pairs file.
  PairLabeller(const core::LineMap& map, const core::Camera& camera,
               std::filesystem::path pairs_path, std::filesystem::path map_path);

  // Opens the pairs file (and its journal `<file>.journal`): replays the history; pairs from
  // another map, or an unreadable file, are left byte-identical and labelling moves to the
  // per-map file. `*note` tells the user what happened (empty when nothing to say);
  // `*unusable` (when given) is why the requested file could not be read (Ok when it could,
  // also when it holds another map's pairs).
  [[nodiscard]] core::Status Load(std::string* note, core::Status* unusable = nullptr);

  // The 3D side. kEndpoint: the end of map line `map_id` nearer to `near_in_map`; kAlongLine:
  // `near_in_map` itself (a point on the line); kLine: the line.
  void PickMap(MapPickMode mode, int map_id, const Eigen::Vector3d& near_in_map);
  // The 3D side is point `index` of the point cloud, at `p_in_map` (a pair with source kCloud).
  void PickCloudPoint(int index, const Eigen::Vector3d& p_in_map);
  // The 2D side, undistorted pixels (stored raw, the convention of pair files). With a pending
  // point: completes the pair. With a pending line: the first click is one end, the second
  // completes the pair. With no pending pick and a pair being moved: its new pixel.
  [[nodiscard]] core::Status PlacePixel(const Eigen::Vector2d& undistorted_px, double time_s);
  // Completes a pending line pick with a whole (detected) segment, undistorted pixels.
  [[nodiscard]] core::Status PlaceSegment(const core::Segment2d& undistorted, double time_s);
  // Esc / right click: forgets the pending pick (and a pending move). True if there was one.
  bool CancelPending();

  // Pairs are numbered 0..n-1, points first, then lines (as in PnpSummary).
  void Select(int index);
  int selected() const { return selected_; }
  [[nodiscard]] core::Status DeleteSelected();
  // The next PlacePixel moves the selected point pair to that pixel.
  [[nodiscard]] core::Status StartMoveSelected();
  bool moving() const { return moving_; }
  [[nodiscard]] core::Status Undo();
  [[nodiscard]] core::Status Redo();
  const core::LabelHistory& history() const { return history_; }

  // PnP on the pairs.
  [[nodiscard]] core::Status Solve(core::Rigid3d* cam_from_map, core::PnpSummary* summary) const;

  const core::PointPairSet& pairs() const { return history_.current(); }
  const std::optional<PendingPick>& pending() const { return pending_; }
  const std::filesystem::path& autosave_path() const { return autosave_path_; }
  const std::filesystem::path& map_path() const { return map_path_; }
  const std::string& map_hash() const { return map_hash_; }
  const core::Camera& camera() const { return camera_; }
  const core::LineMap& map() const { return map_; }
  core::PnpOptions& options() { return options_; }
  const core::PnpOptions& options() const { return options_; }

 private:
  // Records `next` as a step (journal first, then the atomic save of the pairs file).
  [[nodiscard]] core::Status Commit(core::PointPairSet next, const std::string& what);
  [[nodiscard]] core::Status Save() const;
  // A message when `pair` repeats an existing pair (same map point or same pixel), else "".
  std::string DuplicateOf(const core::PointPair& pair, int ignore) const;

  const core::LineMap& map_;
  core::Camera camera_;
  std::filesystem::path requested_path_, autosave_path_, map_path_;
  std::string map_hash_;
  core::LabelHistory history_;
  std::optional<PendingPick> pending_;
  int selected_ = -1;
  bool moving_ = false;
  core::PnpOptions options_;
};

}  // namespace lineloc::app::gui
