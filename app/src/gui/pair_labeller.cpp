#include "lineloc/app/gui/pair_labeller.h"

#include "lineloc/core/io.h"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace lineloc::app::gui {

const char* MapPickModeName(MapPickMode mode) {
  switch (mode) {
    case MapPickMode::kEndpoint:
      return "line end";
    case MapPickMode::kAlongLine:
      return "point on a line";
    case MapPickMode::kLine:
      return "whole line";
    case MapPickMode::kCloudPoint:
      return "cloud point";
  }
  return "unknown";
}

const char* SnapKindName(SnapKind kind) {
  switch (kind) {
    case SnapKind::kNone:
      return "none";
    case SnapKind::kEndpoint:
      return "detected line end";
    case SnapKind::kIntersection:
      return "intersection of detected lines";
  }
  return "unknown";
}

namespace {

double DistanceToSegment(const core::Segment2d& s, const Eigen::Vector2d& p) {
  const double length = s.Length();
  if (length < 1e-9) return (p - s.p1).norm();
  const double t = std::clamp((p - s.p1).dot(s.Direction()), 0.0, length);
  return (s.p1 + t * s.Direction() - p).norm();
}

// Like ReadPointPairs, but a JSON file with no pairs left (everything deleted) is valid here.
core::Status ReadForLabelling(const std::filesystem::path& path, core::PointPairSet* set) {
  if (path.extension() != ".json") return core::ReadPointPairs(path, set);
  std::string text;
  LINELOC_RETURN_IF_ERROR(core::ReadFileToString(path, &text));
  return core::PointPairsFromJson(text, path, set);
}

}  // namespace

// Ends of detected lines, and intersections x of two lines a, b (a . x = b . x = 0 in
// homogeneous form, x = a x b) that lie within radius_px of both segments, so corners whose
// detected edges stop short still snap. The nearer wins; an end wins unless the intersection is
// more than 1 px nearer (an end is what the detector saw; an intersection is extrapolated).
SnapResult SnapToDetectedLines(const Eigen::Vector2d& pixel,
                               const std::vector<core::Segment2d>& lines, double radius_px) {
  SnapResult best;
  best.pixel = pixel;
  double best_d = radius_px;
  for (size_t i = 0; i < lines.size(); ++i) {
    for (const Eigen::Vector2d& end : {lines[i].p1, lines[i].p2}) {
      const double d = (end - pixel).norm();
      if (d <= best_d) best = {end, SnapKind::kEndpoint, static_cast<int>(i)}, best_d = d;
    }
  }
  std::vector<int> near;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (DistanceToSegment(lines[i], pixel) <= 2 * radius_px) near.push_back(static_cast<int>(i));
  }
  for (size_t a = 0; a < near.size(); ++a) {
    for (size_t b = a + 1; b < near.size(); ++b) {
      const core::Segment2d &la = lines[near[a]], &lb = lines[near[b]];
      if (std::abs(la.Direction().dot(lb.Direction())) > std::cos(15.0 * core::kDegToRad)) continue;
      const Eigen::Vector3d x = la.Coefficients().cross(lb.Coefficients());
      if (std::abs(x.z()) < 1e-12) continue;
      const Eigen::Vector2d p = x.head<2>() / x.z();
      const double d = (p - pixel).norm();
      const double bar = best.kind == SnapKind::kEndpoint ? best_d - 1.0 : best_d;
      if (d <= bar && DistanceToSegment(la, p) <= radius_px &&
          DistanceToSegment(lb, p) <= radius_px) {
        best = {p, SnapKind::kIntersection, near[a]};
        best_d = d;
      }
    }
  }
  return best;
}

PairLabeller::PairLabeller(const core::LineMap& map, const core::Camera& camera,
                           std::filesystem::path pairs_path, std::filesystem::path map_path)
    : map_(map),
      camera_(camera),
      requested_path_(std::move(pairs_path)),
      autosave_path_(requested_path_),
      map_path_(std::move(map_path)),
      map_hash_(core::MapFingerprint(map)) {}

