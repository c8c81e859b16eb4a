// armcal/devices/genicam_source.hpp — GenICam cameras (GigE Vision, USB3 Vision) through Aravis.
//
// A source spec names the camera and, after `?`, the settings to apply before streaming:
//
//   aravis:                                  the first camera Aravis finds
//   aravis:Basler-22345678                   by device id, serial number, model, or "vendor-serial"
//   aravis:192.168.1.20                      by IP address (also across subnets: opened directly)
//   aravis:rig?exposure_us=5000&gain_db=0&fps=23&pixel_format=BayerRG8&trigger=software
//
// Options (all optional; a feature not named is left as the camera has it):
//   exposure_us=  exposure time [µs]       → ExposureTime, or ExposureTimeAbs (older GigE cameras);
//                                             ExposureAuto is switched Off first when present
//   gain_db=      analogue gain [dB]       → Gain (GainAuto Off first)
//   gain_raw=     gain in camera units     → GainRaw (cameras without a dB gain)
//   fps=          frame rate [frames/s]    → AcquisitionFrameRate(Abs), AcquisitionFrameRateEnable on
//   pixel_format= Mono8 | Mono10 | Mono12 | Mono16 | Bayer{RG,GR,GB,BG}{8,12,16} | RGB8 | BGR8
//   trigger=      none (free running) | software (FrameSource::trigger(), or one per next()) |
//                 hardware (an edge on `line`)
//   line=         trigger input for trigger=hardware [Line1]
//   packet_size=  GigE Vision stream packet size [bytes] (default: negotiated; jumbo frames need
//                 the network card's MTU raised, e.g. 9000)
//   buffers=      frames in the stream's buffer pool [8]: allocated once, re-queued after every
//                 frame; when they are all waiting for the reader, the camera's next frames are lost
//                 and counted in droppedFrames()
//   timeout_s=    a camera silent this long is "disconnected" [5]
//
// Every frame is decoded on arrival (see pixel_formats.hpp): `Frame::image` is 8-bit grey, `colour`
// BGR for Bayer/RGB formats. `device_timestamp_ns` is the camera's timestamp (GigE Vision: the
// device clock in ns); `timestamp_s` is seconds since the first frame on that clock (the host's
// receive time when the camera gives none). Frames the camera sent but the reader never got
// (frame-id gaps: buffer pool exhausted, packets lost) are counted in droppedFrames(); frames that
// arrived with missing packets are counted in incompleteFrames() and returned as kDropped.
//
// Errors are InputError naming the camera and, for a setting, the GenICam feature: an unknown camera
// (with the list of cameras Aravis sees), a feature the camera lacks or that is read-only, a value
// outside the feature's range (with the range), a pixel format the camera or armcal cannot read.
//
//   auto cam = armcal::openFrameSource("aravis:192.168.1.20?fps=23&pixel_format=Mono8");
//   armcal::Frame f;
//   while (cam->next(f) == armcal::FrameRead::kFrame) use(f.image, f.device_timestamp_ns);
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "armcal/devices/frame_source.hpp"

namespace armcal {

/// Trigger mode of a GenICam source.
enum class GenICamTrigger {
  kNone,      ///< Free running at the camera's frame rate (TriggerMode Off).
  kSoftware,  ///< One frame per TriggerSoftware command (FrameStart, source Software).
  kHardware,  ///< One frame per edge on the input `line` (FrameStart, source Line1 by default).
};

/// A parsed `aravis:` spec (see the header comment).
struct GenICamSpec {
  std::string spec;                                ///< The spec as given, for messages.
  std::string device;                              ///< Name, serial, id or IP after "aravis:" (empty = first found).
  std::optional<double> exposure_us;               ///< Exposure time [µs].
  std::optional<double> gain_db;                   ///< Gain [dB].
  std::optional<long> gain_raw;                    ///< Gain in the camera's raw units.
  std::optional<double> fps;                       ///< Frame rate [frames/s].
  std::string pixel_format;                        ///< PFNC name, empty = keep the camera's.
  GenICamTrigger trigger = GenICamTrigger::kNone;  ///< Trigger mode.
  std::string line = "Line1";                      ///< Trigger input for kHardware.
  int packet_size = 0;                             ///< GigE Vision packet size [bytes], 0 = negotiated.
  int buffers = 8;                                 ///< Buffers in the stream pool (2..256).
  double timeout_s = 5.0;                          ///< Silence that means "disconnected" [s].
};

/// True when `spec` starts with "aravis:".
bool isGenICamSpec(const std::string& spec);

/// Parses "aravis:<device>?k=v&k=v". Throws InputError naming the spec and the option for an unknown
/// option (listing the known ones), a value that is not a number, or one out of range.
GenICamSpec parseGenICamSpec(const std::string& spec);

/// Opens the camera, applies the settings and starts streaming. Throws InputError (see the header
/// comment). The returned source stops acquisition and releases the camera when destroyed.
std::unique_ptr<FrameSource> openGenICamSource(const GenICamSpec& spec);

/// "trigger none" etc.
std::string toString(GenICamTrigger t);

}  // namespace armcal
