// Links the installed lineloc::render: the OpenCV-to-GL clip mapping of a pinhole camera must put
// the principal point at the centre of the viewport.
#include <lineloc/render/view.h>

#include <cmath>
#include <cstdio>

int main() {
  lineloc::render::Intrinsics intrinsics;
  intrinsics.fx = intrinsics.fy = 100;
  intrinsics.width = 201;
  intrinsics.height = 101;
  intrinsics.cx = 100;
  intrinsics.cy = 50;
  const Eigen::Matrix4d clip = lineloc::render::GlClipFromCvCam(intrinsics, 0.1, 10.0);
  const Eigen::Vector4d p = clip * Eigen::Vector4d(0, 0, 1, 1);
  const double x_ndc = p.x() / p.w(), y_ndc = p.y() / p.w();
  std::printf("principal point in NDC: %.6f %.6f\n", x_ndc, y_ndc);
  return std::abs(x_ndc) < 1e-9 && std::abs(y_ndc) < 1e-9 ? 0 : 1;
}
