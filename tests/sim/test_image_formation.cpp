// Image-formation models (armcal/sim/psf.hpp, shot_noise.hpp, sensor_response.hpp, vignetting.hpp,
// color_filter.hpp, jpeg_compression.hpp, texture_sampling.hpp, the whole-image shift) against
// independent truth: analytic moments of the PSFs, the Poisson variance law, closed-form grey levels,
// an edge's position from the row integral (an estimator that does not use the renderer's geometry).
#include <gtest/gtest.h>

#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/sim/render_truth.hpp"
#include "armcal/sim/renderer.hpp"
#include "support/pinhole_camera.hpp"

using namespace armcal;

namespace {

// Reflectance 0 for x < edge, 1 elsewhere, over a 2 × 2 m sheet.
class Step : public PlanarTexture {
 public:
  explicit Step(double edge) : edge_(edge) {}
  double reflectance(double x, double) const override { return x < edge_ ? 0.0 : 1.0; }
  PlaneBounds bounds() const override { return {-1, -1, 1, 1}; }

 private:
  double edge_;
};

class Uniform : public PlanarTexture {
 public:
  double reflectance(double, double) const override { return 1.0; }
  PlaneBounds bounds() const override { return {-5, -5, 5, 5}; }
};

Pose frontal(double z) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(0, 0, z);
  return p;
}

struct Moments {
  double sum = 0, mu = 0, mv = 0, uu = 0, vv = 0, uv = 0;
};

// A kernel of unit mass centred on its middle element (to `tol` in the first moments).
void expectUnitCentred(const Moments& m, double tol, const std::string& what) {
  EXPECT_NEAR(m.sum, 1, 1e-12) << what;
  EXPECT_NEAR(m.mu, 0, tol) << what;
  EXPECT_NEAR(m.mv, 0, tol) << what;
}

Moments moments(const cv::Mat1d& k) {
  Moments m;
  const int r = k.rows / 2;
  for (int i = 0; i < k.rows; ++i)
    for (int j = 0; j < k.cols; ++j) {
      const double w = k(i, j), u = j - r, v = i - r;
      m.sum += w;
      m.mu += w * u;
      m.mv += w * v;
      m.uu += w * u * u;
      m.vv += w * v * v;
      m.uv += w * u * v;
    }
  return m;
}

// Edge column of each row from the integral of the darkness (1 − (g − lo)/(hi − lo)) along the row:
// for a step at e the integral over pixels 0..w−1 is e + 0.5 (pixel u covers [u − 0.5, u + 0.5]).
double meanEdgeColumn(const cv::Mat& img, double lo, double hi, int v0, int v1) {
  double sum = 0;
  for (int v = v0; v < v1; ++v) {
    double dark = 0;
    for (int u = 0; u < img.cols; ++u) dark += 1.0 - (img.at<uchar>(v, u) - lo) / (hi - lo);
    sum += dark - 0.5;
  }
  return sum / (v1 - v0);
}

}  // namespace

