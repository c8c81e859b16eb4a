// `armcal camera`: show a camera file, convert it, export ROS camera_info, or write a preset.
#include <iomanip>
#include <iostream>
#include <memory>

#include "armcal/camera/camera_io.hpp"
#include "armcal/core/error.hpp"
#include "command.hpp"
#include "entry_checks.hpp"
#include "option_checks.hpp"

namespace {

struct Options {
  std::string input;
  std::string preset;
  std::string output;
  std::string ros_output;
  std::string image_size;
  bool force = false;
};

int run(const Options& o) {
  using namespace armcal;
  if (o.input.empty() == o.preset.empty()) {
    throw InputError("give exactly one of a camera FILE or --preset");
  }
  CameraFileInfo info;
  CameraModel cam;
  if (!o.preset.empty()) {
    if (o.preset != "paper") throw InputError("--preset: unknown preset '" + o.preset + "' (known: paper)");
    cam = paperBaslerCamera();
    info.camera_name = "basler_aca2440_20gc_paper";
  } else {
    cam = loadCamera(o.input, &info, cli::parseImageSize(o.image_size));
  }
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  if (!o.input.empty()) cli::requireInputFiles(std::vector<std::string>{o.input});
  cli::requireDistinctOutputs({o.output, o.ros_output});
  if (!o.output.empty()) checkWritable(o.output, policy);
  if (!o.ros_output.empty()) checkWritable(o.ros_output, policy);
  if (!o.ros_output.empty()) rosDistortionModel(cam.lens);  // refused before anything is written

  std::cout << std::setprecision(10);
  std::cout << "image size   " << cam.width << " x " << cam.height << " px\n"
            << "fx, fy       " << cam.fx << ", " << cam.fy << " px\n"
            << "cx, cy       " << cam.cx << ", " << cam.cy << " px\n";
  if (cam.lens == LensModel::kBrown) {
    std::cout << "k1 k2 p1 p2 k3  " << cam.dist[0] << " " << cam.dist[1] << " " << cam.dist[2] << " " << cam.dist[3]
              << " " << cam.dist[4] << "\n";
  } else {
    std::cout << "lens model   " << lensModelName(cam.lens) << "\n";
    std::string names, values;
    const auto d = cam.coefficients();
    for (const auto& n : lensCoefficientNames(cam.lens)) names += n + " ";
    std::cout << names << " ";
    for (std::size_t i = 0; i < d.size(); ++i) std::cout << (i ? " " : "") << d[i];
    std::cout << "\n";
  }
  if (info.avg_reprojection_error) std::cout << "RMS reprojection error " << *info.avg_reprojection_error << " px\n";
  if (!o.output.empty()) {
    saveCamera(o.output, cam, info, policy);
    std::cout << "wrote " << o.output << "\n";
  }
  if (!o.ros_output.empty()) {
    writeTextAtomically(o.ros_output, rosCameraInfoYaml(cam, info), policy);
    std::cout << "wrote " << o.ros_output << "\n";
  }
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "camera", "Show a camera file, write a preset camera, export ROS camera_info",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Examples:\n"
          "  armcal camera --preset paper -o paper_camera.yaml   # the paper's Basler camera (eqs. 9-10)\n"
          "  armcal camera camera.yaml --ros camera_info.yaml     # export for ROS\n"
          "  armcal camera tutorial_camera.yml --image-size 640x480 -o camera.yaml   # a file without image size\n"
          "Camera files are OpenCV FileStorage YAML (see docs/formats/camera.md) with the lens model in\n"
          "distortion_model (brown, rational, rational+prism, fisheye); ROS camera_info YAML is also read\n"
          "(distortion_model plumb_bob, rational_polynomial or equidistant; others are refused) and written\n"
          "(--ros; ROS has no thin prism model, so a rational+prism camera is refused there).");
      app.add_option("file", o->input, "Camera file to read (OpenCV YAML/XML or ROS camera_info YAML)");
      app.add_option("--preset", o->preset, "Use a built-in camera instead of a file: 'paper'");
      app.add_option("-o,--output", o->output, "Write the camera as OpenCV FileStorage YAML");
      app.add_option("--ros", o->ros_output, "Write ROS sensor_msgs/CameraInfo YAML");
      armcal::cli::imageSizeOption(app, o->image_size);
      app.add_flag("--force", o->force, "Overwrite existing output files");
      return [o]() { return run(*o); };
    },
    10);

}  // namespace