core::Status PairLabeller::Load(std::string* note, core::Status* unusable) {
  note->clear();
  if (unusable) *unusable = core::Status::Ok();
  core::PointPairSet empty;
  empty.map_name = map_path_.string();
  empty.map_fingerprint = map_hash_;
  if (requested_path_.empty()) return history_.Open(empty);
  std::error_code ec;
  autosave_path_ = requested_path_;
  core::PointPairSet loaded = empty;
  if (std::filesystem::exists(requested_path_, ec)) {
    core::Status status = ReadForLabelling(requested_path_, &loaded);
    const bool readable = status.ok();
    if (status.ok()) {
      status = core::CheckPairsAgainstMap(loaded, map_, requested_path_, options_);
    }
    if (!status.ok()) {
      if (unusable && !readable) *unusable = status;  // another map's pairs: a note, no error
      // Never write over them: this map's labelling goes to its own file.
      const std::filesystem::path dir = requested_path_.parent_path();
      autosave_path_ = dir / (requested_path_.stem().string() + "." + map_hash_ + ".json");
      *note = status.message() + ". That file is kept untouched; labelling on map '" +
              map_path_.string() + "' (content hash " + map_hash_ + ") goes to " +
              autosave_path_.string();
      loaded = empty;
      if (std::filesystem::exists(autosave_path_, ec)) {
        LINELOC_RETURN_IF_ERROR(ReadForLabelling(autosave_path_, &loaded));
        LINELOC_RETURN_IF_ERROR(core::CheckPairsAgainstMap(loaded, map_, autosave_path_, options_));
      }
    }
  }
  loaded.map_name = map_path_.string();
  loaded.map_fingerprint = map_hash_;
  history_ = core::LabelHistory(autosave_path_.string() + ".journal");
  int replayed = 0;
  LINELOC_RETURN_IF_ERROR(history_.Open(loaded, &replayed));
  if (replayed > 0) {
    // The journal is written before the pairs file, so it is never behind it.
    if (!note->empty()) *note += "; ";
    *note += "history of " + std::to_string(replayed) + " step(s) recovered from " +
             history_.journal_path().string();
    return Save();
  }
  return core::Status::Ok();
}

void PairLabeller::PickCloudPoint(int index, const Eigen::Vector3d& p_in_map) {
  PendingPick pick;
  pick.mode = MapPickMode::kCloudPoint;
  pick.point_in_map = p_in_map;
  pick.cloud_index = index;
  pending_ = pick;
  moving_ = false;
}

void PairLabeller::PickMap(MapPickMode mode, int map_id, const Eigen::Vector3d& near_in_map) {
  if (mode == MapPickMode::kCloudPoint) return;  // PickCloudPoint
  if (map_id < 0 || map_id >= static_cast<int>(map_.size())) return;
  const core::Segment3d& s = map_.segments[map_id];
  PendingPick pick;
  pick.mode = mode;
  pick.map_line_id = map_id;
  pick.point_in_map = near_in_map;
  if (mode == MapPickMode::kEndpoint) {
    pick.point_in_map = (s.p1 - near_in_map).norm() <= (s.p2 - near_in_map).norm() ? s.p1 : s.p2;
  }
  pending_ = pick;
  moving_ = false;
}

std::string PairLabeller::DuplicateOf(const core::PointPair& pair, int ignore) const {
  const auto& points = pairs().pairs;
  for (size_t i = 0; i < points.size(); ++i) {
    if (static_cast<int>(i) == ignore) continue;
    char buffer[160];
    if ((points[i].point_in_map - pair.point_in_map).norm() < 0.01) {
      std::snprintf(buffer, sizeof(buffer),
                    "duplicate: pair %zu already uses this map point (select it and move it to "
                    "change its pixel)",
                    i + 1);
      return buffer;
    }
    if ((points[i].pixel - pair.pixel).norm() < 1.0) {
      std::snprintf(buffer, sizeof(buffer),
                    "duplicate: pair %zu already uses this pixel for another map point", i + 1);
      return buffer;
    }
  }
  return "";
}

core::Status PairLabeller::PlacePixel(const Eigen::Vector2d& undistorted_px, double time_s) {
  if (!camera_.InImage(undistorted_px)) {
    return core::Status::InvalidArgument("the pixel lies outside the image");
  }
  core::PointPairSet next = pairs();
  next.frame_time_s = time_s;
  if (!pending_ && moving_ && selected_ >= 0 && selected_ < static_cast<int>(next.pairs.size())) {
    core::PointPair moved = next.pairs[selected_];
    moved.pixel = camera_.DistortPixel(undistorted_px);
    const std::string duplicate = DuplicateOf(moved, selected_);
    if (!duplicate.empty()) return core::Status::InvalidArgument(duplicate);
    next.pairs[selected_] = moved;
    moving_ = false;
    return Commit(std::move(next), "move pair " + std::to_string(selected_ + 1));
  }
  if (!pending_) return core::Status::InvalidArgument("pick a map point or line first");
  if (pending_->mode == MapPickMode::kLine) {
    if (!pending_->first_end) {
      pending_->first_end = undistorted_px;
      return core::Status::Ok();
    }
    return PlaceSegment({*pending_->first_end, undistorted_px}, time_s);
  }
  core::PointPair pair;
  pair.point_in_map = pending_->point_in_map;
  pair.map_line_id = pending_->map_line_id;
  if (pending_->mode == MapPickMode::kCloudPoint) pair.source = core::PairSource::kCloud;
  pair.pixel = camera_.DistortPixel(undistorted_px);
  const std::string duplicate = DuplicateOf(pair, -1);
  if (!duplicate.empty()) {
    pending_.reset();
    return core::Status::InvalidArgument(duplicate);
  }
  next.pairs.push_back(pair);
  pending_.reset();
  return Commit(std::move(next), "add point pair " + std::to_string(next.pairs.size()));
}

