// Labelling: clicks in both views, solve and use (the panel and overlays: labelling_panel.cpp).
#include "lineloc/app/gui/labelling_ui.h"

#include "lineloc/core/projection.h"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace lineloc::app::gui {

LabellingUi::LabellingUi(const DebugSession& session, const std::filesystem::path& pairs_path)
    : labeller_(std::make_unique<PairLabeller>(session.inputs().map,
                                               session.inputs().dataset.camera(), pairs_path,
                                               session.inputs().map_path)) {}

core::Status LabellingUi::Load(std::string* note) {
  core::Status unusable;
  const core::Status status = labeller_->Load(note, &unusable);
  message_ = status.ok() ? *note : status.message();
  *note = message_;
  dirty_ = true;
  return status.ok() ? unusable : status;
}

void LabellingUi::Report(const core::Status& status) {
  if (!status.ok()) message_ = status.message();
  dirty_ = true;
}

bool LabellingUi::OnImageClick(const DebugSession& session, const Eigen::Vector2d& undistorted_px,
                               std::optional<int> map_id) {
  const int k = session.current();
  const core::FrameInput* input = session.Input(k);
  const double time_s = input ? input->time_s : 0.0;
  const std::vector<core::Segment2d> none;
  const std::vector<core::Segment2d>& lines = input ? input->lines : none;
  const auto& pending = labeller_->pending();
  message_.clear();
  if (pending && pending->mode == MapPickMode::kLine && !pending->first_end && snapping) {
    // A click on a detected line takes the whole segment.
    int best = -1;
    double best_d = snap_radius_px;
    for (size_t i = 0; i < lines.size(); ++i) {
      const core::Segment2d& s = lines[i];
      const double t = std::clamp((undistorted_px - s.p1).dot(s.Direction()), 0.0, s.Length());
      const double d = (s.p1 + t * s.Direction() - undistorted_px).norm();
      if (d < best_d) best_d = d, best = static_cast<int>(i);
    }
    if (best >= 0) {
      Report(labeller_->PlaceSegment(lines[best], time_s));
      return true;
    }
  }
  if (pending || labeller_->moving()) {
    last_snap_ = snapping ? SnapToDetectedLines(undistorted_px, lines, snap_radius_px)
                          : SnapResult{undistorted_px, SnapKind::kNone, -1};
    Report(labeller_->PlacePixel(last_snap_.pixel, time_s));
    return true;
  }
  if (!map_id || pick_mode == MapPickMode::kCloudPoint) return false;
  const core::FrameResult* result = session.Result(k);
  if (!result) return false;
  // A map line clicked in the image: its end (or point) nearest the click at the shown pose.
  const core::Segment3d& s = session.inputs().map.segments[*map_id];
  const core::Camera& camera = session.inputs().dataset.camera();
  auto pixel_distance = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d c = result->cam_from_map * p;
    return c.z() > 0.05 ? (camera.UndistortedPixelFromCam(c) - undistorted_px).norm() : 1e9;
  };
  labeller_->PickMap(pick_mode, *map_id,
                     pixel_distance(s.p1) <= pixel_distance(s.p2) ? s.p1 : s.p2);
  dirty_ = true;
  return true;
}

namespace {

// The point of segment s nearest to the ray origin + t d (t >= 0): minimises |a + u e - o - t d|
// over u in [0, 1] (closest points of two lines, then clamped).
Eigen::Vector3d NearestOnSegmentToRay(const core::Segment3d& s, const Eigen::Vector3d& origin,
                                      const Eigen::Vector3d& d) {
  const Eigen::Vector3d e = s.p2 - s.p1, w = s.p1 - origin;
  const double a = e.dot(e), b = e.dot(d), c = d.dot(d), dd = e.dot(w), ee = d.dot(w);
  const double den = a * c - b * b;
  double u = den > 1e-12 ? (b * ee - c * dd) / den : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return s.p1 + u * e;
}

void ClickRay(const render::ViewCamera& view, const Eigen::Vector2d& px, Eigen::Vector3d* origin,
              Eigen::Vector3d* direction) {
  const render::Intrinsics& k = view.intrinsics;
  const Eigen::Vector3d ray_in_cam((px.x() - k.cx) / k.fx, (px.y() - k.cy) / k.fy, 1.0);
  const Eigen::Isometry3d world_from_cam = view.cam_from_world.inverse();
  *origin = world_from_cam.translation();
  *direction = (world_from_cam.linear() * ray_in_cam).normalized();
}

}  // namespace

