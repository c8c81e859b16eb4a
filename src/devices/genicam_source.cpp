#include "armcal/devices/genicam_source.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "aravis_support.hpp"
#include "armcal/core/error.hpp"
#include "armcal/devices/pixel_formats.hpp"
#include "genicam_device.hpp"

namespace armcal {

namespace {

using aravis::GErrorSlot;
using aravis::Owned;

const char* const kKnownOptions =
    "exposure_us, gain_db, gain_raw, fps, pixel_format, trigger, line, packet_size, buffers, timeout_s";

double parseNumber(const std::string& spec, const std::string& key, const std::string& value) {
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(v))
    throw InputError("camera '" + spec + "': option " + key + "='" + value + "' is not a number");
  return v;
}

double parsePositive(const std::string& spec, const std::string& key, const std::string& value) {
  const double v = parseNumber(spec, key, value);
  if (!(v > 0)) throw InputError("camera '" + spec + "': option " + key + "=" + value + " must be > 0");
  return v;
}

void applyOption(GenICamSpec& s, const std::string& key, const std::string& value) {
  if (key == "exposure_us") {
    s.exposure_us = parsePositive(s.spec, key, value);
  } else if (key == "gain_db") {
    s.gain_db = parseNumber(s.spec, key, value);
  } else if (key == "gain_raw") {
    const double v = parseNumber(s.spec, key, value);
    if (v != std::floor(v))
      throw InputError("camera '" + s.spec + "': option gain_raw=" + value + " must be an integer");
    s.gain_raw = static_cast<long>(v);
  } else if (key == "fps") {
    s.fps = parsePositive(s.spec, key, value);
  } else if (key == "pixel_format") {
    parsePixelFormat(value, "camera '" + s.spec + "': option pixel_format");
    s.pixel_format = value;
  } else if (key == "trigger") {
    if (value == "none") {
      s.trigger = GenICamTrigger::kNone;
    } else if (value == "software") {
      s.trigger = GenICamTrigger::kSoftware;
    } else if (value == "hardware") {
      s.trigger = GenICamTrigger::kHardware;
    } else {
      throw InputError("camera '" + s.spec + "': option trigger='" + value + "': expected none, software or hardware");
    }
  } else if (key == "line") {
    if (value.empty()) throw InputError("camera '" + s.spec + "': option line= is empty (e.g. line=Line1)");
    s.line = value;
  } else if (key == "buffers") {
    const double v = parseNumber(s.spec, key, value);
    if (v != std::floor(v) || v < 2 || v > 256)
      throw InputError("camera '" + s.spec + "': option buffers=" + value + ": expected an integer in 2..256");
    s.buffers = static_cast<int>(v);
  } else if (key == "packet_size") {
    const double v = parseNumber(s.spec, key, value);
    if (v != std::floor(v) || v < 576 || v > 65000)
      throw InputError("camera '" + s.spec + "': option packet_size=" + value + ": expected an integer in 576..65000");
    s.packet_size = static_cast<int>(v);
  } else if (key == "timeout_s") {
    s.timeout_s = parsePositive(s.spec, key, value);
  } else {
    throw InputError("camera '" + s.spec + "': unknown option '" + key + "' (known: " + kKnownOptions + ")");
  }
}

}  // namespace

bool isGenICamSpec(const std::string& spec) { return spec.rfind("aravis:", 0) == 0; }

std::string toString(GenICamTrigger t) {
  switch (t) {
    case GenICamTrigger::kNone:
      return "none";
    case GenICamTrigger::kSoftware:
      return "software";
    case GenICamTrigger::kHardware:
      return "hardware";
  }
  return "none";
}

GenICamSpec parseGenICamSpec(const std::string& spec) {
  if (!isGenICamSpec(spec)) throw InputError("camera '" + spec + "': a GenICam camera spec starts with 'aravis:'");
  GenICamSpec s;
  s.spec = spec;
  const std::string rest = spec.substr(7);
  const auto q = rest.find('?');
  s.device = rest.substr(0, q);
  if (q == std::string::npos) return s;
  std::stringstream options(rest.substr(q + 1));
  std::string item;
  std::vector<std::string> seen;
  while (std::getline(options, item, '&')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw InputError("camera '" + spec + "': option '" + item + "' has no value (write key=value, e.g. fps=23)");
    const std::string key = item.substr(0, eq);
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      throw InputError("camera '" + spec + "': option '" + key + "' is given twice");
    seen.push_back(key);
    applyOption(s, key, item.substr(eq + 1));
  }
  if (s.gain_db && s.gain_raw) throw InputError("camera '" + spec + "': give gain_db or gain_raw, not both");
  if (std::find(seen.begin(), seen.end(), "line") != seen.end() && s.trigger != GenICamTrigger::kHardware)
    throw InputError("camera '" + spec + "': option line= applies to trigger=hardware only");
  return s;
}

