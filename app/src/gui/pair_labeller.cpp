#include "lineloc/app/gui/pair_labeller.h"

namespace lineloc::app::gui {

PairLabeller::PairLabeller(const core::LineMap& map, const core::Camera& camera,
                           std::filesystem::path autosave_path, std::string map_name)
    : map_(map), camera_(camera), autosave_path_(std::move(autosave_path)) {
  pairs_.map_name = std::move(map_name);
  pairs_.map_fingerprint = core::MapFingerprint(map);
}

core::Status PairLabeller::Load() {
  std::error_code ec;
  if (autosave_path_.empty() || !std::filesystem::exists(autosave_path_, ec)) {
    return core::Status::Ok();
  }
  core::PointPairSet loaded;
  LINELOC_RETURN_IF_ERROR(core::ReadPointPairs(autosave_path_, &loaded));
  LINELOC_RETURN_IF_ERROR(core::CheckPairsAgainstMap(loaded, map_, autosave_path_, options_));
  loaded.map_name = pairs_.map_name;
  loaded.map_fingerprint = pairs_.map_fingerprint;
  pairs_ = std::move(loaded);
  return core::Status::Ok();
}

void PairLabeller::PickMapLineEnd(int map_id, const Eigen::Vector3d& near_in_map) {
  if (map_id < 0 || map_id >= static_cast<int>(map_.size())) return;
  const core::Segment3d& s = map_.segments[map_id];
  core::PointPair pair;
  pair.map_line_id = map_id;
  pair.point_in_map = (s.p1 - near_in_map).norm() <= (s.p2 - near_in_map).norm() ? s.p1 : s.p2;
  pending_ = pair;
}

core::Status PairLabeller::PlacePixel(const Eigen::Vector2d& undistorted_px, double time_s) {
  if (!pending_) return core::Status::InvalidArgument("pick a map line's end first");
  if (!camera_.InImage(undistorted_px)) {
    return core::Status::InvalidArgument("the pixel lies outside the image");
  }
  pending_->pixel = camera_.DistortPixel(undistorted_px);
  pairs_.pairs.push_back(*pending_);
  pairs_.frame_time_s = time_s;
  pending_.reset();
  return Save();
}

core::Status PairLabeller::RemoveLast() {
  if (pairs_.pairs.empty()) return core::Status::Ok();
  pairs_.pairs.pop_back();
  return Save();
}

core::Status PairLabeller::Save() const {
  if (autosave_path_.empty()) return core::Status::Ok();
  return core::WritePointPairs(autosave_path_, pairs_);
}

core::Status PairLabeller::Solve(core::Rigid3d* cam_from_map, core::PnpSummary* summary) const {
  return core::SolvePnp(pairs_, camera_, options_, cam_from_map, summary);
}

}  // namespace lineloc::app::gui
