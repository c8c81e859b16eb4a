// armcal/sim/planar_texture.hpp — what the renderer draws: a flat printed target, described
// analytically in its own plane so that edges are exact and ground truth needs no rasterisation.
//
// A texture lives in the z = 0 plane of its frame (`target` for calibration boards, `map` for
// marker maps; docs/conventions.md). The renderer intersects each pixel's rays with that plane and
// asks the texture for the printed reflectance there.
//
//   class Disc : public armcal::PlanarTexture {
//     double reflectance(double x, double y) const override { return x*x + y*y < 1e-4 ? 0.0 : 1.0; }
//     armcal::PlaneBounds bounds() const override { return {-0.02, -0.02, 0.02, 0.02}; }
//   };
#pragma once

namespace armcal {

/// Axis-aligned rectangle in the texture plane, metres.
struct PlaneBounds {
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
};

/// A printed planar target: reflectance in [0, 1] (0 = black ink, 1 = white paper) at every point
/// of its plane. Implementations must be thread-safe for concurrent const calls.
class PlanarTexture {
 public:
  virtual ~PlanarTexture() = default;
  /// Reflectance at (x, y) metres in the texture's frame (z = 0 plane). Points outside bounds()
  /// are not asked for; the renderer shows its background there.
  virtual double reflectance(double x, double y) const = 0;
  /// The printed sheet's extent (including its white margin), metres.
  virtual PlaneBounds bounds() const = 0;
};

}  // namespace armcal
