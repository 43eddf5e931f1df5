#include "lineloc/core/sensor_yaml.h"

#include "lineloc/core/io.h"
#include "lineloc/core/limits.h"

#include "yaml_util.h"

#include <cmath>
#include <cstdio>

namespace lineloc::core {
namespace {

using internal::GetDouble;
using internal::GetMatrix;

Status ReadDistortion(const std::filesystem::path& path, const YAML::Node& root, Camera* camera) {
  std::string model = "none";
  if (root["distortion_model"]) {
    LINELOC_RETURN_IF_ERROR(internal::GetString(path, root, "distortion_model", &model));
  }
  if (model == "none") {
    camera->distortion = DistortionModel::kNone;
    return Status::Ok();
  }
  if (model == "radial-tangential" || model == "radtan" || model == "plumb_bob") {
    camera->distortion = DistortionModel::kRadTan;
  } else if (model == "equidistant" || model == "fisheye") {
    camera->distortion = DistortionModel::kEquidistant;
  } else {
    return Status::ParseError(
        path, internal::LineOf(root["distortion_model"]),
        "distortion_model '" + model +
            "' is not supported; expected radial-tangential, equidistant or none");
  }
  std::vector<double> d;
  LINELOC_RETURN_IF_ERROR(internal::GetDoubles(path, root, "distortion_coefficients", 4, &d));
  for (int i = 0; i < 4; ++i) camera->coeffs[i] = d[i];
  return Status::Ok();
}

Rigid3d RigidFromRowMajor(const std::vector<double>& r, const std::vector<double>& t) {
  Eigen::Matrix<double, 3, 4> m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = r[3 * i + j];
    m(i, 3) = t[i];
  }
  return Rigid3d::FromMatrix(m);
}

// A rotation block from a file must be one: orthonormal within 2e-3 (the paper's files give 4
// digits) and det +1. A zero, scaled or mirrored matrix is an error, not "orthonormalised".
Status CheckRotation(const std::filesystem::path& path, const YAML::Node& node,
                     const std::string& key, const std::vector<double>& row_major) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = row_major[i];
  const double error = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (error > 2e-3 || r.determinant() < 0) {
    char text[200];
    std::snprintf(text, sizeof(text),
                  "'%s' is not a rotation (max |R^T R - I| = %.3g, det %.3g); expected an "
                  "orthonormal matrix with det +1",
                  key.c_str(), error, r.determinant());
    return Status::ParseError(path, internal::LineOf(node), text);
  }
  return Status::Ok();
}

// The paper's 3x3 rotation and 3x1 translation keys; both required.
Status GetRotationTranslation(const std::filesystem::path& path, const YAML::Node& root,
                              const char* rotation_key, const char* translation_key,
                              Rigid3d* pose) {
  std::vector<double> r, t;
  LINELOC_RETURN_IF_ERROR(GetMatrix(path, root, rotation_key, 3, 3, &r));
  LINELOC_RETURN_IF_ERROR(CheckRotation(path, root[rotation_key], rotation_key, r));
  LINELOC_RETURN_IF_ERROR(GetMatrix(path, root, translation_key, 3, 1, &t));
  *pose = RigidFromRowMajor(r, t);
  return Status::Ok();
}

Status ValidateCamera(const std::filesystem::path& path, const CameraCalibration& calibration) {
  std::string error;
  Camera camera = calibration.camera;
  if (!calibration.has_image_size) camera.width = camera.height = 1;
  if (!camera.IsValid(&error)) return Status::ParseError(path, 0, "invalid camera: " + error);
  return Status::Ok();
}

}  // namespace