bool LabellingUi::OnMapClick(std::optional<int> map_id, std::optional<bool> at_start,
                             const render::ViewCamera& view, const Eigen::Vector2d& px) {
  if (!map_id || *map_id < 0 || *map_id >= static_cast<int>(labeller_->map().size())) {
    return false;
  }
  const core::Segment3d& s = labeller_->map().segments[*map_id];
  Eigen::Vector3d origin, direction;
  ClickRay(view, px, &origin, &direction);
  Eigen::Vector3d near = NearestOnSegmentToRay(s, origin, direction);
  int id = *map_id;
  if (pick_mode == MapPickMode::kEndpoint && at_start) near = *at_start ? s.p1 : s.p2;
  if (pick_mode == MapPickMode::kEndpoint) {
    // The map's line end nearest the click on screen (within 8 px) is what the user aims at,
    // whichever line the ID buffer has on top there.
    double best = 8.0;
    const render::Intrinsics& k = view.intrinsics;
    const auto& segments = labeller_->map().segments;
    for (size_t i = 0; i < segments.size(); ++i) {
      for (const Eigen::Vector3d& end : {segments[i].p1, segments[i].p2}) {
        const Eigen::Vector3d p = view.cam_from_world * end;
        if (p.z() <= view.near_m) continue;
        const Eigen::Vector2d q(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy);
        if ((q - px).norm() < best) best = (q - px).norm(), near = end, id = static_cast<int>(i);
      }
    }
  }
  labeller_->PickMap(pick_mode, id, near);
  message_.clear();
  dirty_ = true;
  return true;
}

void LabellingUi::OnMapHover(std::optional<int> map_id, const render::ViewCamera& view,
                             const Eigen::Vector2d& px) {
  std::string hover;
  if (map_id && *map_id >= 0 && *map_id < static_cast<int>(labeller_->map().size())) {
    const core::Segment3d& s = labeller_->map().segments[*map_id];
    Eigen::Vector3d origin, direction;
    ClickRay(view, px, &origin, &direction);
    const Eigen::Vector3d p = NearestOnSegmentToRay(s, origin, direction);
    char buffer[160];
    std::snprintf(buffer, sizeof(buffer), "map line %d, %.2f m; point (%.3f, %.3f, %.3f)", *map_id,
                  s.Length(), p.x(), p.y(), p.z());
    hover = buffer;
  }
  hover_ = hover;
  const int id = hover.empty() ? -1 : *map_id;
  if (id != hover_id_ || hover_cloud_ >= 0) dirty_ = true;  // the highlight moves
  hover_id_ = id;
  hover_cloud_ = -1;
}

std::optional<Eigen::Vector3d> LabellingUi::CloudPointAt(std::optional<std::uint32_t> index,
                                                         const render::ViewCamera& view,
                                                         const Eigen::Vector2d& px) const {
  if (!index || !cloud_ || *index >= cloud_->size()) return std::nullopt;
  const Eigen::Vector3d p = cloud_->points[*index].cast<double>();
  // The ID buffer's index is that of a point cloud of the map view; it is this cloud's only if
  // this cloud's point of that index is drawn there (another cloud's ids would land elsewhere).
  const Eigen::Vector3d c = view.cam_from_world * p;
  if (!p.allFinite() || c.z() <= view.near_m) return std::nullopt;
  const render::Intrinsics& k = view.intrinsics;
  const Eigen::Vector2d q(k.fx * c.x() / c.z() + k.cx, k.fy * c.y() / c.z() + k.cy);
  if ((q - px).norm() > 12.0) return std::nullopt;
  return p;
}

// The cloud point under the cursor and its distance to the nearest map line (a cloud point on
// no line is what this mode is for).
void LabellingUi::OnMapCloudHover(std::optional<std::uint32_t> index,
                                  const render::ViewCamera& view, const Eigen::Vector2d& px) {
  const std::optional<Eigen::Vector3d> p = CloudPointAt(index, view, px);
  const int id = p ? static_cast<int>(*index) : -1;
  if (id != hover_cloud_ || hover_id_ >= 0) dirty_ = true;  // the highlight moves
  hover_cloud_ = id;
  hover_id_ = -1;
  hover_.clear();
  if (!p) return;
  double nearest = std::numeric_limits<double>::infinity();
  for (const core::Segment3d& s : labeller_->map().segments) {
    nearest = std::min(nearest, s.DistanceToSegment(*p));
  }
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer),
                "cloud point %d (%.3f, %.3f, %.3f), %.2f m from the nearest map line", id, p->x(),
                p->y(), p->z(), nearest);
  hover_ = buffer;
}

