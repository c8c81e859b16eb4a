// armcal/devices/fake_gige_camera.hpp — a GigE Vision camera served on 127.0.0.1, whose pictures
// come from the caller: the camera half of the simulated rig, and what the camera tests open.
//
// FakeGigECamera runs Aravis's GigE Vision camera simulator (`arv_gv_fake_camera_new`) inside the
// process: it answers discovery and GVCP control on 127.0.0.1:3956 and streams GVSP to whoever
// opens it, so a client reaches it through exactly the code path of a real GigE camera
// (`armcal track aravis:127.0.0.1`, openFrameSource("aravis:<serial>")). Each frame's pixels come
// from the caller's callback, asked for the frame number and the size and pixel format the client
// chose; it returns a cv::Mat (8-bit grey, BGR, or 16-bit grey for Mono10/12/16) which is encoded in
// that format (encodePixels: a Bayer mosaic samples the BGR channels, Mono12 = grey << 4).
//
// The simulated camera's GenICam features (Aravis's fake camera description, extended here):
//   Width, Height (≤ SensorWidth × SensorHeight, set from the options), OffsetX/Y, Binning*,
//   PixelFormat (Mono8, Mono10, Mono12, Mono16, BayerRG8/GR8/GB8/BG8, BayerRG12/.../BG12, RGB8,
//   BGR8), AcquisitionMode, AcquisitionStart/Stop, AcquisitionFrameRate, TriggerSelector,
//   TriggerMode, TriggerSource (Line0, Software), TriggerActivation, TriggerSoftware,
//   ExposureTimeAbs [µs], GainRaw (0..10), GainAuto, PayloadSize. It has no Gain in dB and no
//   ExposureTime (SFNC ≥ 2 names): those are what older Basler GigE cameras show.
// Frames carry the host's wall clock as the device timestamp (ns since 1970, GigE tick 1 GHz).
// Software triggers are polled every `trigger_poll_hz`⁻¹ s.
//
// Only one simulator can own 127.0.0.1:3956 at a time: construction waits up to `port_wait_s` for
// the port, then fails with DeviceError when another one (or anything else) still holds it. The callback runs on the simulator's thread, one
// frame at a time; exceptions from it are caught (the frame is sent black and the message kept in
// lastError()). Destruction stops the simulator and joins its thread.
//
//   armcal::FakeGigECamera cam([&](const armcal::FakeFrameRequest& r) { return render(r.frame); },
//                              {"armcal-rig", 2430, 1984, 23.0});
//   auto src = armcal::openFrameSource(cam.spec() + "?pixel_format=BayerRG8");
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "armcal/devices/pixel_formats.hpp"

namespace armcal {

/// Settings of a FakeGigECamera.
struct FakeGigECameraOptions {
  std::string serial = "armcal-fake";  ///< Serial number (device id "Aravis-Fake-<serial>").
  int width = 640;                     ///< Sensor and initial image width [px].
  int height = 480;                    ///< Sensor and initial image height [px].
  double fps = 25.0;                   ///< Initial free-running frame rate [frames/s].
  double trigger_poll_hz = 200.0;      ///< How often software triggers are looked for [Hz].
  double port_wait_s = 0;              ///< How long to wait for UDP 127.0.0.1:3956 to be free [s].
};

/// What the image callback is asked to draw.
struct FakeFrameRequest {
  std::uint64_t frame = 0;  ///< 0-based count of frames served by this camera.
  int width = 0;            ///< Image size the client set [px].
  int height = 0;
  PixelFormat format = PixelFormat::kMono8;  ///< Pixel format the client set.
  double exposure_us = 0;                    ///< ExposureTimeAbs the client set [µs].
  int gain_raw = 0;                          ///< GainRaw the client set.
};

/// Returns the picture for one frame (see the header comment); `width` × `height` of the request.
using FakeImageCallback = std::function<cv::Mat(const FakeFrameRequest&)>;

/// A simulated GigE Vision camera on 127.0.0.1 (see the header comment).
class FakeGigECamera {
 public:
  /// Starts serving. Throws InputError when the simulator cannot start (port 3956 taken).
  explicit FakeGigECamera(FakeImageCallback images, const FakeGigECameraOptions& options = {});
  ~FakeGigECamera();
  FakeGigECamera(const FakeGigECamera&) = delete;
  FakeGigECamera& operator=(const FakeGigECamera&) = delete;

  /// "127.0.0.1".
  std::string address() const;
  /// The serial number.
  const std::string& serial() const;
  /// A spec that opens this camera by serial: "aravis:<serial>".
  std::string spec() const;
  /// Frames sent so far.
  std::uint64_t framesServed() const;
  /// The last exception message of the image callback (empty when none).
  std::string lastError() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace armcal
