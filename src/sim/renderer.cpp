#include "armcal/sim/renderer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "armcal/core/error.hpp"
#include "armcal/core/parallel.hpp"

namespace armcal {

bool RenderOptions::isValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  auto level = [](double v) { return std::isfinite(v) && v >= 0 && v <= 255; };
  if (!level(black_level)) return fail("black_level must be in 0..255");
  if (!level(white_level)) return fail("white_level must be in 0..255");
  if (!level(background)) return fail("background must be in 0..255");
  if (!(blur_sigma_px >= 0) || !std::isfinite(blur_sigma_px)) return fail("blur_sigma_px must be >= 0");
  if (!(noise_sigma >= 0) || !std::isfinite(noise_sigma)) return fail("noise_sigma must be >= 0");
  if (edge_samples < 1 || edge_samples > 64) return fail("edge_samples must be in 1..64");
  if (threads < 0) return fail("threads must be >= 0");
  if (!std::isfinite(raster_texel_m) || raster_texel_m < 0 || raster_texel_m > 1)
    return fail("raster_texel_m must be in 0..1 m (0 = the exact texture)");
  for (double s : {shift_u_px, shift_v_px})
    if (!std::isfinite(s) || std::abs(s) > 10) return fail("shift_u_px and shift_v_px must be in -10..10 px");
  return psf.isValid(error) && vignetting.isValid(error) && bayer.isValid(error) && shot_noise.isValid(error) &&
         response.isValid(error) && jpeg.isValid(error);
}

bool RenderOptions::isPlain() const {
  return sampling == TextureSampling::kAdaptiveArea && raster_texel_m == 0 && psf.kind == PsfKind::kNone &&
         vignetting.strength == 0 && !bayer.enabled() && !shot_noise.enabled() && response.isIdentity() &&
         !jpeg.enabled() && shift_u_px == 0 && shift_v_px == 0;
}

CameraModel renderedCamera(const CameraModel& camera, const RenderOptions& options) {
  CameraModel c = camera;
  c.cx += options.shift_u_px;
  c.cy += options.shift_v_px;
  return c;
}

namespace {

// Largest r² up to which r·radial(r²) increases (the radial distortion is one-to-one there).
// Other models: the radial part alone (tangential and prism terms zeroed) sampled along x.
double monotonicRadius2Sampled(const CameraModel& cam) {
  CameraModel radial = cam;
  if (cam.lens != LensModel::kFisheye) {
    radial.dist[2] = radial.dist[3] = 0;
    for (int i = 8; i < kMaxLensCoefficients; ++i) radial.dist[static_cast<std::size_t>(i)] = 0;
  }
  const bool fisheye = cam.lens == LensModel::kFisheye;
  const int steps = 4000;
  const double step = fisheye ? 1.6e-2 : 1e-3;  // up to r² = 64 (83° off axis) or 4 (63°)
  double prev = 0;
  for (int i = 1; i <= steps; ++i) {
    const double r = std::sqrt(i * step);
    const double rd = radial.projectNormalized(Eigen::Vector2d(r, 0)).x() - cam.cx;
    if (!(rd > prev)) return (i - 1) * step;
    prev = rd;
  }
  return steps * step;
}

double monotonicRadius2(const CameraModel& cam) {
  if (cam.lens != LensModel::kBrown) return monotonicRadius2Sampled(cam);
  const double k1 = cam.dist[0], k2 = cam.dist[1], k3 = cam.dist[4];
  double r2 = 0;
  for (int i = 1; i <= 4000; ++i) {
    r2 = i * 1e-3;  // up to r² = 4 (about 63° off axis)
    // d/dr [r (1 + k1 r² + k2 r⁴ + k3 r⁶)] = 1 + 3 k1 r² + 5 k2 r⁴ + 7 k3 r⁶
    const double d = 1 + r2 * (3 * k1 + r2 * (5 * k2 + r2 * 7 * k3));
    if (d <= 0) return (i - 1) * 1e-3;
  }
  return r2;
}

}  // namespace

