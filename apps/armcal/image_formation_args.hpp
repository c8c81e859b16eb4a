// Image-formation options shared by `armcal render` and `armcal simulate` (armcal/sim/*.hpp):
// texture sampling, PSFs, vignetting, Bayer + demosaic, shot/read noise, sensor response, JPEG and a
// whole-image shift. Numbers are range-checked while parsing; names and combinations are checked by
// applyImageFormationArgs before anything is rendered or written.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "armcal/sim/renderer.hpp"

namespace armcal::cli {

/// What the options hold before they are turned into RenderOptions fields.
struct ImageFormationArgs {
  std::string sampling = "area";
  double raster_texel_mm = 0;
  double defocus_px = 0;
  std::vector<double> motion;  // length px, angle deg
  double vignetting = 0;
  std::string bayer = "none";
  std::string demosaic = "bilinear";
  std::vector<double> bayer_gains{0.55, 1.0, 0.75};
  double shot_gain = 0, read_noise_e = 0;
  double gain = 1, offset = 0, gamma = 1, saturation = 255;
  int jpeg = 0;
  std::vector<double> shift{0, 0};
};

/// Adds the options (in an "Image formation" group) to `app`.
void addImageFormationOptions(CLI::App& app, ImageFormationArgs& args);

/// Fills `options`' model fields; InputError naming the option on a bad name or combination or an
/// invalid result.
void applyImageFormationArgs(const ImageFormationArgs& args, RenderOptions* options);

/// The manual of the options (the order the models are applied in), for a command's footer.
std::string imageFormationHelp();

}  // namespace armcal::cli
