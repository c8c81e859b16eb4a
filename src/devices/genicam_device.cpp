#include "genicam_device.hpp"

#include <arpa/inet.h>

#include <atomic>
#include <cmath>
#include <sstream>

#include "armcal/core/error.hpp"

namespace armcal {

using aravis::GErrorSlot;
using aravis::Owned;

namespace {

std::string str(const char* s) { return s ? s : ""; }

bool isIPv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

std::string labelOf(const GenICamDeviceEntry& e) {
  std::string l = e.vendor + " " + e.model + ", serial " + e.serial;
  if (!e.address.empty()) l += ", " + e.address;
  return l;
}

std::string listOf(const std::vector<GenICamDeviceEntry>& all) {
  if (all.empty()) return "none";
  std::string s;
  for (const auto& e : all) s += (s.empty() ? "" : "; ") + e.id + " (" + labelOf(e) + ")";
  return s;
}

bool matches(const GenICamDeviceEntry& e, const std::string& name) {
  return name == e.id || name == e.serial || name == e.model || name == e.address || name == e.vendor + "-" + e.serial;
}

std::string formatNumber(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

std::vector<GenICamDeviceEntry> discoverGenICamDevices() {
  aravis::initialise();
  std::lock_guard<std::mutex> lock(aravis::deviceListMutex());
  arv_update_device_list();
  std::vector<GenICamDeviceEntry> out;
  const unsigned n = arv_get_n_devices();
  for (unsigned i = 0; i < n; ++i) {
    out.push_back({str(arv_get_device_id(i)), str(arv_get_device_vendor(i)), str(arv_get_device_model(i)),
                   str(arv_get_device_serial_nbr(i)), str(arv_get_device_address(i)), str(arv_get_device_protocol(i))});
  }
  return out;
}

struct GenICamDevice::State {
  std::string spec;
  Owned<ArvCamera> camera;
  std::string label;
  std::atomic<bool> control_lost{false};
  gulong handler = 0;

  ArvCamera* cam() const { return camera.get(); }
  ArvDevice* dev() const { return arv_camera_get_device(camera.get()); }
};

namespace {
void onControlLost(ArvDevice*, gpointer user) { static_cast<std::atomic<bool>*>(user)->store(true); }
}  // namespace

GenICamDevice::GenICamDevice(std::string spec, Owned<ArvCamera> camera, std::string label)
    : s_(std::make_unique<State>()) {
  s_->spec = std::move(spec);
  s_->camera = std::move(camera);
  s_->label = std::move(label);
  s_->handler = g_signal_connect(s_->dev(), "control-lost", G_CALLBACK(onControlLost), &s_->control_lost);
}

GenICamDevice::GenICamDevice(GenICamDevice&&) noexcept = default;

GenICamDevice::~GenICamDevice() {
  if (s_ && s_->camera && s_->handler) g_signal_handler_disconnect(s_->dev(), s_->handler);
}

const std::string& GenICamDevice::label() const { return s_->label; }

void GenICamDevice::fail(const std::string& what) const {
  throw DeviceError("camera '" + s_->spec + "' (" + s_->label + "): " + what);
}

void GenICamDevice::unfit(const std::string& what) const {
  throw InputError("camera '" + s_->spec + "' (" + s_->label + "): " + what);
}

bool GenICamDevice::has(const std::string& feature) const {
  GErrorSlot e;
  const bool ok = arv_camera_is_feature_available(s_->cam(), feature.c_str(), e.out());
  return ok && !e.failed();
}

void GenICamDevice::missing(const std::string& feature, const std::string& for_what) const {
  unfit("has no feature " + feature + " (needed for " + for_what + ")");
}

namespace {
bool writable(ArvDevice* dev, const std::string& feature) {
  const ArvGcAccessMode m = arv_device_get_feature_access_mode(dev, feature.c_str());
  return m == ARV_GC_ACCESS_MODE_RW || m == ARV_GC_ACCESS_MODE_WO;
}
}  // namespace

void GenICamDevice::setEnum(const std::string& feature, const std::string& value, const std::string& for_what) {
  if (!has(feature)) missing(feature, for_what);
  GErrorSlot e;
  const bool available = arv_camera_is_enumeration_entry_available(s_->cam(), feature.c_str(), value.c_str(), e.out());
  if (!available || e.failed())
    unfit(feature + " has no entry '" + value + "' (needed for " + for_what + "; it offers " + enumEntries(feature) +
          ")");
  if (getEnum(feature) == value) return;
  if (!writable(s_->dev(), feature)) unfit("feature " + feature + " is not writable now (needed for " + for_what + ")");
  arv_camera_set_string(s_->cam(), feature.c_str(), value.c_str(), e.out());
  if (e.failed()) fail("could not set " + feature + " to " + value + " (for " + for_what + ")");
}

void GenICamDevice::requireWritable(const std::string& feature, const std::string& for_what,
                                    const std::string& hint) const {
  if (!has(feature)) unfit("has no feature " + feature + " (needed for " + for_what + ")" + hint);
  if (!writable(s_->dev(), feature)) unfit("feature " + feature + " is not writable now (needed for " + for_what + ")");
}

void GenICamDevice::requireInRange(const std::string& feature, const std::string& for_what, double value, double lo,
                                   double hi) const {
  if (lo < hi && (value < lo || value > hi)) {
    unfit(for_what + formatNumber(value) + " is outside the camera's range " + formatNumber(lo) + " .. " +
          formatNumber(hi) + " (feature " + feature + ")");
  }
}

void GenICamDevice::setFloat(const std::string& feature, double value, const std::string& for_what,
                             const std::string& hint) {
  requireWritable(feature, for_what, hint);
  GErrorSlot e;
  double lo = 0, hi = 0;
  arv_camera_get_float_bounds(s_->cam(), feature.c_str(), &lo, &hi, e.out());
  if (!e.failed()) requireInRange(feature, for_what, value, lo, hi);
  arv_camera_set_float(s_->cam(), feature.c_str(), value, e.out());
  if (e.failed()) fail("could not set " + feature + " to " + formatNumber(value) + " (for " + for_what + ")");
}

void GenICamDevice::setInteger(const std::string& feature, long value, const std::string& for_what,
                               const std::string& hint) {
  requireWritable(feature, for_what, hint);
  GErrorSlot e;
  gint64 lo = 0, hi = 0;
  arv_camera_get_integer_bounds(s_->cam(), feature.c_str(), &lo, &hi, e.out());
  if (!e.failed())
    requireInRange(feature, for_what, static_cast<double>(value), static_cast<double>(lo), static_cast<double>(hi));
  arv_camera_set_integer(s_->cam(), feature.c_str(), value, e.out());
  if (e.failed()) fail("could not set " + feature + " to " + std::to_string(value) + " (for " + for_what + ")");
}

void GenICamDevice::setBoolean(const std::string& feature, bool value, const std::string& for_what) {
  requireWritable(feature, for_what, "");
  GErrorSlot e;
  arv_camera_set_boolean(s_->cam(), feature.c_str(), value ? TRUE : FALSE, e.out());
  if (e.failed())
    fail(std::string("could not set ") + feature + " to " + (value ? "true" : "false") + " (for " + for_what + ")");
}

void GenICamDevice::execute(const std::string& feature, const std::string& for_what) {
  if (!has(feature)) missing(feature, for_what);
  GErrorSlot e;
  arv_camera_execute_command(s_->cam(), feature.c_str(), e.out());
  if (e.failed()) fail("command " + feature + " failed (for " + for_what + ")");
}

std::int64_t GenICamDevice::getInteger(const std::string& feature) const {
  GErrorSlot e;
  const gint64 v = arv_camera_get_integer(s_->cam(), feature.c_str(), e.out());
  if (e.failed()) fail("cannot read " + feature);
  return v;
}

std::string GenICamDevice::getEnum(const std::string& feature) const {
  GErrorSlot e;
  const char* v = arv_camera_get_string(s_->cam(), feature.c_str(), e.out());
  if (e.failed() || v == nullptr) fail("cannot read " + feature);
  return v;
}

std::vector<std::string> GenICamDevice::enumEntryList(const std::string& feature) const {
  GErrorSlot e;
  guint n = 0;
  const char** entries = arv_camera_dup_available_enumerations_as_strings(s_->cam(), feature.c_str(), &n, e.out());
  std::vector<std::string> out;
  for (guint i = 0; entries && i < n; ++i) out.push_back(str(entries[i]));
  g_free(entries);
  return out;
}

std::string GenICamDevice::enumEntries(const std::string& feature) const {
  std::string s;
  for (const std::string& v : enumEntryList(feature)) s += (s.empty() ? "" : ", ") + v;
  return s.empty() ? "nothing" : s;
}

double GenICamDevice::frameRate() const {
  for (const char* f :
       {"AcquisitionFrameRate", "AcquisitionFrameRateAbs", "ResultingFrameRate", "ResultingFrameRateAbs"}) {
    if (!has(f)) continue;
    GErrorSlot e;
    const double v = arv_camera_get_float(s_->cam(), f, e.out());
    if (!e.failed() && v > 0) return v;
  }
  return 0;
}

std::size_t GenICamDevice::payload() const {
  GErrorSlot e;
  const guint p = arv_camera_get_payload(s_->cam(), e.out());
  if (e.failed() || p == 0) fail("cannot read the payload size (PayloadSize)");
  return p;
}

Owned<ArvStream> GenICamDevice::createStream(int packet_size) {
  GErrorSlot e;
  if (arv_camera_is_gv_device(s_->cam())) {
    if (packet_size > 0) {
      arv_camera_gv_set_packet_size(s_->cam(), packet_size, e.out());
      if (e.failed() || arv_camera_gv_get_packet_size(s_->cam(), nullptr) != static_cast<guint>(packet_size))
        unfit("does not take packet_size=" + std::to_string(packet_size) + " (GevSCPSPacketSize)");
    } else {
      arv_camera_gv_auto_packet_size(s_->cam(), e.out());  // the largest the path carries
    }
  } else if (packet_size > 0) {
    unfit("packet_size= applies to GigE Vision cameras only");
  }
  Owned<ArvStream> stream(arv_camera_create_stream(s_->cam(), nullptr, nullptr, e.out()));
  if (e.failed() || !stream)
    fail("cannot open its video stream (for GigE Vision: a firewall blocking UDP, or another program streaming)");
  return stream;
}

void GenICamDevice::startAcquisition() {
  GErrorSlot e;
  arv_camera_start_acquisition(s_->cam(), e.out());
  if (e.failed()) fail("cannot start acquisition (AcquisitionStart)");
}

void GenICamDevice::stopAcquisition() noexcept {
  GErrorSlot e;
  arv_camera_stop_acquisition(s_->cam(), e.out());
}

bool GenICamDevice::isController() const {
  ArvDevice* d = s_->dev();
  return !ARV_IS_GV_DEVICE(d) || arv_gv_device_is_controller(ARV_GV_DEVICE(d));
}

bool GenICamDevice::controlLost() const { return s_->control_lost.load(); }

namespace {

GenICamDevice openById(const std::string& spec, const std::string& id, std::string label, bool discovered) {
  GErrorSlot e;
  Owned<ArvCamera> camera;
  {
    std::lock_guard<std::mutex> lock(aravis::deviceListMutex());
    camera.reset(arv_camera_new(id.c_str(), e.out()));
  }
  if (e.failed() || !camera) {
    throw DeviceError("camera '" + spec + "' (" + label +
                      (discovered ? "): found but cannot be opened (another program may control it, or its IP address "
                                    "is not reachable from this computer's subnet)"
                                  : "): no GenICam camera answers at this address"));
  }
  if (!discovered) {
    label = str(arv_camera_get_vendor_name(camera.get(), nullptr)) + " " +
            str(arv_camera_get_model_name(camera.get(), nullptr)) + ", serial " +
            str(arv_camera_get_device_serial_number(camera.get(), nullptr)) + ", " + id;
  }
  return GenICamDevice(spec, std::move(camera), label);
}

}  // namespace

GenICamDevice openGenICamEntry(const std::string& spec, const GenICamDeviceEntry& entry) {
  return openById(spec, entry.id, labelOf(entry), true);
}

GenICamDevice openGenICamDevice(const std::string& spec, const std::string& device) {
  // An IP address is opened directly: no discovery round trip, and it reaches cameras that
  // discovery misses (another subnet, broadcasts filtered).
  if (isIPv4(device)) return openById(spec, device, "at " + device, false);
  const std::vector<GenICamDeviceEntry> all = discoverGenICamDevices();
  for (const auto& e : all)
    if (device.empty() || matches(e, device)) return openGenICamEntry(spec, e);
  if (device.empty()) {
    throw DeviceError("camera '" + spec +
                      "': Aravis finds no GenICam camera (GigE Vision or USB3 Vision); check power, cable and "
                      "network settings (`armcal sources` lists what it sees)");
  }
  throw DeviceError("camera '" + spec + "': no GenICam camera named '" + device + "' (Aravis sees: " + listOf(all) +
                    "; name one by id, serial, model, vendor-serial or IP address)");
}

}  // namespace armcal