core::Status PairLabeller::PlaceSegment(const core::Segment2d& undistorted, double time_s) {
  if (!pending_ || pending_->mode != MapPickMode::kLine) {
    return core::Status::InvalidArgument("pick a whole map line first");
  }
  if (undistorted.Length() < 10.0) {
    pending_->first_end.reset();
    return core::Status::InvalidArgument("the drawn segment is shorter than 10 px; draw it again");
  }
  core::PointPairSet next = pairs();
  const int id = pending_->map_line_id;
  for (size_t i = 0; i < next.line_pairs.size(); ++i) {
    if (next.line_pairs[i].map_line_id == id) {
      pending_.reset();
      return core::Status::InvalidArgument("duplicate: pair " +
                                           std::to_string(next.pairs.size() + i + 1) +
                                           " already uses this map line");
    }
  }
  next.frame_time_s = time_s;
  next.line_pairs.push_back(
      {map_.segments[id],
       {camera_.DistortPixel(undistorted.p1), camera_.DistortPixel(undistorted.p2)},
       id});
  pending_.reset();
  return Commit(std::move(next), "add line pair " + std::to_string(next.size()));
}

bool PairLabeller::CancelPending() {
  const bool had = pending_.has_value() || moving_;
  pending_.reset();
  moving_ = false;
  return had;
}

void PairLabeller::Select(int index) {
  selected_ = index >= 0 && index < pairs().size() ? index : -1;
  moving_ = false;
}

core::Status PairLabeller::DeleteSelected() {
  if (selected_ < 0 || selected_ >= pairs().size()) {
    return core::Status::InvalidArgument("select a pair first");
  }
  core::PointPairSet next = pairs();
  const int n = static_cast<int>(next.pairs.size());
  if (selected_ < n) {
    next.pairs.erase(next.pairs.begin() + selected_);
  } else {
    next.line_pairs.erase(next.line_pairs.begin() + (selected_ - n));
  }
  const std::string what = "delete pair " + std::to_string(selected_ + 1);
  selected_ = -1;
  moving_ = false;
  return Commit(std::move(next), what);
}

core::Status PairLabeller::StartMoveSelected() {
  if (selected_ < 0 || selected_ >= static_cast<int>(pairs().pairs.size())) {
    return core::Status::InvalidArgument(
        "select a point pair to move (line pairs: delete and "
        "label again)");
  }
  pending_.reset();
  moving_ = true;
  return core::Status::Ok();
}

core::Status PairLabeller::Undo() {
  // Nothing to undo writes nothing (no pairs file appears from a stray Ctrl+Z).
  if (!history_.CanUndo()) return core::Status::InvalidArgument("nothing to undo");
  LINELOC_RETURN_IF_ERROR(history_.Undo());
  selected_ = -1;
  moving_ = false;
  return Save();
}

core::Status PairLabeller::Redo() {
  if (!history_.CanRedo()) return core::Status::InvalidArgument("nothing to redo");
  LINELOC_RETURN_IF_ERROR(history_.Redo());
  selected_ = -1;
  moving_ = false;
  return Save();
}

core::Status PairLabeller::Commit(core::PointPairSet next, const std::string& what) {
  next.map_name = map_path_.string();
  next.map_fingerprint = map_hash_;
  LINELOC_RETURN_IF_ERROR(history_.Edit(next, what));
  return Save();
}

core::Status PairLabeller::Save() const {
  if (autosave_path_.empty()) return core::Status::Ok();
  return core::WritePointPairs(autosave_path_, pairs());
}

core::Status PairLabeller::Solve(core::Rigid3d* cam_from_map, core::PnpSummary* summary) const {
  return core::SolvePnp(pairs(), camera_, options_, cam_from_map, summary);
}

}  // namespace lineloc::app::gui
