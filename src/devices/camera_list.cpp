#include "armcal/devices/camera_list.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "armcal/core/error.hpp"
#include "genicam_device.hpp"

namespace armcal {

namespace {

namespace fs = std::filesystem;

std::string fourcc(std::uint32_t f) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((f >> (8 * i)) & 0xff);
    if (c != ' ' && c != '\0') s += c;
  }
  return s;
}

std::string text(const unsigned char* s, std::size_t n) {
  return std::string(reinterpret_cast<const char*>(s), strnlen(reinterpret_cast<const char*>(s), n));
}

// Number after "video" in /dev/videoN, for a numeric sort.
int videoNumber(const fs::path& p) {
  const std::string n = p.filename().string().substr(5);
  return n.empty() || !std::all_of(n.begin(), n.end(), ::isdigit) ? 1 << 30 : std::stoi(n);
}

bool queryV4l2(const fs::path& dev, CameraInfo& c) {
  const int fd = ::open(dev.c_str(), O_RDWR | O_NONBLOCK);
  if (fd < 0) {
    c.note = std::string("cannot be opened (") +
             (errno == EBUSY    ? "busy"
              : errno == EACCES ? "no permission: join group video"
                                : "error") +
             ")";
    return true;
  }
  v4l2_capability cap{};
  if (::ioctl(fd, VIDIOC_QUERYCAP, &cap) != 0) {
    ::close(fd);
    return false;
  }
  const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE)) {  // metadata nodes of the same webcam, output devices
    ::close(fd);
    return false;
  }
  c.name = text(cap.card, sizeof cap.card);
  c.serial = text(cap.bus_info, sizeof cap.bus_info);
  v4l2_fmtdesc d{};
  d.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  for (d.index = 0; ::ioctl(fd, VIDIOC_ENUM_FMT, &d) == 0; ++d.index) c.pixel_formats.push_back(fourcc(d.pixelformat));
  v4l2_format f{};
  f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (::ioctl(fd, VIDIOC_G_FMT, &f) == 0) {
    c.width = static_cast<int>(f.fmt.pix.width);
    c.height = static_cast<int>(f.fmt.pix.height);
    c.pixel_format = fourcc(f.fmt.pix.pixelformat);
  }
  ::close(fd);
  return true;
}

void listV4l2(std::vector<CameraInfo>& out) {
  std::vector<fs::path> devices;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev", ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("video", 0) == 0) devices.push_back(e.path());
  }
  std::sort(devices.begin(), devices.end(),
            [](const fs::path& a, const fs::path& b) { return videoNumber(a) < videoNumber(b); });
  for (const fs::path& p : devices) {
    CameraInfo c;
    c.spec = p.string();
    c.transport = "V4L2";
    if (queryV4l2(p, c)) out.push_back(c);
  }
}

std::string transportOf(const std::string& protocol) {
  if (protocol == "GigEVision") return "GigE Vision";
  if (protocol == "USB3Vision") return "USB3 Vision";
  return protocol;
}

void describeGenICam(const GenICamDeviceEntry& e, CameraInfo& c) {
  try {
    GenICamDevice d = openGenICamEntry(c.spec, e);
    c.width = static_cast<int>(d.getInteger("Width"));
    c.height = static_cast<int>(d.getInteger("Height"));
    if (d.has("SensorWidth")) c.sensor_width = static_cast<int>(d.getInteger("SensorWidth"));
    if (d.has("SensorHeight")) c.sensor_height = static_cast<int>(d.getInteger("SensorHeight"));
    c.pixel_format = d.getEnum("PixelFormat");
    c.pixel_formats = d.enumEntryList("PixelFormat");
    if (!d.isController()) c.note = "in use: another program controls it (values read, not changed)";
  } catch (const Error&) {
    c.note =
        "answers discovery but cannot be opened (another program may control it, or it is not in this "
        "computer's subnet)";
  }
}

void listGenICam(std::vector<CameraInfo>& out) {
  for (const GenICamDeviceEntry& e : discoverGenICamDevices()) {
    CameraInfo c;
    c.spec = "aravis:" + e.id;
    c.transport = transportOf(e.protocol);
    c.name = e.vendor + " " + e.model;
    c.serial = e.serial;
    if (e.protocol == "GigEVision") c.address = e.address;
    describeGenICam(e, c);
    out.push_back(c);
  }
}

}  // namespace

std::vector<CameraInfo> listCameras(const CameraListOptions& options) {
  std::vector<CameraInfo> out;
  if (options.v4l2) listV4l2(out);
  if (options.aravis) listGenICam(out);
  return out;
}

}  // namespace armcal
