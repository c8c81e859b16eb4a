#include "image_formation_args.hpp"

#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "option_checks.hpp"

namespace armcal::cli {

void addImageFormationOptions(CLI::App& app, ImageFormationArgs& a) {
  const std::string g = "Image formation (docs/image_formation.md)";
  auto range = [](const NumberRange& r) { return inRange(r); };
  app.add_option("--sampling", a.sampling,
                 "Rays per pixel: area (edge pixels supersampled, sheared grid), grid (plain NxN grid), point (pixel "
                 "centre only)")
      ->check(CLI::IsMember({"area", "grid", "point"}))
      ->capture_default_str()
      ->group(g);
  app.add_option(
         "--raster-texel-mm", a.raster_texel_mm,
         "Read the target from a raster of this texel size (mm, bilinear) instead of the exact texture; 0 = exact")
      ->check(range(NumberRange::between(0, 1000, "mm")))
      ->capture_default_str()
      ->group(g);
  app.add_option("--defocus", a.defocus_px, "Defocus disk PSF of this radius, px (after --blur); 0 = none")
      ->check(range(NumberRange::between(0, 50, "px")))
      ->capture_default_str()
      ->group(g);
  app.add_option("--motion", a.motion,
                 "Linear motion blur: LENGTH (px) ANGLE (deg from +u toward +v), centred on each point")
      ->expected(2)
      ->check(range(NumberRange::between(-360, 360)))
      ->group(g);
  app.add_option("--vignetting", a.vignetting,
                 "Fraction of light lost at the farthest image corner (1 - s*(r/r_max)^2)")
      ->check(range(NumberRange::between(0, 0.95)))
      ->capture_default_str()
      ->group(g);
  app.add_option("--bayer", a.bayer, "Bayer pattern of a colour sensor (then demosaiced and converted to grey)")
      ->check(CLI::IsMember({"none", "rggb", "bggr", "grbg", "gbrg"}))
      ->capture_default_str()
      ->group(g);
  app.add_option("--demosaic", a.demosaic, "OpenCV demosaicing for --bayer: bilinear, vng, ea")
      ->check(CLI::IsMember({"bilinear", "vng", "ea"}))
      ->capture_default_str()
      ->group(g);
  app.add_option("--bayer-gains", a.bayer_gains, "Sensitivity of the R G B sites (white-balanced after the demosaic)")
      ->expected(3)
      ->check(range(NumberRange::between(0.05, 20)))
      ->group(g);
  app.add_option("--shot-gain", a.shot_gain,
                 "Poisson shot noise: conversion gain, grey levels per electron (0 = off; e.g. 0.05)")
      ->check(range(NumberRange::between(0, 10, "grey levels/e-")))
      ->capture_default_str()
      ->group(g);
  app.add_option("--read-noise", a.read_noise_e, "Read noise sigma, electrons (with --shot-gain)")
      ->check(range(NumberRange::between(0, 1e6, "e-")))
      ->capture_default_str()
      ->group(g);
  app.add_option("--gain", a.gain, "Sensor response: gain on the encoded signal")
      ->check(range(NumberRange::positive().upTo(100)))
      ->capture_default_str()
      ->group(g);
  app.add_option("--offset", a.offset, "Sensor response: offset, grey levels")
      ->check(range(NumberRange::between(-255, 255, "grey levels")))
      ->capture_default_str()
      ->group(g);
  app.add_option("--gamma", a.gamma, "Sensor response: encoding gamma, D ~ E^(1/gamma) (2.2 ~ sRGB)")
      ->check(range(NumberRange::between(0.1, 10)))
      ->capture_default_str()
      ->group(g);
  app.add_option("--saturation", a.saturation, "Sensor response: output clips at this grey level")
      ->check(range(NumberRange::between(1, 255, "grey levels")))
      ->capture_default_str()
      ->group(g);
  app.add_option("--jpeg", a.jpeg, "Save as JPEG at this quality and read back (1-100; 0 = PNG as rendered)")
      ->check(range(NumberRange::count(0, 100)))
      ->capture_default_str()
      ->group(g);
  app.add_option("--shift", a.shift, "Shift the whole image by DU DV px (the truth files follow the shift)")
      ->expected(2)
      ->check(range(NumberRange::between(-10, 10, "px")))
      ->group(g);
}

void applyImageFormationArgs(const ImageFormationArgs& a, RenderOptions* o) {
  o->sampling = parseTextureSampling(a.sampling, "--sampling");
  o->raster_texel_m = a.raster_texel_mm * 1e-3;
  if (a.defocus_px > 0 && !a.motion.empty())
    throw InputError("--defocus and --motion: give one of them (one PSF beyond --blur per render)");
  if (a.defocus_px > 0) {
    o->psf.kind = PsfKind::kDisk;
    o->psf.radius_px = a.defocus_px;
  }
  if (!a.motion.empty()) {
    if (a.motion.size() != 2) throw InputError("--motion: expected LENGTH ANGLE (px, deg)");
    if (!(a.motion[0] > 0 && a.motion[0] <= 100)) throw InputError("--motion: LENGTH must be in (0, 100] px");
    o->psf.kind = PsfKind::kMotion;
    o->psf.length_px = a.motion[0];
    o->psf.angle_rad = armcal::units::radiansFromDegrees(a.motion[1]);
  }
  o->vignetting.strength = a.vignetting;
  o->bayer.pattern = parseBayerPattern(a.bayer, "--bayer");
  o->bayer.demosaic = parseDemosaic(a.demosaic, "--demosaic");
  if (a.bayer_gains.size() != 3) throw InputError("--bayer-gains: expected R G B");
  o->bayer.gains = {a.bayer_gains[0], a.bayer_gains[1], a.bayer_gains[2]};
  if (a.read_noise_e > 0 && a.shot_gain == 0)
    throw InputError("--read-noise: needs --shot-gain (electrons are converted to grey levels by that gain)");
  o->shot_noise.gain = a.shot_gain;
  o->shot_noise.read_noise_e = a.read_noise_e;
  o->response.gain = a.gain;
  o->response.offset = a.offset;
  o->response.gamma = a.gamma;
  o->response.saturation = a.saturation;
  o->jpeg.quality = a.jpeg;
  if (a.shift.size() != 2) throw InputError("--shift: expected DU DV (px)");
  o->shift_u_px = a.shift[0];
  o->shift_v_px = a.shift[1];
  std::string why;
  if (!o->isValid(&why)) throw InputError("image formation options: " + why);
}

std::string imageFormationHelp() {
  return "Image formation (all off by default: the plain render is armcal's own, unchanged). In the order applied:\n"
         "  rays      --sampling area|grid|point, --raster-texel-mm (texture read from a bilinear raster)\n"
         "  optics    --blur (Gaussian sigma), then --defocus R (disk) or --motion L ANGLE (segment), px\n"
         "            --vignetting S (corners get 1-S of the centre's light)\n"
         "  sensor    --bayer PATTERN (site gains --bayer-gains), --shot-gain G + --read-noise E (Poisson,\n"
         "            var = G*mean + (G*E)^2 grey levels^2), --noise (Gaussian), --gain --offset --gamma\n"
         "            --saturation (D = min(sat, offset + gain*255*(E/255)^(1/gamma))), 8-bit rounding\n"
         "  output    demosaic to grey (--demosaic bilinear|vng|ea), --jpeg Q (encode + decode)\n"
         "  geometry  --shift DU DV moves the whole image (the truth is the shifted camera's projection)\n"
         "Definitions, units and what each model does to corners: docs/image_formation.md.\n";
}

}  // namespace armcal::cli
