#pragma once

// The GUI side of pair labelling: the panel (pick mode, snapping, per-pair table, RMS, solve,
// preview, use), the clicks in both views, the overlays and markers. The model is PairLabeller;
// the app loop calls these hooks and applies the pose that "use as initial pose" returns.

#include "lineloc/app/gui/debug_session.h"
#include "lineloc/app/gui/pair_labeller.h"
#include "lineloc/core/extraction/point_cloud.h"
#include "lineloc/render/scene.h"
#include "lineloc/render/view.h"

#include <memory>
#include <optional>
#include <string>

namespace lineloc::app::gui {

// What the labelling panel asks for; applied by LabellingUi::Apply after the frame's widgets.
struct LabellingActions {
  std::optional<int> select;
  std::optional<MapPickMode> pick_mode;
  bool delete_selected = false, move_selected = false;
  bool undo = false, redo = false, cancel = false;
  bool solve = false;
  bool use_pose = false;        // restart tracking from the solved pose (verified ones only)
  bool use_unverified = false;  // ... even though it did not verify (the user insists)

  bool operator==(const LabellingActions&) const = default;
};

// The key codes of the shortcuts (ReadKeys) as a headless script sends them: ImGui's named keys
// through the identity key map of HeadlessImGuiPlatform; letters and digits are their ASCII code.
struct LabellingKeys {
  static int Escape();
  static int Delete();
  static int Undo();  // Z, with Ctrl held
  static int Redo();  // Y, with Ctrl held (or Z with Ctrl and Shift)
};

class LabellingUi {
 public:
  LabellingUi(const DebugSession& session, const std::filesystem::path& pairs_path);

  // Opens the pairs file; `*note` is what the user should read (empty when nothing). The status
  // is not Ok when the requested pairs file cannot be read (corrupt) or labelling cannot start:
  // an input error (the GUI reports it on stderr and exits 2). Another map's pairs are a note.
  core::Status Load(std::string* note);

  // Panel widgets (no I/O: actions come back); `labelling` is the on/off toggle.
  void DrawPanel(const DebugSession& session, bool* labelling, LabellingActions* actions);
  // Keyboard: Esc cancels, Ctrl+Z / Ctrl+Y (or Ctrl+Shift+Z) undo / redo, Delete deletes the
  // selected pair, M moves it, 1-9 select, S solves, U uses the (verified) pose (Shift+U: also
  // unverified), E / A / L pick line ends, points along lines, whole lines. Not while text is
  // edited.
  void ReadKeys(LabellingActions* actions) const;
  // Applies the actions; returns the body pose to restart tracking from, if "use" succeeded.
  std::optional<core::Rigid3d> Apply(const DebugSession& session, const LabellingActions& actions);

  // A left click in the image view at an undistorted (sub-pixel) position; `map_id` is the map
  // line under the cursor there, if any. True when labelling consumed it.
  bool OnImageClick(const DebugSession& session, const Eigen::Vector2d& undistorted_px,
                    std::optional<int> map_id);
  // A left click in the map view: the map line under it (and which end, if the ID buffer says
  // so) and the click's ray from `view` at pixel `px` of a width x height view.
  bool OnMapClick(std::optional<int> map_id, std::optional<bool> at_start,
                  const render::ViewCamera& view, const Eigen::Vector2d& px);
  // Pick mode "cloud point": a left click in the map view on cloud point `index` (the ID
  // buffer's nearest point within a few pixels of `px`, nullopt when none). Taken only when that
  // point of the cloud projects near the click (the ID is checked against the cloud).
  bool OnMapCloudClick(std::optional<std::uint32_t> index, const render::ViewCamera& view,
                       const Eigen::Vector2d& px);
  // Hover in pick mode "cloud point": highlights the point and reads it out.
  void OnMapCloudHover(std::optional<std::uint32_t> index, const render::ViewCamera& view,
                       const Eigen::Vector2d& px);
  // The point cloud of `lineloc gui --cloud` (drawn in the map view by the app); none: no
  // cloud-point pick mode.
  void SetCloud(std::shared_ptr<const core::PointCloud> cloud) { cloud_ = std::move(cloud); }
  bool has_cloud() const { return cloud_ && !cloud_->empty(); }
  // Right click or Esc: cancels a pending pick. True if there was one.
  bool OnCancel();
  // Hover readout in the map view (the line and point under the cursor), "" when none.
  void OnMapHover(std::optional<int> map_id, const render::ViewCamera& view,
                  const Eigen::Vector2d& px);