TEST(Psf, KernelsSumToOneAreCentredAndHaveTheAnalyticSecondMoment) {
  for (double sigma : {0.8, 1.2, 2.5}) {
    PointSpreadFunction p;
    p.kind = PsfKind::kGaussian;
    p.sigma_px = sigma;
    const Moments m = moments(psfKernel(p));
    expectUnitCentred(m, 1e-12, "gaussian");
    // A sampled Gaussian truncated at 4σ: its second moment is σ² to well under 1 %.
    EXPECT_NEAR(m.uu, sigma * sigma, 0.01 * sigma * sigma) << sigma;
    EXPECT_NEAR(m.vv, sigma * sigma, 0.01 * sigma * sigma) << sigma;
    EXPECT_NEAR(m.uv, 0, 1e-12);
  }
  // Pixel-integrated kernels (k_ij = the PSF's mass inside pixel (i, j)): their second moment is
  // E[round(X)²] for X distributed as the PSF, computed here by an independent polar / line
  // quadrature; and it is the continuous moment (r²/4, L²/12) to within the binning's share.
  auto rnd = [](double x) { return std::floor(x + 0.5); };
  for (double r : {1.5, 3.0, 6.0}) {
    PointSpreadFunction p;
    p.kind = PsfKind::kDisk;
    p.radius_px = r;
    const Moments m = moments(psfKernel(p));
    expectUnitCentred(m, 1e-12, "disk");
    double num = 0, den = 0;
    const int nr = 1500, nt = 1500;
    for (int i = 0; i < nr; ++i) {
      const double rho = (i + 0.5) / nr * r;
      for (int j = 0; j < nt; ++j) {
        const double th = (j + 0.5) / nt * 2 * M_PI;
        const double x = rnd(rho * std::cos(th));
        num += rho * x * x;
        den += rho;
      }
    }
    EXPECT_NEAR(m.uu, num / den, 0.0005 * r * r + 0.003) << r;
    EXPECT_NEAR(m.vv, num / den, 0.0005 * r * r + 0.003) << r;
    EXPECT_NEAR(m.uu, r * r / 4, 0.25) << r;
  }
  for (double len : {3.0, 7.5, 20.0}) {
    for (double deg : {0.0, 30.0, 90.0, 135.0}) {
      PointSpreadFunction p;
      p.kind = PsfKind::kMotion;
      p.length_px = len;
      p.angle_rad = deg * M_PI / 180;
      const Moments m = moments(psfKernel(p));
      expectUnitCentred(m, 1e-3, "motion");
      const double c = std::cos(p.angle_rad), s = std::sin(p.angle_rad);
      double uu = 0, vv = 0;
      const int n = 200000;
      for (int i = 0; i < n; ++i) {
        const double t = ((i + 0.25) / n - 0.5) * len;  // offset from the kernel's own sample points
        uu += rnd(t * c) * rnd(t * c);
        vv += rnd(t * s) * rnd(t * s);
      }
      EXPECT_NEAR(m.uu, uu / n, 0.0005 * len * len + 0.003) << len << " " << deg;
      EXPECT_NEAR(m.vv, vv / n, 0.0005 * len * len + 0.003) << len << " " << deg;
      const double along = c * c * m.uu + 2 * c * s * m.uv + s * s * m.vv;
      EXPECT_NEAR(along, len * len / 12, 0.5) << len << " " << deg;
    }
  }
}

TEST(Psf, ApplyPsfHasTheKernelAsImpulseResponse) {
  for (PsfKind kind : {PsfKind::kGaussian, PsfKind::kDisk, PsfKind::kMotion}) {
    PointSpreadFunction p;
    p.kind = kind;
    p.sigma_px = 1.3;
    p.radius_px = 2.2;
    p.length_px = 6;
    p.angle_rad = 0.4;
    const cv::Mat1d k = psfKernel(p);
    cv::Mat1f img = cv::Mat1f::zeros(41, 41);
    img(20, 20) = 1;
    applyPsf(img, p, cv::Rect(20, 20, 1, 1));
    const int r = k.rows / 2;
    double worst = 0;
    for (int i = 0; i < k.rows; ++i)
      for (int j = 0; j < k.cols; ++j) worst = std::max(worst, std::abs(img(20 - r + i, 20 - r + j) - k(i, j)));
    EXPECT_LT(worst, 1e-6) << toString(kind);
  }
  PointSpreadFunction bad;
  bad.kind = PsfKind::kDisk;
  EXPECT_THROW(psfKernel(bad), InputError);
  EXPECT_THROW(parsePsfKind("box", "--psf"), InputError);
}

TEST(ShotNoise, VarianceIsGainTimesMeanPlusReadNoise) {
  const double gain = 0.05, read_e = 6;
  for (double level : {20.0, 100.0, 220.0}) {
    cv::Mat1f img(400, 400, static_cast<float>(level));
    ShotNoise n;
    n.gain = gain;
    n.read_noise_e = read_e;
    addShotNoise(img, n, 7, 2);
    cv::Scalar mean, sd;
    cv::meanStdDev(img, mean, sd);
    const double expected_var = gain * level + gain * gain * read_e * read_e;
    const double count = img.total();
    EXPECT_NEAR(mean[0], level, 4 * std::sqrt(expected_var / count)) << level;
    EXPECT_NEAR(sd[0] * sd[0], expected_var, 0.03 * expected_var) << level;  // SE of a variance: √(2/n) = 0.35 %
  }
  // Same seed, any thread count: the same image.
  cv::Mat1f a(64, 64, 100.f), b(64, 64, 100.f);
  ShotNoise n;
  n.gain = 0.1;
  addShotNoise(a, n, 3, 1);
  addShotNoise(b, n, 3, 3);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  n.gain = -1;
  EXPECT_THROW(addShotNoise(a, n, 3), InputError);
}