namespace {

// A streaming GenICam camera: the stream's buffer pool is allocated once and every buffer is
// re-queued as soon as its pixels are decoded, so memory never grows with load.
class GenICamSource : public FrameSource {
 public:
  explicit GenICamSource(const GenICamSpec& spec) : spec_(spec), device_(openGenICamDevice(spec.spec, spec.device)) {
    if (!device_.isController()) {
      throw DeviceError("camera '" + spec.spec + "' (" + device_.label() +
                        "): another program holds its control channel (a GigE Vision camera takes one controller: "
                        "close the other viewer or source first)");
    }
    configure();
    startStream();
  }
  ~GenICamSource() override { stop(); }

  FrameRead next(Frame& f) override {
    if (ended_) return FrameRead::kDisconnected;
    if (spec_.trigger == GenICamTrigger::kSoftware && pending_triggers_ == 0) trigger();
    ArvBuffer* b = arv_stream_timeout_pop_buffer(stream_.get(), static_cast<guint64>(spec_.timeout_s * 1e6));
    if (b == nullptr) return silence();
    const FrameRead r = take(b, f);
    arv_stream_push_buffer(stream_.get(), b);
    return r;
  }
  FrameSourceKind kind() const override { return FrameSourceKind::kCamera; }
  std::string description() const override {
    std::ostringstream d;
    d << "camera '" << spec_.spec << "' (" << device_.label() << "; " << width_ << "x" << height_ << " "
      << toString(format_);
    if (fps_ > 0) d << ", " << std::lround(fps_ * 10) / 10.0 << " fps";
    d << ", trigger " << toString(spec_.trigger) << ")";
    return d.str();
  }
  cv::Size frameSize() const override { return {width_, height_}; }
  std::string endMessage() const override { return end_message_; }
  std::size_t droppedFrames() const override { return dropped_; }
  std::size_t incompleteFrames() const override { return incomplete_; }
  bool softwareTriggered() const override { return spec_.trigger == GenICamTrigger::kSoftware; }
  void trigger() override {
    if (spec_.trigger != GenICamTrigger::kSoftware) FrameSource::trigger();
    device_.execute("TriggerSoftware", "trigger=software");
    ++pending_triggers_;
  }

 private:
  void configure() {
    GenICamDevice& d = device_;
    // Trigger first: some cameras lock the frame rate while a trigger mode is on.
    if (d.has("TriggerSelector")) d.setEnum("TriggerSelector", "FrameStart", "trigger=");
    if (d.has("TriggerMode")) {
      d.setEnum("TriggerMode", "Off", "trigger=");
    } else if (spec_.trigger != GenICamTrigger::kNone) {
      d.missing("TriggerMode", "trigger=" + toString(spec_.trigger));
    }
    if (!spec_.pixel_format.empty()) d.setEnum("PixelFormat", spec_.pixel_format, "pixel_format=" + spec_.pixel_format);
    if (spec_.exposure_us) setExposure(*spec_.exposure_us);
    if (spec_.gain_db) {
      if (d.has("GainAuto")) d.setEnum("GainAuto", "Off", "gain_db=");
      d.setFloat("Gain", *spec_.gain_db, "gain_db=", d.has("GainRaw") ? " (it has GainRaw: give gain_raw=)" : "");
    }
    if (spec_.gain_raw) {
      if (d.has("GainAuto")) d.setEnum("GainAuto", "Off", "gain_raw=");
      d.setInteger("GainRaw", *spec_.gain_raw, "gain_raw=", d.has("Gain") ? " (it has Gain in dB: give gain_db=)" : "");
    }
    if (spec_.fps) setFrameRate(*spec_.fps);
    if (spec_.trigger != GenICamTrigger::kNone) {
      const std::string what = "trigger=" + toString(spec_.trigger);
      d.setEnum("TriggerSource", spec_.trigger == GenICamTrigger::kSoftware ? "Software" : spec_.line, what);
      d.setEnum("TriggerMode", "On", what);
      if (spec_.trigger == GenICamTrigger::kSoftware && !d.has("TriggerSoftware")) d.missing("TriggerSoftware", what);
    }
    if (d.has("AcquisitionMode")) d.setEnum("AcquisitionMode", "Continuous", "streaming");
    width_ = static_cast<int>(d.getInteger("Width"));
    height_ = static_cast<int>(d.getInteger("Height"));
    const std::string pf = d.getEnum("PixelFormat");
    format_ = parsePixelFormat(pf, "camera '" + spec_.spec + "' (" + d.label() +
                                       "): its pixel format (choose one with pixel_format=; it offers " +
                                       d.enumEntries("PixelFormat") + ")");
    fps_ = d.frameRate();
  }

  void setExposure(double us) {
    GenICamDevice& d = device_;
    if (d.has("ExposureAuto")) d.setEnum("ExposureAuto", "Off", "exposure_us=");
    const char* feature = d.has("ExposureTime") ? "ExposureTime" : "ExposureTimeAbs";
    d.setFloat(feature, us, "exposure_us=");
  }