cv::Rect renderRegion(const CameraModel& cam, const PlanarTexture& texture, const Pose& cam_T_target) {
  const cv::Rect full(0, 0, cam.width, cam.height);
  const PlaneBounds b = texture.bounds();
  const double r2_max = monotonicRadius2(cam);
  constexpr int kPerEdge = 64;
  double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
  for (int e = 0; e < 4; ++e) {
    for (int i = 0; i < kPerEdge; ++i) {
      const double s = static_cast<double>(i) / kPerEdge;
      Eigen::Vector3d target_p;
      switch (e) {
        case 0:
          target_p = {b.min_x + s * (b.max_x - b.min_x), b.min_y, 0};
          break;
        case 1:
          target_p = {b.max_x, b.min_y + s * (b.max_y - b.min_y), 0};
          break;
        case 2:
          target_p = {b.max_x - s * (b.max_x - b.min_x), b.max_y, 0};
          break;
        default:
          target_p = {b.min_x, b.max_y - s * (b.max_y - b.min_y), 0};
          break;
      }
      const Eigen::Vector3d cam_p = cam_T_target * target_p;
      if (cam_p.z() <= 1e-9) return full;
      const double x = cam_p.x() / cam_p.z(), y = cam_p.y() / cam_p.z();
      if (x * x + y * y > r2_max) return full;
      const Eigen::Vector2d q = cam.project(cam_p);
      u0 = std::min(u0, q.x());
      u1 = std::max(u1, q.x());
      v0 = std::min(v0, q.y());
      v1 = std::max(v1, q.y());
    }
  }
  // Margin: the outline is sampled (curved edges bulge between samples) and pixels are areas.
  const double pad = 3 + 0.02 * std::max(u1 - u0, v1 - v0) / kPerEdge;
  const int x0 = static_cast<int>(std::floor(u0 - pad)), x1 = static_cast<int>(std::ceil(u1 + pad)) + 1;
  const int y0 = static_cast<int>(std::floor(v0 - pad)), y1 = static_cast<int>(std::ceil(v1 + pad)) + 1;
  const cv::Rect box(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0));
  return box & full;
}

namespace {

// The optics and sensor after the geometry (shared by renderPlanarTarget and renderPlanarScene):
// blur, PSF, vignetting, mosaic, noise, response, 8 bits, demosaic, JPEG.
cv::Mat finishImage(cv::Mat1f& img, const cv::Rect& region, const CameraModel& cam, const RenderOptions& opt) {
  // Outside `region` the image is uniform background, so blurring the region plus the kernel's
  // radius (replicated at the image edge, like a sensor that continues past its border) equals a
  // full blur.
  if (opt.blur_sigma_px > 0) {
    PointSpreadFunction gaussian;
    gaussian.kind = PsfKind::kGaussian;
    gaussian.sigma_px = opt.blur_sigma_px;
    applyPsf(img, gaussian, region);
  }
  applyPsf(img, opt.psf, region);
  applyVignetting(img, opt.vignetting, cam.cx, cam.cy);
  applyBayerMosaic(img, opt.bayer);
  addShotNoise(img, opt.shot_noise, opt.noise_seed, opt.threads);
  if (opt.noise_sigma > 0) {
    cv::Mat1f noise(img.size());
    cv::RNG rng(opt.noise_seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, opt.noise_sigma);
    img += noise;
  }
  applySensorResponse(img, opt.response);
  cv::Mat out;
  img.convertTo(out, CV_8U);  // rounds to nearest and saturates to 0..255
  if (opt.bayer.enabled()) out = demosaicToGrey(out, opt.bayer);
  if (opt.jpeg.enabled()) out = jpegRoundTrip(out, opt.jpeg);
  return out;
}

}  // namespace

