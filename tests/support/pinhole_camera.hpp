// A distortion-free camera with the principal point at the image centre, for renderer tests whose
// expected values are closed-form in the pixel grid.
#pragma once

#include "armcal/camera/camera_model.hpp"

namespace armcal::test {

/// w × h px, fx = fy = f px, (cx, cy) = ((w − 1)/2, (h − 1)/2), no distortion.
inline CameraModel pinholeCamera(int w, int h, double f) {
  CameraModel c;
  c.width = w;
  c.height = h;
  c.fx = c.fy = f;
  c.cx = (w - 1) / 2.0;
  c.cy = (h - 1) / 2.0;
  return c;
}

}  // namespace armcal::test
