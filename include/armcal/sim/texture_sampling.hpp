// armcal/sim/texture_sampling.hpp — how a pixel's grey level is taken from the printed texture.
//
// The renderer traces rays through each pixel into the target plane (renderer.hpp, step 1) and
// asks the texture for the reflectance there. How many rays, and from what kind of texture, is the
// image-formation choice a different renderer makes differently:
//
//   • kAdaptiveArea (the default, armcal's own): area integration over the pixel's footprint. A
//     pixel whose 4 footprint corners and centre agree takes the centre's value; any other is
//     supersampled on a sheared N×N grid (N = RenderOptions::edge_samples; N² distinct offsets
//     per axis, an axis-aligned edge is placed to 1/N² px).
//   • kGridArea: the same area integration with a plain N×N grid (what most ray tracers' box
//     anti-aliasing does): an axis-aligned edge is placed to 1/N px only.
//   • kPoint: one ray through the pixel centre, no anti-aliasing (a pinhole ray caster): every
//     pixel is either ink or paper, edges are staircases.
//
// Independently of the rays, the texture itself may be a raster instead of the exact analytic
// one (RenderOptions::raster_texel_m > 0): RasterTexture resamples the printed target onto square
// texels of that size (each texel the mean reflectance over its square: 16×16 samples where its
// corners and centre differ) and is read
// with bilinear interpolation — what a GPU renderer does with a texture image of the marker map
// (magnification filter linear). Bilinear reading of area-mean texels keeps each edge's integral,
// so the edge is in the right place on average but softened by about one texel.
//
//   armcal::RenderOptions opt;
//   opt.sampling = armcal::TextureSampling::kPoint;
//   opt.raster_texel_m = 1e-4;   // a 0.1-mm texel (10 texels per mm)
#pragma once

#include <string>
#include <vector>

#include "armcal/sim/planar_texture.hpp"

namespace armcal {

/// Which rays a pixel's value is taken from (see the header's comment).
enum class TextureSampling {
  kAdaptiveArea,  ///< Area integration, sheared N×N grid in pixels that straddle an edge (default).
  kGridArea,      ///< Area integration, plain N×N grid in pixels that straddle an edge.
  kPoint,         ///< A single ray through the pixel centre.
};

/// "area", "grid" or "point".
std::string toString(TextureSampling sampling);
/// Parses the names toString gives; InputError naming `what` otherwise.
TextureSampling parseTextureSampling(const std::string& name, const std::string& what);

/// A texture resampled onto square texels and read back with bilinear interpolation.
class RasterTexture : public PlanarTexture {
 public:
  /// Rasterises `source` over its bounds() with texels of `texel_m` metres (each texel the mean of
  /// the source over it: 16×16 samples where its corners and centre differ); rows run on `threads` workers (0 = defaultThreadCount()). Throws
  /// InputError when texel_m is not positive or the raster would exceed 100 million texels.
  RasterTexture(const PlanarTexture& source, double texel_m, int threads = 0);
  /// Bilinear interpolation between the texel centres (clamped at the sheet's border).
  double reflectance(double x, double y) const override;
  PlaneBounds bounds() const override { return bounds_; }
  int cols() const { return cols_; }  ///< Texels along x.
  int rows() const { return rows_; }  ///< Texels along y.

 private:
  PlaneBounds bounds_;
  double texel_;
  int cols_ = 0, rows_ = 0;
  std::vector<float> texels_;
};

}  // namespace armcal