TEST(SensorResponse, RenderedLevelsFollowTheCurve) {
  const CameraModel cam = test::pinholeCamera(40, 30, 100);
  RenderOptions o;
  o.response.gamma = 2.2;
  o.response.gain = 0.9;
  o.response.offset = 8;
  o.response.saturation = 200;
  o.black_level = 10;
  o.white_level = 160;
  const Step step(0);
  const cv::Mat img = renderPlanarTarget(cam, step, frontal(1), o);
  auto curve = [](double e) { return std::min(200.0, 8 + 0.9 * 255 * std::pow(e / 255, 1 / 2.2)); };
  EXPECT_NEAR(img.at<uchar>(15, 2), std::round(curve(10)), 0.5);
  EXPECT_NEAR(img.at<uchar>(15, 37), std::round(curve(160)), 0.5);
  o.white_level = 250;  // clipped by the saturation
  EXPECT_EQ(renderPlanarTarget(cam, step, frontal(1), o).at<uchar>(15, 37), 200);
}

TEST(Vignetting, CornersGetOneMinusStrengthOfTheCentre) {
  const CameraModel cam = test::pinholeCamera(81, 61, 60);
  RenderOptions o;
  o.white_level = 200;
  o.vignetting.strength = 0.4;
  const Uniform paper;
  const cv::Mat img = renderPlanarTarget(cam, paper, frontal(1), o);
  EXPECT_EQ(img.at<uchar>(30, 40), 200);
  // Pixel (0, 0) is at distance √(40² + 30²) of the farthest corner's √(40.5² + 30.5²).
  const double r2 = (40.0 * 40 + 30 * 30) / (40.5 * 40.5 + 30.5 * 30.5);
  EXPECT_NEAR(img.at<uchar>(0, 0), 200 * (1 - 0.4 * r2), 0.5);
}

TEST(ColorFilter, PatternMatchesOpenCvAndWhiteBalanceRestoresGrey) {
  for (BayerPattern p : {BayerPattern::kRGGB, BayerPattern::kBGGR, BayerPattern::kGRBG, BayerPattern::kGBRG}) {
    for (Demosaic d : {Demosaic::kBilinear, Demosaic::kVng, Demosaic::kEdgeAware}) {
      ColorFilter cfa;
      cfa.pattern = p;
      cfa.demosaic = d;
      cfa.gains = {0.5, 1.0, 0.8};
      cv::Mat1f lin(32, 32, 200.f);
      applyBayerMosaic(lin, cfa);
      cv::Mat mosaic;
      lin.convertTo(mosaic, CV_8U);
      // A flat grey field: the demosaic sees each channel constant; white balance must give the
      // grey back — only if the pattern told to OpenCV is the one the mosaic was made with.
      const cv::Mat grey = demosaicToGrey(mosaic, cfa);
      double worst = 0;
      for (int v = 4; v < 28; ++v)
        for (int u = 4; u < 28; ++u) worst = std::max(worst, std::abs(grey.at<uchar>(v, u) - 200.0));
      EXPECT_LE(worst, 1.0) << toString(p) << " " << toString(d);
    }
  }
  ColorFilter cfa;
  cfa.pattern = BayerPattern::kRGGB;
  EXPECT_EQ(cfa.channelAt(0, 0), 0);
  EXPECT_EQ(cfa.channelAt(1, 0), 1);
  EXPECT_EQ(cfa.channelAt(0, 1), 1);
  EXPECT_EQ(cfa.channelAt(1, 1), 2);
  EXPECT_THROW(parseBayerPattern("rgbg", "--bayer"), InputError);
}