namespace {

// The checks both renderers start with.
void checkRenderInputs(const CameraModel& camera, const RenderOptions& opt) {
  std::string why;
  if (!opt.isValid(&why)) throw InputError("render options: " + why);
  camera.validate("render camera");
}

// A plane z = 0 of a frame seen from the camera: normalised image coordinates (x, y, 1) ∝
// [r1 r2 t]·(X, Y, 1) for plane points (X, Y, 0), so (X, Y, 1)·w = Hinv·(x, y, 1) with
// w = 1/z_cam: positive when the plane point is in front.
struct PlaneHomography {
  Eigen::Matrix3d Hinv = Eigen::Matrix3d::Zero();
  bool invertible = false;  // false when the camera centre lies in the plane
};

PlaneHomography planeHomography(const Pose& cam_T_plane) {
  Eigen::Matrix3d H;
  H.col(0) = cam_T_plane.linear().col(0);
  H.col(1) = cam_T_plane.linear().col(1);
  H.col(2) = cam_T_plane.translation();
  const double detH = H.determinant();
  PlaneHomography p;
  p.invertible = std::abs(detH) > 1e-15;
  if (p.invertible) p.Hinv = H.inverse();
  return p;
}

// A pixel's ray: the pixel, its undistorted normalised coordinates and the inverse of the
// distortion Jacobian there.
struct PixelRay {
  int u, v;
  Eigen::Vector2d xy;
  Eigen::Matrix2d Dinv;
};

// A plane point hit by a pixel's ray: plane coordinates, w = 1/z_cam (larger is nearer) and the
// Jacobian M of pixel → plane (distortion + perspective, exact at the pixel centre).
struct Hit {
  double X, Y, w;
  Eigen::Matrix2d M;
  /// The plane point seen at pixel offset (du, dv) from the pixel centre, to first order.
  double xAt(double du, double dv) const { return X + M(0, 0) * du + M(0, 1) * dv; }
  double yAt(double du, double dv) const { return Y + M(1, 0) * du + M(1, 1) * dv; }
};

// Where the ray meets the plane of `Hinv`; false when it meets it behind the camera, or never.
bool hitPlane(const Eigen::Matrix3d& Hinv, const PixelRay& ray, double inv_fx, double inv_fy, Hit& hit) {
  const double x = ray.xy.x(), y = ray.xy.y();
  const double w = Hinv(2, 0) * x + Hinv(2, 1) * y + Hinv(2, 2);
  if (!(w > 0)) return false;
  const double X = (Hinv(0, 0) * x + Hinv(0, 1) * y + Hinv(0, 2)) / w;
  const double Y = (Hinv(1, 0) * x + Hinv(1, 1) * y + Hinv(1, 2)) / w;
  // Jacobian pixel → plane: ∂(X, Y)/∂(x, y) of the homography times the inverse distortion
  // Jacobian times diag(1/fx, 1/fy).
  Eigen::Matrix2d A;
  A << (Hinv(0, 0) - X * Hinv(2, 0)) / w, (Hinv(0, 1) - X * Hinv(2, 1)) / w, (Hinv(1, 0) - Y * Hinv(2, 0)) / w,
      (Hinv(1, 1) - Y * Hinv(2, 1)) / w;
  Eigen::Matrix2d M = A * ray.Dinv;
  M.col(0) *= inv_fx;
  M.col(1) *= inv_fy;
  hit = Hit{X, Y, w, M};
  return true;
}

// Shades every pixel of `region`, rows in parallel. Along a row each pixel is unprojected with a
// warm start (the previous pixel's solution plus one pixel step through its Jacobian, so Newton
// typically needs a single iteration). `make_shader()` gives each row its shader, called as
// shader(ray, grey) → bool; a pixel whose ray does not converge or whose shader returns false
// keeps its value.
template <class MakeShader>
void shadeRegion(const CameraModel& cam, const cv::Rect& region, int threads, cv::Mat1f& img,
                 const MakeShader& make_shader) {
  const double inv_fx = 1.0 / cam.fx;
  parallelFor(
      static_cast<std::size_t>(region.height),
      [&](std::size_t row) {
        const int v = region.y + static_cast<int>(row);
        float* out = img.ptr<float>(v);
        auto shade = make_shader();
        bool have_guess = false;
        Eigen::Vector2d guess(0, 0);
        for (int u = region.x; u < region.x + region.width; ++u) {
          const Eigen::Vector2d q(u, v);
          const Unprojection un = have_guess ? cam.unproject(q, guess, 20) : cam.unproject(q);
          if (!un.converged) {
            have_guess = false;
            continue;
          }
          const PixelRay ray{u, v, un.xy, un.jacobian.inverse()};
          guess = un.xy + ray.Dinv.col(0) * inv_fx;
          have_guess = true;
          double grey = 0;
          if (shade(ray, grey)) out[u] = static_cast<float>(grey);
        }
      },
      threads);
}

// The mean of `sample(du, dv)` (grey at a pixel offset from the centre) over the pixel: the
// centre's grey `centre` when the four corners agree with it or N = 1, else an N×N grid —
// sheared (the canonical multi-jittered arrangement: N² distinct x and N² distinct y positions,
// so edges along either pixel axis are resolved to 1/N² of a pixel) or plain (1/N, kGridArea).
template <class Sample>
double pixelMean(double centre, const Sample& sample, int N, bool sheared) {
  const double g00 = sample(-0.5, -0.5), g10 = sample(0.5, -0.5);
  const double g01 = sample(-0.5, 0.5), g11 = sample(0.5, 0.5);
  const double lo = std::min({centre, g00, g10, g01, g11}), hi = std::max({centre, g00, g10, g01, g11});
  if (hi - lo < 1e-9 || N == 1) return centre;
  double sum = 0;
  const double inv_n = 1.0 / N, inv_n2 = 1.0 / (N * N);
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < N; ++i) {
      const double du = sheared ? i * inv_n + (j + 0.5) * inv_n2 - 0.5 : (i + 0.5) * inv_n - 0.5;
      const double dv = sheared ? j * inv_n + (i + 0.5) * inv_n2 - 0.5 : (j + 0.5) * inv_n - 0.5;
      sum += sample(du, dv);
    }
  }
  return sum / (N * N);
}

}  // namespace