  void setFrameRate(double fps) {
    GenICamDevice& d = device_;
    if (d.has("AcquisitionFrameRateEnable")) d.setBoolean("AcquisitionFrameRateEnable", true, "fps=");
    const char* feature = d.has("AcquisitionFrameRate") ? "AcquisitionFrameRate" : "AcquisitionFrameRateAbs";
    d.setFloat(feature, fps, "fps=");
  }

  void startStream() {
    stream_ = device_.createStream(spec_.packet_size);
    const std::size_t payload = device_.payload();
    for (int i = 0; i < spec_.buffers; ++i) arv_stream_push_buffer(stream_.get(), arv_buffer_new_allocate(payload));
    device_.startAcquisition();
    acquiring_ = true;
  }

  void stop() {
    // A camera that went silent or lost its connection is not told to stop: every command to it
    // would wait for GVCP's retries.
    if (acquiring_ && !ended_ && !device_.controlLost()) device_.stopAcquisition();
    acquiring_ = false;
    if (stream_) arv_stream_set_emit_signals(stream_.get(), FALSE);
    stream_.reset();  // stops the stream thread and frees the pool
  }

  FrameRead silence() {
    ended_ = true;
    end_message_ = "camera '" + spec_.spec + "' (" + device_.label() + ") delivered no frame for " +
                   std::to_string(static_cast<int>(std::lround(spec_.timeout_s))) + " s after " +
                   std::to_string(received_) + " frames" +
                   (device_.controlLost()                        ? ": the connection was lost"
                    : spec_.trigger == GenICamTrigger::kHardware ? " (waiting for a trigger on " + spec_.line + ")"
                                                                 : ": disconnected?");
    return FrameRead::kDisconnected;
  }

  // Counts frames missing between the previous frame id and `id` (GigE Vision ids are 16-bit and
  // skip 0; GEV 2.0 extended ids and USB3 Vision ids are 64-bit).
  std::size_t gapBefore(guint64 id) {
    if (!have_id_) {
      have_id_ = true;
      last_id_ = id;
      return 0;
    }
    guint64 gap = 0;
    if (id > last_id_) {
      gap = id - last_id_ - 1;
    } else if (last_id_ <= 65535 && id >= 1) {
      gap = (65535 - last_id_) + (id - 1);  // wrapped 16-bit id (0 is never used)
    }
    last_id_ = id;
    return static_cast<std::size_t>(gap);
  }

  FrameRead take(ArvBuffer* b, Frame& f) {
    if (pending_triggers_ > 0) --pending_triggers_;
    const std::size_t gap = gapBefore(arv_buffer_get_frame_id(b));
    dropped_ += gap;
    index_ += gap;
    f.index = index_++;
    f.name = "frame " + std::to_string(f.index);
    if (arv_buffer_get_status(b) != ARV_BUFFER_STATUS_SUCCESS ||
        arv_buffer_get_payload_type(b) != ARV_BUFFER_PAYLOAD_TYPE_IMAGE) {
      ++incomplete_;
      return FrameRead::kDropped;
    }
    PixelFormat format;
    if (!pixelFormatFromCode(arv_buffer_get_image_pixel_format(b), format)) {
      ++incomplete_;
      return FrameRead::kDropped;
    }
    size_t size = 0;
    const void* data = arv_buffer_get_image_data(b, &size);
    DecodedImage img = decodePixels(format, data, size, arv_buffer_get_image_width(b), arv_buffer_get_image_height(b),
                                    "camera '" + spec_.spec + "' " + f.name);
    f.image = std::move(img.grey);
    f.colour = std::move(img.colour);
    const guint64 device_ns = arv_buffer_get_timestamp(b);
    const guint64 clock_ns = device_ns != 0 ? device_ns : arv_buffer_get_system_timestamp(b);
    if (received_++ == 0) first_ns_ = clock_ns;
    f.device_timestamp_ns = static_cast<std::int64_t>(device_ns);
    f.timestamp_s = static_cast<double>(static_cast<std::int64_t>(clock_ns - first_ns_)) * 1e-9;
    return FrameRead::kFrame;
  }

  GenICamSpec spec_;
  GenICamDevice device_;
  Owned<ArvStream> stream_;
  bool acquiring_ = false;
  int width_ = 0, height_ = 0;
  PixelFormat format_ = PixelFormat::kMono8;
  double fps_ = 0;
  bool ended_ = false;
  std::string end_message_;
  std::size_t dropped_ = 0, incomplete_ = 0, received_ = 0, index_ = 0;
  int pending_triggers_ = 0;
  bool have_id_ = false;
  guint64 last_id_ = 0;
  guint64 first_ns_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> openGenICamSource(const GenICamSpec& spec) {
  return std::make_unique<GenICamSource>(spec);
}

}  // namespace armcal