  // Overlays: the image view (pairs numbered, pending pick, the preview of the map at the solved
  // pose) and the map view (3D markers, pending line). Labels of the map view are drawn by
  // DrawMapLabels over its pane with ImGui, so they follow the orbit camera.
  void AddImageOverlay(const DebugSession& session, render::Overlay2d* overlay) const;
  void AddMapScene(render::Scene* scene) const;
  // pane_min / pane_size: where the map view's width x height pixels are on screen.
  void DrawMapLabels(const render::ViewCamera& view, const Eigen::Vector2f& pane_min,
                     const Eigen::Vector2f& pane_size, int view_width, int view_height) const;

  // True once after anything that changes what the views show.
  bool TakeDirty() {
    const bool d = dirty_;
    dirty_ = false;
    return d;
  }
  const PairLabeller& labeller() const { return *labeller_; }
  const std::optional<core::Rigid3d>& solved_cam_from_map() const { return solved_; }
  const core::PnpSummary& summary() const { return summary_; }
  const core::PoseVerification& verification() const { return verification_; }
  // The polish of the last solve against the frame's detected lines (PolishPoseWithLines); when
  // accepted, solved_cam_from_map() is its pose and pnp_cam_from_map() the labelled pairs' own.
  const core::PnpPolish& polish() const { return polish_; }
  const std::optional<core::Rigid3d>& pnp_cam_from_map() const { return pnp_; }
  // The cam_from_map the last successful "use" handed to the tracker.
  const std::optional<core::Rigid3d>& used_cam_from_map() const { return used_; }
  const std::string& message() const { return message_; }
  // The map line under the cursor in the map view (drawn highlighted there), -1 when none.
  int hover_map_id() const { return hover_id_; }
  // The cloud point under the cursor in the map view (pick mode "cloud point"), -1 when none.
  int hover_cloud_index() const { return hover_cloud_; }
  // The map view's hover readout (the line or cloud point under the cursor), "" when none.
  const std::string& hover_text() const { return hover_; }
  bool snapping = true;
  bool preview = true;
  MapPickMode pick_mode = MapPickMode::kEndpoint;
  double snap_radius_px = 6.0;

 private:
  void Solve(const DebugSession& session);
  void Report(const core::Status& status);
  // Cloud point `index` when it exists and projects within a few pixels of `px` in `view`.
  std::optional<Eigen::Vector3d> CloudPointAt(std::optional<std::uint32_t> index,
                                              const render::ViewCamera& view,
                                              const Eigen::Vector2d& px) const;

  std::unique_ptr<PairLabeller> labeller_;
  std::optional<core::Rigid3d> solved_;  // cam_from_map of the last successful solve
  std::optional<core::Rigid3d> pnp_;     // ... before the polish
  core::PnpPolish polish_;
  std::optional<core::Rigid3d> used_;
  core::PnpSummary summary_;
  core::PoseVerification verification_;
  bool verified_ = false;
  std::string message_, hover_;
  int hover_id_ = -1;     // the map line under the cursor in the map view, -1 when none
  int hover_cloud_ = -1;  // the cloud point under the cursor (pick mode "cloud point")
  std::shared_ptr<const core::PointCloud> cloud_;
  SnapResult last_snap_;
  bool dirty_ = true;
};

}  // namespace lineloc::app::gui