bool LabellingUi::OnMapCloudClick(std::optional<std::uint32_t> index,
                                  const render::ViewCamera& view, const Eigen::Vector2d& px) {
  const std::optional<Eigen::Vector3d> p = CloudPointAt(index, view, px);
  if (!p) {
    message_ = "no cloud point under the cursor";
    dirty_ = true;
    return false;
  }
  labeller_->PickCloudPoint(static_cast<int>(*index), *p);
  message_.clear();
  dirty_ = true;
  return true;
}

bool LabellingUi::OnCancel() {
  const bool had = labeller_->CancelPending();
  if (had) message_ = "pending pick cancelled";
  dirty_ |= had;
  return had;
}

void LabellingUi::Solve(const DebugSession& session) {
  core::Rigid3d cam_from_map;
  const core::Status status = labeller_->Solve(&cam_from_map, &summary_);
  solved_.reset();
  pnp_.reset();
  polish_ = core::PnpPolish();
  verified_ = false;
  verification_ = core::PoseVerification();
  if (!status.ok()) {
    message_ = status.message();
    return;
  }
  solved_ = cam_from_map;
  const core::FrameInput* input = session.Input(session.current());
  message_ = summary_.BriefReport();
  if (!input) return;
  const core::PnpOptions& options = labeller_->options();
  auto verify = [&](const core::Rigid3d& pose) {
    return core::VerifyPoseWithLines(session.inputs().map, labeller_->camera(), input->lines, pose,
                                     options);
  };
  verification_ = verify(cam_from_map);
  // Several poses fitting equally: the detected lines choose: one that verifies, then the
  // larger supported fraction (a count would favour wrong poses that merely see more of the map:
  // 14 of 296 lines against 16 of 59 at the truth on EuRoC V1_01 frame 0).
  auto better = [](const core::PoseVerification& a, const core::PoseVerification& b) {
    if (a.verified != b.verified) return a.verified;
    return a.supported_ratio > b.supported_ratio;
  };
  for (const core::Rigid3d& alternative : summary_.alternatives) {
    const core::PoseVerification v = verify(alternative);
    if (better(v, verification_)) verification_ = v, solved_ = alternative;
  }
  // Then the polish against all of the frame's detected lines; it replaces the pose only when
  // supported (the report says why not otherwise).
  pnp_ = solved_;
  polish_ = core::PolishPoseWithLines(labeller_->pairs(), summary_, session.inputs().map,
                                      labeller_->camera(), input->lines, *solved_, options);
  if (polish_.accepted) solved_ = polish_.cam_from_map, verification_ = polish_.after;
  verified_ = verification_.verified;
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "literal" + std::string.
  message_ += '\n';
  message_ += verification_.BriefReport();
  if (polish_.attempted) message_ += '\n', message_ += polish_.BriefReport();
}

std::optional<core::Rigid3d> LabellingUi::Apply(const DebugSession& session,
                                                const LabellingActions& actions) {
  if (actions.pick_mode && *actions.pick_mode != pick_mode) {
    pick_mode = *actions.pick_mode;
    hover_cloud_ = hover_id_ = -1;  // the other mode's highlight and readout go
    hover_.clear();
    dirty_ = true;
  }
  if (actions.select) labeller_->Select(*actions.select);
  if (actions.cancel) OnCancel();
  if (actions.delete_selected) Report(labeller_->DeleteSelected());
  if (actions.move_selected) {
    const core::Status status = labeller_->StartMoveSelected();
    Report(status);
    if (status.ok()) message_ = "click the new pixel of the selected pair (Esc cancels)";
  }
  if (actions.undo) Report(labeller_->Undo());
  if (actions.redo) Report(labeller_->Redo());
  if (actions.select || actions.delete_selected || actions.undo || actions.redo) dirty_ = true;
  if (actions.solve || actions.use_pose || actions.use_unverified) {
    Solve(session);
    dirty_ = true;
  }
  if (!(actions.use_pose || actions.use_unverified) || !solved_) return std::nullopt;
  if (!verified_ && !actions.use_unverified) {
    message_ +=
        "\nthe pose does not verify against this frame's detected lines: not used ("
        "check the pairs, or 'use anyway')";
    return std::nullopt;
  }
  message_ += verified_ ? "\nused as the initial pose" : "\nused as the initial pose, UNVERIFIED";
  used_ = solved_;
  return core::MapFromBody(*solved_, session.inputs().dataset.body_from_cam());
}

}  // namespace lineloc::app::gui
