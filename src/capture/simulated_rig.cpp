#include "armcal/capture/simulated_rig.hpp"

#include <cmath>
#include <mutex>
#include <random>

#include "armcal/calibration/simulation.hpp"
#include "armcal/calibration/simulation_scene.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/core/error.hpp"
#include "armcal/devices/fake_gige_camera.hpp"

namespace armcal {

SimulatedRigOptions::SimulatedRigOptions()
    : nominal(phantomxReactor()),
      camera(paperBaslerCamera()),
      map(markerMapPreset("paper_a")),
      ee_T_cam(defaultEeTCam()),
      base_T_map(defaultBaseTMap()) {
  render.blur_sigma_px = 0.8;
  render.noise_sigma = 2.0;
}

struct SimulatedRig::Impl {
  SimulatedRigOptions options;
  RigTruth truth;
  SimulationScene scene;
  std::unique_ptr<SimulatedDynamixelBus> bus;
  std::unique_ptr<FakeGigECamera> camera;
  mutable std::mutex mu;
  mutable std::vector<double> cached_at;
  mutable cv::Mat cached;
  mutable std::size_t renders = 0;

  explicit Impl(const SimulatedRigOptions& o) : options(o), scene(o.map) {}

  std::vector<double> positions() const {
    std::vector<double> p;
    for (const JointMapEntry& j : truth.joint_map.joints) p.push_back(bus->position(j.servo->id));
    return p;
  }

  cv::Mat render(const std::vector<double>& ticks) const {
    const Eigen::VectorXd q_true = truth.trueJoints(ticks);
    const Pose cam_T_map = truth.baseTCam(q_true).inverse() * truth.base_T_map;
    RenderOptions r = options.render;
    std::uint64_t h = options.seed * 1000003ULL;
    for (double t : ticks) h = h * 1315423911ULL + static_cast<std::uint64_t>(std::llround(t * 16));
    r.noise_seed = h;
    return scene.render(options.camera, cam_T_map, r);
  }
};

SimulatedRig::SimulatedRig(const SimulatedRigOptions& o) : impl_(std::make_unique<Impl>(o)) {
  o.nominal.validate("nominal robot model");
  o.camera.validate("camera");
  o.map.validate("marker map");
  if (!o.joint_map.allServos()) throw InputError("simulated rig: the joint map needs a servo on every joint");
  if (o.joint_map.size() != static_cast<std::size_t>(o.nominal.dof())) {
    throw InputError("simulated rig: the joint map has " + std::to_string(o.joint_map.size()) +
                     " joints but the robot has " + std::to_string(o.nominal.dof()));
  }
  std::string why;
  if (!o.render.isValid(&why)) throw InputError("simulated rig: render options: " + why);
  RigTruth& t = impl_->truth;
  t.seed = o.seed;
  t.joint_map = o.joint_map;
  std::mt19937_64 rng(o.seed);  // the same first draws as `armcal simulate --seed`
  t.robot = perturbRobotModel(o.nominal, o.length_deviation, o.angle_deviation, rng);
  t.ee_T_cam = o.ee_T_cam;
  t.base_T_map = o.base_T_map;
  t.joint_quantum = std::abs(t.joint_map.toRadians(0, 1.0) - t.joint_map.toRadians(0, 0.0));
  impl_->bus = std::make_unique<SimulatedDynamixelBus>(
      simulatedServos(o.joint_map, Eigen::VectorXd::Zero(o.nominal.dof())), o.bus);  // the arm at q = 0
  FakeGigECameraOptions co;
  co.serial = o.camera_serial;
  co.width = o.camera.width;
  co.height = o.camera.height;
  co.fps = o.fps;
  Impl* impl = impl_.get();
  impl_->camera = std::make_unique<FakeGigECamera>(
      [impl, this](const FakeFrameRequest& r) {
        if (r.width != impl->options.camera.width || r.height != impl->options.camera.height) {
          throw InputError("simulated rig: the client set " + std::to_string(r.width) + "x" + std::to_string(r.height) +
                           " but the rig renders " + std::to_string(impl->options.camera.width) + "x" +
                           std::to_string(impl->options.camera.height));
        }
        return frameNow();
      },
      co);
}

SimulatedRig::~SimulatedRig() {
  impl_->camera.reset();  // stop the camera first: its callback reads the bus
  impl_->bus.reset();
}

std::string SimulatedRig::jointSpec() const {
  return "dynamixel:" + impl_->bus->slavePath() + "?baud=" + std::to_string(impl_->options.bus.baud) +
         "&protocol=" + std::to_string(static_cast<int>(impl_->options.bus.protocol));
}

std::string SimulatedRig::cameraSpec() const { return impl_->camera->spec() + "?trigger=software&pixel_format=Mono8"; }

const RigTruth& SimulatedRig::truth() const { return impl_->truth; }

SimulatedDynamixelBus& SimulatedRig::bus() { return *impl_->bus; }

std::vector<double> SimulatedRig::servoPositions() const { return impl_->positions(); }

cv::Mat SimulatedRig::frameNow() const {
  const std::vector<double> ticks = impl_->positions();
  std::lock_guard<std::mutex> lock(impl_->mu);
  if (impl_->cached.empty() || ticks != impl_->cached_at) {
    impl_->cached = impl_->render(ticks);
    impl_->cached_at = ticks;
    ++impl_->renders;
  }
  return impl_->cached;
}

std::size_t SimulatedRig::rendersMade() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->renders;
}

void SimulatedRig::writeFolder(const std::filesystem::path& dir, Overwrite policy) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the rig folder: " + ec.message());
  checkWritable(dir / "rig.yaml", policy);
  saveRobotModel(dir / "robot.yaml", impl_->options.nominal, Overwrite::kAllow);
  saveCamera(dir / "camera.yaml", impl_->options.camera, CameraFileInfo{}, Overwrite::kAllow);
  saveMarkerMap(dir / "map.yaml", impl_->options.map, Overwrite::kAllow);
  saveRigTruth(dir, impl_->truth, policy);
}

}  // namespace armcal