cv::Mat renderPlanarTarget(const CameraModel& camera, const PlanarTexture& source, const Pose& cam_T_target,
                           const RenderOptions& opt) {
  checkRenderInputs(camera, opt);
  const CameraModel cam = renderedCamera(camera, opt);
  std::unique_ptr<RasterTexture> raster;
  if (opt.raster_texel_m > 0) raster = std::make_unique<RasterTexture>(source, opt.raster_texel_m, opt.threads);
  const PlanarTexture& texture = raster ? static_cast<const PlanarTexture&>(*raster) : source;
  const bool point = opt.sampling == TextureSampling::kPoint;
  const bool sheared = opt.sampling == TextureSampling::kAdaptiveArea;

  cv::Mat1f img(cam.height, cam.width, static_cast<float>(opt.background));
  const cv::Rect region = renderRegion(cam, texture, cam_T_target);
  const PlaneHomography plane = planeHomography(cam_T_target);
  const PlaneBounds b = texture.bounds();
  const double contrast = opt.white_level - opt.black_level;
  const double inv_fx = 1.0 / cam.fx, inv_fy = 1.0 / cam.fy;

  auto grey = [&](double X, double Y) -> double {
    if (X < b.min_x || X > b.max_x || Y < b.min_y || Y > b.max_y) return opt.background;
    return opt.black_level + contrast * texture.reflectance(X, Y);
  };

  if (!region.empty() && plane.invertible) {
    shadeRegion(cam, region, opt.threads, img, [&] {
      return [&](const PixelRay& ray, double& g) {
        Hit h{};
        if (!hitPlane(plane.Hinv, ray, inv_fx, inv_fy, h)) return false;
        g = grey(h.X, h.Y);
        if (!point) {
          g = pixelMean(
              g, [&](double du, double dv) { return grey(h.xAt(du, dv), h.yAt(du, dv)); }, opt.edge_samples, sheared);
        }
        return true;
      };
    });
  }

  return finishImage(img, region, cam, opt);
}

namespace {

// One plane of a scene as the tracer sees it.
struct TracedPlane {
  const PlanarTexture* texture;
  PlaneBounds b;
  cv::Rect region;
  Eigen::Matrix3d Hinv;  // (X, Y, 1)·w = Hinv·(x, y, 1), w = 1/z_cam
  bool usable;
  bool blank;  // one-sided and seen from behind: background grey, still opaque
};

std::vector<TracedPlane> tracedPlanes(const CameraModel& cam, const std::vector<ScenePlane>& planes) {
  std::vector<TracedPlane> traced;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    if (!planes[k].texture) throw InputError("render scene: plane " + std::to_string(k) + " has no texture");
    const Pose& cam_T_plane = planes[k].cam_T_plane;
    TracedPlane t;
    t.texture = planes[k].texture;
    t.b = t.texture->bounds();
    t.region = renderRegion(cam, *t.texture, cam_T_plane);
    const PlaneHomography h = planeHomography(cam_T_plane);
    t.usable = h.invertible && !t.region.empty();
    t.blank = !planes[k].double_sided && cam_T_plane.inverse().translation().z() < 0;
    t.Hinv = t.usable ? h.Hinv : Eigen::Matrix3d::Zero();
    traced.push_back(t);
  }
  return traced;
}