TEST(ColorFilter, DemosaicKeepsEdgesInPlace) {
  // A blurred edge at a non-integer position, vertical then horizontal (a transposed render), through
  // each pattern and demosaic: the row (column) integral of the darkness finds the edge where the
  // monochrome render has it. (OpenCV before 4.12 shifts its VNG output down by 2 rows — opencv
  // issue 27225; color_filter.cpp moves it back.)
  const CameraModel cam = test::pinholeCamera(64, 64, 400);
  RenderOptions o;
  o.blur_sigma_px = 1.0;
  const Step step(0.0043);
  const cv::Mat mono = renderPlanarTarget(cam, step, frontal(1), o);
  const double lo = 25, hi = 225;
  const double e_mono = meanEdgeColumn(mono, lo, hi, 8, 56);
  for (BayerPattern p : {BayerPattern::kRGGB, BayerPattern::kGBRG}) {
    for (Demosaic d : {Demosaic::kBilinear, Demosaic::kVng, Demosaic::kEdgeAware}) {
      o.bayer.pattern = p;
      o.bayer.demosaic = d;
      const cv::Mat colour = renderPlanarTarget(cam, step, frontal(1), o);
      EXPECT_NEAR(meanEdgeColumn(colour, lo, hi, 8, 56), e_mono, 0.05) << toString(p) << " " << toString(d);
      // Horizontal edge: demosaic the transposed mono render's mosaic.
      cv::Mat1f lin;
      cv::Mat(mono.t()).convertTo(lin, CV_32F);
      applyBayerMosaic(lin, o.bayer);
      cv::Mat mosaic;
      lin.convertTo(mosaic, CV_8U);
      const cv::Mat rows = demosaicToGrey(mosaic, o.bayer).t();
      EXPECT_NEAR(meanEdgeColumn(rows, lo, hi, 8, 56), e_mono, 0.05)
          << "horizontal edge " << toString(p) << " " << toString(d);
    }
  }
}

TEST(Jpeg, RoundTripCompressesEdgesAndIsDeterministic) {
  const CameraModel cam = test::pinholeCamera(96, 64, 200);
  RenderOptions o;
  o.blur_sigma_px = 0.8;
  const Step step(0.0123);
  const cv::Mat plain = renderPlanarTarget(cam, step, frontal(1), o);
  o.jpeg.quality = 75;
  const cv::Mat q75 = renderPlanarTarget(cam, step, frontal(1), o);
  o.jpeg.quality = 98;
  const cv::Mat q98 = renderPlanarTarget(cam, step, frontal(1), o);
  EXPECT_GT(cv::norm(plain, q75, cv::NORM_L1), cv::norm(plain, q98, cv::NORM_L1));
  EXPECT_GT(cv::norm(plain, q75, cv::NORM_INF), 0);
  EXPECT_LE(cv::norm(plain, q98, cv::NORM_INF), 6);
  EXPECT_EQ(cv::norm(q98, renderPlanarTarget(cam, step, frontal(1), o), cv::NORM_INF), 0);
  JpegCompression bad;
  bad.quality = 101;
  EXPECT_THROW(jpegRoundTrip(plain, bad), InputError);
}

TEST(ImageShift, MovesAnEdgeByTheAskedAmount) {
  // A vertical edge at a non-integer column; its position is measured by the row integral of the
  // darkness (independent of the renderer's ray geometry) with and without the shift.
  const CameraModel cam = test::pinholeCamera(64, 24, 400);
  RenderOptions o;
  o.black_level = 0;
  o.white_level = 255;
  const Step step(0.0031);
  const double e0 = meanEdgeColumn(renderPlanarTarget(cam, step, frontal(1), o), 0, 255, 2, 22);
  EXPECT_NEAR(e0, cam.cx + 0.0031 * cam.fx, 0.01);
  for (double du : {-0.73, 0.25, 0.5, 1.37}) {
    o.shift_u_px = du;
    o.shift_v_px = 0.4;
    const double e = meanEdgeColumn(renderPlanarTarget(cam, step, frontal(1), o), 0, 255, 2, 22);
    EXPECT_NEAR(e - e0, du, 0.01) << du;
    // The truth follows: renderedCamera projects the edge's points shifted by the same amount.
    const Eigen::Vector2d q0 = cam.project(Eigen::Vector3d(0.0031, 0, 1));
    const Eigen::Vector2d q = renderedCamera(cam, o).project(Eigen::Vector3d(0.0031, 0, 1));
    EXPECT_NEAR(q.x() - q0.x(), du, 1e-12);
    EXPECT_NEAR(q.y() - q0.y(), 0.4, 1e-12);
  }
  o.shift_u_px = 11;
  std::string why;
  EXPECT_FALSE(o.isValid(&why));
}

