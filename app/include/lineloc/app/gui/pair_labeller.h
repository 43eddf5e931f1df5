#pragma once

#include "lineloc/core/camera.h"
#include "lineloc/core/lines.h"
#include "lineloc/core/pnp/pnp.h"

#include <filesystem>
#include <optional>
#include <string>

namespace lineloc::app::gui {

// Manual initial-pose labelling: the user picks a map point (a map line's end) and then the
// pixel where it appears; each completed pair is saved at once, atomically, so nothing labelled
// is ever lost. Four or more pairs give a pose by EPnP + refinement.
class PairLabeller {
 public:
  PairLabeller(const core::LineMap& map, const core::Camera& camera,
               std::filesystem::path autosave_path, std::string map_name);

  // Reads earlier pairs from the autosave file when it exists; pairs labelled on another map
  // are refused (the message says so) and the file is left untouched.
  [[nodiscard]] core::Status Load();

  // The pending 3D point: an end of map line `map_id` (the one nearer to `near_in_map`).
  void PickMapLineEnd(int map_id, const Eigen::Vector3d& near_in_map);
  // Completes the pending pair with a pixel of the undistorted image view (stored as the raw
  // image pixel, the convention of pair files) and autosaves.
  [[nodiscard]] core::Status PlacePixel(const Eigen::Vector2d& undistorted_px, double time_s);
  [[nodiscard]] core::Status RemoveLast();
  void CancelPending() { pending_.reset(); }

  [[nodiscard]] core::Status Solve(core::Rigid3d* cam_from_map, core::PnpSummary* summary) const;

  const core::PointPairSet& pairs() const { return pairs_; }
  const std::optional<core::PointPair>& pending() const { return pending_; }
  const std::filesystem::path& autosave_path() const { return autosave_path_; }
  const core::Camera& camera() const { return camera_; }

 private:
  [[nodiscard]] core::Status Save() const;

  const core::LineMap& map_;
  core::Camera camera_;
  std::filesystem::path autosave_path_;
  core::PointPairSet pairs_;
  std::optional<core::PointPair> pending_;
  core::PnpOptions options_;
};

}  // namespace lineloc::app::gui