bool inside(const PlaneBounds& b, double X, double Y) {
  return X >= b.min_x && X <= b.max_x && Y >= b.min_y && Y <= b.max_y;
}

using PlaneHits = std::vector<std::pair<const TracedPlane*, Hit>>;

// The grey seen at pixel offset (du, dv) when several planes lie along a pixel's rays (an
// occlusion, or sheets side by side): the nearest plane that contains the sample, `background`
// when none does. Depth varies across a pixel, so each plane's w is carried to the sample
// linearly (dw = ∂w/∂(plane point) · M · offset).
template <class Grey>
double nearestHitGrey(const PlaneHits& hits, const PixelRay& ray, double du, double dv, double inv_fx, double inv_fy,
                      const Grey& grey, double background) {
  if (hits.size() == 1) return grey(*hits[0].first, hits[0].second.xAt(du, dv), hits[0].second.yAt(du, dv));
  const TracedPlane* best = nullptr;
  double best_w = 0, bx = 0, by = 0;
  for (const auto& [t, h] : hits) {
    const double X = h.xAt(du, dv), Y = h.yAt(du, dv);
    if (!inside(t->b, X, Y)) continue;
    // w is affine in (x, y): w = Hinv.row(2)·(x, y, 1); (x, y) moves by Dinv·diag(1/f)·offset.
    const Eigen::Vector2d dxy = ray.Dinv * Eigen::Vector2d(du * inv_fx, dv * inv_fy);
    const double w = h.w + t->Hinv(2, 0) * dxy.x() + t->Hinv(2, 1) * dxy.y();
    if (!best || w > best_w) {
      best = t;
      best_w = w;
      bx = X;
      by = Y;
    }
  }
  return best ? grey(*best, bx, by) : background;
}

}  // namespace

cv::Mat renderPlanarScene(const CameraModel& camera, const std::vector<ScenePlane>& planes, const RenderOptions& opt) {
  checkRenderInputs(camera, opt);
  if (opt.sampling != TextureSampling::kAdaptiveArea || opt.raster_texel_m > 0) {
    throw InputError("render scene: only the default texture sampling (adaptive area, exact texture) is supported");
  }
  const CameraModel cam = renderedCamera(camera, opt);

  cv::Mat1f img(cam.height, cam.width, static_cast<float>(opt.background));
  const std::vector<TracedPlane> traced = tracedPlanes(cam, planes);
  cv::Rect region;  // union of the planes' regions
  for (const TracedPlane& t : traced)
    if (t.usable) region = region.empty() ? t.region : (region | t.region);
  const double contrast = opt.white_level - opt.black_level;
  const double inv_fx = 1.0 / cam.fx, inv_fy = 1.0 / cam.fy;

  auto grey = [&](const TracedPlane& t, double X, double Y) -> double {
    const PlaneBounds& b = t.b;
    if (t.blank || X < b.min_x || X > b.max_x || Y < b.min_y || Y > b.max_y) return opt.background;
    return opt.black_level + contrast * t.texture->reflectance(X, Y);
  };

  if (!region.empty()) {
    shadeRegion(cam, region, opt.threads, img, [&] {
      return [&, hits = PlaneHits()](const PixelRay& ray, double& g) mutable {
        hits.clear();
        for (const TracedPlane& t : traced) {
          if (!t.usable || !t.region.contains(cv::Point(ray.u, ray.v))) continue;
          Hit h{};
          if (hitPlane(t.Hinv, ray, inv_fx, inv_fy, h)) hits.push_back({&t, h});
        }
        if (hits.empty()) return false;
        auto sample = [&](double du, double dv) {
          return nearestHitGrey(hits, ray, du, dv, inv_fx, inv_fy, grey, opt.background);
        };
        g = pixelMean(sample(0, 0), sample, opt.edge_samples, true);
        return true;
      };
    });
  }

  return finishImage(img, region, cam, opt);
}

}  // namespace armcal