Status ReadKalibrCamera(const std::filesystem::path& path, CameraCalibration* calibration) {
  YAML::Node root;
  LINELOC_RETURN_IF_ERROR(internal::LoadYamlFile(path, &root));
  LINELOC_RETURN_IF_ERROR(internal::CheckKnownKeys(
      path, root,
      {"sensor_type", "comment", "T_BS", "rate_hz", "resolution", "camera_model", "intrinsics",
       "distortion_model", "distortion_coefficients", "rostopic", "timeshift_cam_imu", "T_cam_imu",
       "cam_overlaps"},
      "a Kalibr camera file"));
  std::string model = "pinhole";
  if (root["camera_model"]) {
    LINELOC_RETURN_IF_ERROR(internal::GetString(path, root, "camera_model", &model));
  }
  if (model != "pinhole") {
    return Status::ParseError(path, internal::LineOf(root["camera_model"]),
                              "camera_model '" + model + "' is not supported; expected pinhole");
  }
  std::vector<double> k, size, t_bs;
  LINELOC_RETURN_IF_ERROR(internal::GetDoubles(path, root, "intrinsics", 4, &k));
  LINELOC_RETURN_IF_ERROR(internal::GetDoubles(path, root, "resolution", 2, &size));
  Camera& camera = calibration->camera;
  camera = Camera();
  camera.fx = k[0], camera.fy = k[1], camera.cx = k[2], camera.cy = k[3];
  for (double side : size) {
    if (side != std::floor(side) || side < 1 || side > limits::kMaxImageSide) {
      return Status::ParseError(
          path, internal::LineOf(root["resolution"]),
          "resolution must be two whole numbers in 1.." + std::to_string(limits::kMaxImageSide));
    }
  }
  camera.width = static_cast<int>(size[0]);
  camera.height = static_cast<int>(size[1]);
  LINELOC_RETURN_IF_ERROR(ReadDistortion(path, root, &camera));
  // T_BS (body_from_cam) is required: a missing one would silently be the identity.
  LINELOC_RETURN_IF_ERROR(GetMatrix(path, root, "T_BS", 4, 4, &t_bs));
  const std::vector<double> last_row(t_bs.begin() + 12, t_bs.end());
  if (std::abs(last_row[0]) + std::abs(last_row[1]) + std::abs(last_row[2]) > 1e-6 ||
      std::abs(last_row[3] - 1.0) > 1e-6) {
    return Status::ParseError(path, internal::LineOf(root["T_BS"]),
                              "T_BS's last row must be [0, 0, 0, 1]");
  }
  std::vector<double> r(9), t(3);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[3 * i + j] = t_bs[4 * i + j];
    t[i] = t_bs[4 * i + 3];
  }
  LINELOC_RETURN_IF_ERROR(CheckRotation(path, root["T_BS"], "T_BS", r));
  calibration->body_from_cam = RigidFromRowMajor(r, t);
  calibration->has_image_size = true;
  return ValidateCamera(path, *calibration);
}

