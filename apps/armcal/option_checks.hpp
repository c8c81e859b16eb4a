// CLI11 validators built on armcal::NumberRange (core/number_check.hpp): one message style for
// every numeric option, "<option>: expected a finite number > 0 [px], got '0'", checked while the
// command line is parsed, before any file is read.
//
//   app.add_option("--pixel-sigma", o->pixel_sigma, "...")->check(cli::inRange(NumberRange::positive("px")));
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <opencv2/core.hpp>
#include <optional>
#include <regex>
#include <string>

#include "armcal/core/number_check.hpp"

namespace armcal::cli {

/// A validator accepting the numbers of `range` (also on every element of a vector option).
inline CLI::Validator inRange(const NumberRange& range) {
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        const auto why = checkNumberText(text, range);
        return why ? *why : std::string();
      },
      range.describe(), "");
}

/// The side of a printed square or marker above which a length in metres most likely is
/// millimetres typed as metres (docs/cli.md, units).
inline constexpr double kPlausibleMaxSideM = 0.5;

/// Warns on stderr when the length `value_m` of `option` (as typed: `text`) is above
/// `plausible_max_m`: "--square 25" is most likely 25 mm meant as metres.
inline void warnIfMillimetres(const std::string& option, const std::string& text, double value_m,
                              double plausible_max_m = kPlausibleMaxSideM) {
  if (value_m > plausible_max_m) {
    std::cerr << "armcal: warning: " << option << " " << text << " means " << value_m
              << " metres; lengths are in metres (" << value_m << " mm would be " << value_m / 1000 << ")\n";
  }
}

/// warnIfMillimetres for every side of `--marker-sizes ID=SIDE,...` (a MarkerSizes' per_id map).
template <class PerIdSides>
void warnMarkerSidesIfMillimetres(const PerIdSides& per_id) {
  for (const auto& [id, side] : per_id) warnIfMillimetres("--marker-sizes", "(id " + std::to_string(id) + ")", side);
}

/// As inRange for a length in metres, and warnIfMillimetres above `plausible_max_m`.
inline CLI::Validator metresInRange(const std::string& option, const NumberRange& range, double plausible_max_m) {
  return CLI::Validator(
      [range, option, plausible_max_m](std::string& text) -> std::string {
        if (const auto why = checkNumberText(text, range)) return *why;
        warnIfMillimetres(option, text, std::stod(text), plausible_max_m);
        return std::string();
      },
      range.describe(), "");
}

/// The size of `--image-size WxH` (1 to 100000 px each); std::nullopt for an empty text.
/// The text is checked by imageSizeOption while parsing, so a bad one never gets here.
inline std::optional<cv::Size> parseImageSize(const std::string& text) {
  std::smatch m;
  static const std::regex re(R"(^\s*([0-9]{1,6})\s*[xX]\s*([0-9]{1,6})\s*$)");
  if (!std::regex_match(text, m, re)) return std::nullopt;
  const int w = std::stoi(m[1].str()), h = std::stoi(m[2].str());
  if (w < 1 || h < 1 || w > 100000 || h > 100000) return std::nullopt;
  return cv::Size(w, h);
}

/// Adds `--image-size WxH`: the image size of a camera file that has none (OpenCV's tutorial files).
inline CLI::Option* imageSizeOption(CLI::App& app, std::string& text) {
  return app
      .add_option("--image-size", text,
                  "Image size WxH (px) for a camera file without image_width/image_height (OpenCV's tutorial "
                  "files); a file's own size must agree")
      ->check(CLI::Validator(
          [](std::string& t) -> std::string {
            return parseImageSize(t)
                       ? std::string()
                       : "--image-size: expected WxH with 1 to 100000 px each (e.g. 1280x720), got '" + t + "'";
          },
          "WxH", ""));
}

}  // namespace armcal::cli
