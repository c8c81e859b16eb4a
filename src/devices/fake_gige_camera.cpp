#include "armcal/devices/fake_gige_camera.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "aravis_support.hpp"
#include "armcal/core/error.hpp"

namespace armcal {

namespace {

namespace fs = std::filesystem;

constexpr const char* kLoopback = "127.0.0.1";
constexpr int kGvcpPort = 3956;

// Formats the simulator's description lacks; PFNC codes.
const struct {
  const char* name;
  std::uint32_t code;
} kExtraFormats[] = {{"Mono10", 0x01100003u},    {"Mono12", 0x01100005u},    {"BayerRG12", 0x01100011u},
                     {"BayerGR12", 0x01100010u}, {"BayerGB12", 0x01100012u}, {"BayerBG12", 0x01100013u},
                     {"BGR8", 0x02180015u}};

// Aravis's own fake-camera GenICam description with the PixelFormat entries above added, so a
// client can choose them (the simulator's pixel memory takes any PFNC code; the callback encodes).
std::string extendedDescription() {
  aravis::Owned<ArvFakeCamera> base(arv_fake_camera_new("description"));
  size_t size = 0;
  const char* xml = arv_fake_camera_get_genicam_xml(base.get(), &size);
  if (xml == nullptr || size == 0) throw InputError("fake GigE camera: Aravis's fake camera description is missing");
  std::string text(xml, size);
  const std::string anchor = "<pValue>PixelFormatRegister</pValue>";
  const auto at = text.find(anchor);
  if (at == std::string::npos)
    throw InputError("fake GigE camera: unexpected fake camera description (no PixelFormat)");
  std::string entries;
  for (const auto& f : kExtraFormats) {
    if (text.find("EnumEntry Name=\"" + std::string(f.name) + "\"") != std::string::npos) continue;
    entries += "<EnumEntry Name=\"" + std::string(f.name) + "\" NameSpace=\"Standard\"><Value>" +
               std::to_string(f.code) + "</Value></EnumEntry>\n\t\t";
  }
  text.insert(at, entries);
  return text;
}

bool gvcpPortFree() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) throw DeviceError("fake GigE camera: cannot create a UDP socket");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(kGvcpPort);
  inet_pton(AF_INET, kLoopback, &a.sin_addr);
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

// True when a socket of this process is bound to 127.0.0.1:3956 (from /proc/net/udp and
// /proc/self/fd): the simulator that just started got the port, not a process that started at the
// same moment.
bool thisProcessOwnsGvcpPort() {
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::vector<std::string> inodes;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    std::istringstream in(line);
    std::string slot, local, remote, state, queues, timer, retr, uid, timeout, inode;
    in >> slot >> local >> remote >> state >> queues >> timer >> retr >> uid >> timeout >> inode;
    if (local == "0100007F:0F74") inodes.push_back("socket:[" + inode + "]");  // 127.0.0.1:3956
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc/self/fd", ec)) {
    std::error_code ec2;
    const std::string target = fs::read_symlink(e.path(), ec2).string();
    if (!ec2 && std::find(inodes.begin(), inodes.end(), target) != inodes.end()) return true;
  }
  return false;
}