TEST(TextureSampling, PointGridAndRasterSamplingDoWhatTheySay) {
  const CameraModel cam = test::pinholeCamera(64, 24, 400);
  RenderOptions o;
  o.black_level = 0;
  o.white_level = 255;
  const double edge_px = 30.3;  // column of the edge
  const Step step((edge_px - cam.cx) / cam.fx);
  // Point sampling: every pixel is ink or paper; the edge falls between columns 30 and 31.
  o.sampling = TextureSampling::kPoint;
  const cv::Mat pt = renderPlanarTarget(cam, step, frontal(1), o);
  EXPECT_EQ(pt.at<uchar>(10, 30), 0);
  EXPECT_EQ(pt.at<uchar>(10, 31), 255);
  // Plain N×N grid: the edge pixel holds the fraction of the N sample columns right of the edge.
  o.sampling = TextureSampling::kGridArea;
  o.edge_samples = 8;
  const cv::Mat grid = renderPlanarTarget(cam, step, frontal(1), o);
  int right = 0;
  for (int i = 0; i < 8; ++i) right += 30 + (i + 0.5) / 8 - 0.5 > edge_px;
  EXPECT_NEAR(grid.at<uchar>(10, 30), 255.0 * right / 8, 0.5);
  // A raster texture read bilinearly keeps each edge's integral: the row integral finds the edge.
  o.sampling = TextureSampling::kAdaptiveArea;
  o.edge_samples = 16;
  o.raster_texel_m = 0.6 / cam.fx;  // 0.6 px per texel
  const cv::Mat ras = renderPlanarTarget(cam, step, frontal(1), o);
  EXPECT_NEAR(meanEdgeColumn(ras, 0, 255, 2, 22), edge_px, 0.02);
  EXPECT_THROW(RasterTexture(step, 1e-7), InputError);  // 4·10¹⁴ texels
  EXPECT_THROW(parseTextureSampling("bilinear", "--sampling"), InputError);
}

TEST(RenderTruth, ImageFormationRoundTripsThroughTheJsonFile) {
  const CameraModel cam = test::pinholeCamera(64, 48, 300);
  RenderTruth t = computeRenderTruth(cam, frontal(1), {Eigen::Vector3d(0.01, 0.02, 0)});
  t.options.sampling = TextureSampling::kPoint;
  t.options.raster_texel_m = 2e-4;
  t.options.psf.kind = PsfKind::kMotion;
  t.options.psf.length_px = 4;
  t.options.psf.angle_rad = 0.3;
  t.options.vignetting.strength = 0.2;
  t.options.bayer.pattern = BayerPattern::kGBRG;
  t.options.bayer.demosaic = Demosaic::kVng;
  t.options.shot_noise.gain = 0.04;
  t.options.shot_noise.read_noise_e = 3;
  t.options.response.gamma = 2.2;
  t.options.response.saturation = 240;
  t.options.jpeg.quality = 90;
  t.options.shift_u_px = 0.25;
  t.options.shift_v_px = -0.5;
  const auto path = std::filesystem::path(::testing::TempDir()) / "image_formation_truth.json";
  writeRenderTruth(path, t, Overwrite::kAllow);
  const RenderTruth back = readRenderTruth(path);
  const RenderOptions& b = back.options;
  EXPECT_EQ(b.sampling, TextureSampling::kPoint);
  EXPECT_EQ(b.raster_texel_m, 2e-4);
  EXPECT_EQ(b.psf.kind, PsfKind::kMotion);
  EXPECT_EQ(b.psf.length_px, 4);
  EXPECT_EQ(b.psf.angle_rad, 0.3);
  EXPECT_EQ(b.vignetting.strength, 0.2);
  EXPECT_EQ(b.bayer.pattern, BayerPattern::kGBRG);
  EXPECT_EQ(b.bayer.demosaic, Demosaic::kVng);
  EXPECT_EQ(b.shot_noise.gain, 0.04);
  EXPECT_EQ(b.shot_noise.read_noise_e, 3);
  EXPECT_EQ(b.response.gamma, 2.2);
  EXPECT_EQ(b.response.saturation, 240);
  EXPECT_EQ(b.jpeg.quality, 90);
  EXPECT_EQ(b.shift_u_px, 0.25);
  EXPECT_EQ(b.shift_v_px, -0.5);
}
