#include "lineloc/core/synth/synth_sequence.h"

#include <cmath>
#include <random>

namespace lineloc::core {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kTremorM = 0.003;     // handheld tremor amplitude per sinusoid, metres
constexpr double kYawSwingRad = 0.35;  // slow look-around on top of the path heading
constexpr double kPitchRad = -0.06;    // the camera looks slightly down on average
constexpr double kPitchSwingRad = 0.08;
constexpr double kRollSwingRad = 0.04;

// Rotation map_from_cam of a camera looking along yaw / pitch (z up), rolled about its axis.
Eigen::Matrix3d LookRotation(double yaw, double pitch, double roll) {
  const Eigen::Vector3d forward(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                                std::sin(pitch));
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d r;
  r.col(0) = right;
  r.col(1) = down;
  r.col(2) = forward;
  return r * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

SynthFlight::SynthFlight(const SynthFlightPlan& plan, std::uint32_t seed) : plan_(plan) {
  std::mt19937 rng(seed * 7919u + 17u);
  std::uniform_real_distribution<double> angle(0.0, kTwoPi), freq(1.1, 2.9);
  phase_ = angle(rng);
  for (double& p : shape_phase_) p = angle(rng);
  for (double& p : tremor_phase_) p = angle(rng);
  for (double& f : tremor_freq_hz_) f = freq(rng);
}

// Ellipse: the angle advances at speed / mean radius; the radius breathes by 12 % and the
// height by 0.15 m over tens of seconds. Corridor: x swings over +-radii.x at the plan's speed.
Eigen::Vector3d SynthFlight::Position(double t) const {
  const Eigen::Vector2d& r = plan_.radii_m;
  Eigen::Vector3d p = plan_.centre;
  if (plan_.along_x) {
    const double w = plan_.speed_m_s / r.x();
    p.x() += r.x() * std::sin(phase_ + w * t);
    p.y() += r.y() * std::sin(0.45 * t + shape_phase_[0]);
  } else {
    const double w = plan_.speed_m_s / (0.5 * (r.x() + r.y()));
    const double a = phase_ + w * t, breathe = 1.0 + 0.12 * std::sin(0.21 * t + shape_phase_[0]);
    p.x() += breathe * r.x() * std::cos(a);
    p.y() += breathe * r.y() * std::sin(a);
  }
  p.z() = plan_.height_m + 0.15 * std::sin(0.33 * t + shape_phase_[1]);
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < 3; ++k) {
      const double f = tremor_freq_hz_[k] * (1.0 + 0.17 * axis);
      p[axis] += kTremorM * std::sin(kTwoPi * f * t + tremor_phase_[3 * axis + k]);
    }
  }
  return p;
}

Rigid3d SynthFlight::MapFromCam(double t) const {
  const Eigen::Vector3d p = Position(t);
  double yaw = 0.0;
  if (plan_.along_x) {
    yaw = 1.6 * kYawSwingRad * std::sin(0.37 * t + shape_phase_[2]);  // mostly along +x
  } else {
    // Across the room: towards the centre and the far walls beyond it (floor, ceiling, corners
    // and furniture in view), swinging to either side.
    const Eigen::Vector3d radial = p - plan_.centre;
    yaw = std::atan2(-radial.y() / plan_.radii_m.y(), -radial.x() / plan_.radii_m.x());
    yaw += kYawSwingRad * std::sin(0.29 * t + shape_phase_[2]);
  }
  const double pitch = kPitchRad + kPitchSwingRad * std::sin(0.41 * t + shape_phase_[3]);
  const double roll = kRollSwingRad * std::sin(0.53 * t + shape_phase_[0] + 1.0);
  return Rigid3d(LookRotation(yaw, pitch, roll), p);
}

}  // namespace lineloc::core