// Throws when 127.0.0.1:3956 (GVCP) stays taken for `wait_s`: the simulator would start without
// answering.
void requireFreeGvcpPort(double wait_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (!gvcpPortFree()) {
    if (std::chrono::steady_clock::now() >= until)
      throw DeviceError(
          "fake GigE camera: UDP port 3956 on 127.0.0.1 is in use (another fake camera, or a GigE "
          "Vision tool, is running)");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

// Starts Aravis's simulator on 127.0.0.1 with the extended description. It reads the description
// from a file when it is constructed: a private temporary file, removed right after.
aravis::Owned<ArvGvFakeCamera> startSimulator(const std::string& serial) {
  const fs::path xml =
      fs::temp_directory_path() / ("armcal-fake-camera-" + std::to_string(::getpid()) + "-" + serial + ".xml");
  {
    std::ofstream out(xml, std::ios::binary | std::ios::trunc);
    out << extendedDescription();
    if (!out) throw DeviceError("fake GigE camera: cannot write " + xml.string());
  }
  aravis::Owned<ArvGvFakeCamera> gv(arv_gv_fake_camera_new_full(kLoopback, serial.c_str(), xml.string().c_str()));
  std::error_code ec;
  fs::remove(xml, ec);
  if (!gv || !arv_gv_fake_camera_is_running(gv.get()))
    throw DeviceError("fake GigE camera: Aravis's simulator did not start on 127.0.0.1");
  return gv;
}

}  // namespace

struct FakeGigECamera::Impl {
  FakeImageCallback images;
  FakeGigECameraOptions options;
  aravis::Owned<ArvGvFakeCamera> gv;
  ArvFakeCamera* fake = nullptr;  // owned by gv
  std::atomic<std::uint64_t> served{0};
  mutable std::mutex error_mutex;
  std::string last_error;
  std::vector<std::uint8_t> bytes;  // used on the simulator thread only

  void fill(ArvBuffer* buffer, guint32 exposure_us, guint32 gain, ArvPixelFormat code) {
    FakeFrameRequest r;
    r.frame = served.load();
    r.width = arv_buffer_get_image_width(buffer);
    r.height = arv_buffer_get_image_height(buffer);
    r.exposure_us = exposure_us;
    r.gain_raw = static_cast<int>(gain);
    auto* dst = static_cast<std::uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, nullptr)));
    const std::size_t size = static_cast<std::size_t>(r.width) * r.height * ARV_PIXEL_FORMAT_BIT_PER_PIXEL(code) / 8;
    try {
      if (!pixelFormatFromCode(code, r.format))
        throw InputError("pixel format code " + std::to_string(code) + " is not one armcal encodes");
      const cv::Mat img = images(r);
      if (img.cols != r.width || img.rows != r.height) {
        throw InputError("the image callback returned " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                         " for a " + std::to_string(r.width) + "x" + std::to_string(r.height) + " frame");
      }
      encodePixels(r.format, img, bytes);
      std::memcpy(dst, bytes.data(), std::min(size, bytes.size()));
    } catch (const std::exception& e) {
      std::memset(dst, 0, size);
      std::lock_guard<std::mutex> lock(error_mutex);
      last_error = "frame " + std::to_string(r.frame) + ": " + e.what();
    }
    served.fetch_add(1);
  }

  static void fillPattern(ArvBuffer* buffer, void* self, guint32 exposure_us, guint32 gain, ArvPixelFormat code) {
    static_cast<Impl*>(self)->fill(buffer, exposure_us, gain, code);
  }
};

FakeGigECamera::FakeGigECamera(FakeImageCallback images, const FakeGigECameraOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (!images) throw InputError("fake GigE camera: no image callback");
  if (options.serial.empty() || options.serial.size() > 15)
    throw InputError("fake GigE camera: serial '" + options.serial + "' must have 1..15 characters");
  if (options.width < 8 || options.height < 8 || options.width > 16384 || options.height > 16384)
    throw InputError("fake GigE camera: size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                     " outside 8..16384");
  if (!(options.fps > 0 && options.fps <= 1000)) throw InputError("fake GigE camera: fps must be in (0, 1000]");
  if (!(options.trigger_poll_hz > 0)) throw InputError("fake GigE camera: trigger_poll_hz must be > 0");
  if (!(options.port_wait_s >= 0)) throw InputError("fake GigE camera: port_wait_s must be >= 0");
  aravis::initialise();
  impl_->images = std::move(images);
  impl_->options = options;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.port_wait_s);
  for (;;) {
    requireFreeGvcpPort(std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count());
    impl_->gv = startSimulator(options.serial);
    if (thisProcessOwnsGvcpPort()) break;
    impl_->gv.reset();  // another process took the port between the check and the start
  }
  ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(impl_->gv.get());
  impl_->fake = fake;
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_WIDTH, static_cast<guint32>(options.width));
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_HEIGHT, static_cast<guint32>(options.height));
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_WIDTH, static_cast<guint32>(options.width));
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_HEIGHT, static_cast<guint32>(options.height));
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_ACQUISITION_FRAME_PERIOD_US,
                                 static_cast<guint32>(1e6 / options.fps + 0.5));
  arv_fake_camera_set_trigger_frequency(fake, options.trigger_poll_hz);
  arv_fake_camera_set_fill_pattern(fake, &Impl::fillPattern, impl_.get());
}

FakeGigECamera::~FakeGigECamera() {
  if (impl_->fake) arv_fake_camera_set_fill_pattern(impl_->fake, nullptr, nullptr);  // waits for a fill in flight
  impl_->gv.reset();                                                                 // stops and joins the thread
}

std::string FakeGigECamera::address() const { return kLoopback; }

const std::string& FakeGigECamera::serial() const { return impl_->options.serial; }

std::string FakeGigECamera::spec() const { return "aravis:" + impl_->options.serial; }

std::uint64_t FakeGigECamera::framesServed() const { return impl_->served.load(); }

std::string FakeGigECamera::lastError() const {
  std::lock_guard<std::mutex> lock(impl_->error_mutex);
  return impl_->last_error;
}

}  // namespace armcal
