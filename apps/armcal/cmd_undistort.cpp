// `armcal undistort`: remove lens distortion from images.
#include <iostream>
#include <memory>
#include <optional>

#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/camera/undistort.hpp"
#include "armcal/core/error.hpp"
#include "command.hpp"
#include "entry_checks.hpp"
#include "option_checks.hpp"

namespace {

struct Options {
  std::string camera;
  std::string output_dir;
  std::string output_camera;  // --output-camera FILE: the distortion-free camera of the outputs
  std::vector<std::string> images;
  std::string image_size;
  double alpha = -1;
  CLI::Option* alpha_option = nullptr;
  bool force = false;
};

int run(const Options& o) {
  using namespace armcal;
  namespace fs = std::filesystem;
  armcal::cli::requireInputFiles(o.images);
  armcal::cli::requireInputFiles(std::vector<std::string>{o.camera});
  const CameraModel cam = loadCamera(o.camera, nullptr, armcal::cli::parseImageSize(o.image_size));
  const Undistorter undistorter(cam, o.alpha_option->count() ? std::optional<double>(o.alpha) : std::nullopt);
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  std::vector<std::pair<std::string, fs::path>> derived;
  for (const auto& in : o.images) derived.emplace_back(in, fs::path(o.output_dir) / fs::path(in).filename());
  armcal::cli::requireDistinctDerivedOutputs(derived);
  std::vector<fs::path> all_outputs;
  for (const auto& d : derived) all_outputs.push_back(d.second);
  all_outputs.emplace_back(o.output_camera);  // may lie inside the output folder; not an input, not an image's name
  armcal::cli::requireDistinctOutputs(all_outputs);
  std::error_code ec;
  fs::create_directories(o.output_dir, ec);
  if (!fs::is_directory(o.output_dir)) throw InputError(o.output_dir + ": cannot create output directory");
  if (!o.output_camera.empty()) checkWritable(o.output_camera, policy);
  std::vector<fs::path> outputs;
  for (const auto& in : o.images) {
    const fs::path out = fs::path(o.output_dir) / fs::path(in).filename();
    if (fs::exists(out, ec) && fs::equivalent(out, in, ec)) {
      throw InputError(out.string() + ": would overwrite its own input; choose another output directory");
    }
    checkWritable(out, policy);  // refuse before any work
    outputs.push_back(out);
  }
  for (std::size_t i = 0; i < o.images.size(); ++i) {
    if (armcal::cli::interrupted()) throw Error("interrupted", ExitCode::kInterrupted);
    const cv::Mat img = readImage(o.images[i], ImageChannels::kAsStored);
    cv::Mat out;
    try {
      out = undistorter.apply(img);
    } catch (const InputError& e) {
      throw InputError(o.images[i] + ": " + e.what() + " (" + o.camera + ")");
    }
    writeImage(outputs[i], out, policy);
    armcal::cli::printProgress("undistorting", i + 1, o.images.size(), outputs[i].string());
  }
  const CameraModel& nc = undistorter.outputCamera();
  if (!o.output_camera.empty()) saveCamera(o.output_camera, nc, CameraFileInfo{}, policy);
  std::cout << "undistorted " << o.images.size() << " image(s) into " << o.output_dir << "\n"
            << "output camera (no distortion): fx " << nc.fx << "  fy " << nc.fy << "  cx " << nc.cx << "  cy " << nc.cy
            << "\n";
  if (!o.output_camera.empty()) std::cout << "wrote " << o.output_camera << "\n";
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "undistort", "Remove lens distortion from images using a camera file",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Examples:\n"
          "  armcal undistort --camera camera.yaml -o undistorted/ left*.jpg\n"
          "  armcal undistort --camera camera.yaml --alpha 0 -o cropped/ view.png   # only valid pixels\n"
          "  armcal undistort --camera camera.yaml --alpha 1 --output-camera pinhole.yaml -o all/ *.png\n"
          "Images keep their channels and bit depth (grey stays grey, colour stays colour; an alpha channel\n"
          "is dropped) and are written under OUTDIR with their file names; --output-camera writes the camera\n"
          "of the undistorted images (no distortion, the new K) to use with them.\n"
          "Without --alpha the output keeps the camera matrix K (like cv::undistort); with --alpha A in [0,1]\n"
          "K is cv::getOptimalNewCameraMatrix's (0: no invalid pixels, 1: every source pixel kept).");
      app.add_option("images", o->images, "Images to undistort")->required();
      app.add_option("--camera", o->camera, "Camera file (OpenCV YAML or ROS camera_info)")->required();
      armcal::cli::imageSizeOption(app, o->image_size);
      app.add_option("-o,--output", o->output_dir, "Output directory (created when missing)")->required();
      app.add_option("--output-camera", o->output_camera,
                     "Also write the camera of the undistorted images (no distortion, the new K) as OpenCV YAML");
      o->alpha_option = app.add_option("--alpha", o->alpha, "Free scaling in [0, 1] for getOptimalNewCameraMatrix")
                            ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 1)));
      app.add_flag("--force", o->force, "Overwrite existing output files");
      return [o]() { return run(*o); };
    },
    25);

}  // namespace