Status ReadPaperSensorYaml(const std::filesystem::path& path, CameraCalibration* calibration,
                           PaperSettings* settings) {
  YAML::Node root;
  LINELOC_RETURN_IF_ERROR(internal::LoadYamlFile(path, &root));
  LINELOC_RETURN_IF_ERROR(internal::CheckKnownKeys(path, root,
                                                   {"image_topic",
                                                    "output_path",
                                                    "model_type",
                                                    "camera_name",
                                                    "image_width",
                                                    "image_height",
                                                    "width",
                                                    "height",
                                                    "distortion_parameters",
                                                    "projection_parameters",
                                                    "initialRotation",
                                                    "initialTranslation",
                                                    "extrinsicRotation",
                                                    "extrinsicTranslation",
                                                    "iterations",
                                                    "per_inliers",
                                                    "savefile",
                                                    "threshold",
                                                    "lamda",
                                                    "show"},
                                                   "the paper's sensor.yaml"));
  Camera& camera = calibration->camera;
  camera = Camera();
  const YAML::Node proj = root["projection_parameters"];
  const YAML::Node dist = root["distortion_parameters"];
  if (!proj) return Status::ParseError(path, 0, "missing key 'projection_parameters'");
  LINELOC_RETURN_IF_ERROR(GetDouble(path, proj, "fx", &camera.fx));
  LINELOC_RETURN_IF_ERROR(GetDouble(path, proj, "fy", &camera.fy));
  LINELOC_RETURN_IF_ERROR(GetDouble(path, proj, "cx", &camera.cx));
  LINELOC_RETURN_IF_ERROR(GetDouble(path, proj, "cy", &camera.cy));
  if (!dist) {
    return Status::ParseError(
        path, 0, "missing key 'distortion_parameters' (k1, k2, p1, p2; zeros for none)");
  }
  {
    camera.distortion = DistortionModel::kRadTan;
    const char* names[4] = {"k1", "k2", "p1", "p2"};
    for (int i = 0; i < 4; ++i)
      LINELOC_RETURN_IF_ERROR(GetDouble(path, dist, names[i], &camera.coeffs[i]));
  }
  // VINS-Mono names the size image_width/image_height; some of the paper's files width/height.
  for (const auto& [w, h] :
       {std::pair{"image_width", "image_height"}, std::pair{"width", "height"}}) {
    calibration->has_image_size = root[w] && root[h];
    if (!calibration->has_image_size) continue;
    LINELOC_RETURN_IF_ERROR(internal::GetInt(path, root, w, &camera.width));
    LINELOC_RETURN_IF_ERROR(internal::GetInt(path, root, h, &camera.height));
    break;
  }
  // Missing extrinsics (or, for the bias, initialRotation/Translation) would silently be the
  // identity: they are required.
  LINELOC_RETURN_IF_ERROR(GetRotationTranslation(
      path, root, "extrinsicRotation", "extrinsicTranslation", &calibration->body_from_cam));
  if (settings) {
    LINELOC_RETURN_IF_ERROR(GetRotationTranslation(
        path, root, "initialRotation", "initialTranslation", &settings->map_from_gt_world));
    if (root["iterations"])
      LINELOC_RETURN_IF_ERROR(internal::GetInt(path, root, "iterations", &settings->iterations));
    if (root["per_inliers"])
      LINELOC_RETURN_IF_ERROR(internal::GetInt(path, root, "per_inliers", &settings->per_inliers));
    if (root["threshold"])
      LINELOC_RETURN_IF_ERROR(GetDouble(path, root, "threshold", &settings->threshold_px));
    if (root["lamda"])
      LINELOC_RETURN_IF_ERROR(GetDouble(path, root, "lamda", &settings->lamda_rad));
  }
  return ValidateCamera(path, *calibration);
}

Status ReadCameraCalibration(const std::filesystem::path& path, CameraCalibration* calibration) {
  YAML::Node root;
  LINELOC_RETURN_IF_ERROR(internal::LoadYamlFile(path, &root));
  if (root["projection_parameters"]) return ReadPaperSensorYaml(path, calibration, nullptr);
  if (root["intrinsics"]) return ReadKalibrCamera(path, calibration);
  return Status::ParseError(
      path, 0,
      "not a camera file: expected Kalibr keys (intrinsics, resolution, T_BS) "
      "or the paper's (projection_parameters, distortion_parameters)");
}

Status WriteKalibrCamera(const std::filesystem::path& path, const CameraCalibration& calibration) {
  const Camera& c = calibration.camera;
  const Eigen::Matrix4d t = calibration.body_from_cam.Matrix();
  std::string out =
      "%YAML:1.0\nsensor_type: camera\ncomment: written by lineloc\nT_BS:\n  cols: 4\n  rows: 4\n  "
      "data: [";
  char buffer[128];
  for (int i = 0; i < 16; ++i) {
    std::snprintf(buffer, sizeof(buffer), "%s%.12g", i ? ", " : "", t(i / 4, i % 4));
    out += buffer;
  }
  std::snprintf(buffer, sizeof(buffer), "]\nresolution: [%d, %d]\ncamera_model: pinhole\n", c.width,
                c.height);
  out += buffer;
  std::snprintf(buffer, sizeof(buffer), "intrinsics: [%.12g, %.12g, %.12g, %.12g]\n", c.fx, c.fy,
                c.cx, c.cy);
  out += buffer;
  out += std::string("distortion_model: ") + DistortionModelName(c.distortion) + "\n";
  std::snprintf(buffer, sizeof(buffer), "distortion_coefficients: [%.12g, %.12g, %.12g, %.12g]\n",
                c.coeffs[0], c.coeffs[1], c.coeffs[2], c.coeffs[3]);
  out += buffer;
  return WriteFileAtomic(path, out);
}

}  // namespace lineloc::core
