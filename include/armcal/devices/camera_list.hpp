// armcal/devices/camera_list.hpp — the cameras this computer can see, for `armcal sources`.
//
// listCameras() asks two places:
//   * V4L2: every /dev/video* that is a video capture device (UVC webcams, capture cards): its
//     name and bus, the current resolution and the pixel formats it offers (fourcc codes);
//   * Aravis: GigE Vision cameras that answer discovery on any network interface (including the
//     loopback, where FakeGigECamera serves) and USB3 Vision cameras: each is opened to read its
//     resolution (Width × Height, sensor size) and the PixelFormat entries it offers.
// A camera that answers but cannot be opened (in use by another program, not in this computer's
// subnet) is listed with the reason in `note`. Every entry carries the source spec that opens it.
//
//   for (const armcal::CameraInfo& c : armcal::listCameras())
//     std::cout << c.spec << "  " << c.name << "  " << c.width << "x" << c.height << "\n";
#pragma once

#include <string>
#include <vector>

namespace armcal {

/// One camera found by listCameras.
struct CameraInfo {
  std::string spec;                        ///< Source spec that opens it ("/dev/video0", "aravis:Basler-22345678").
  std::string transport;                   ///< "V4L2", "GigE Vision", "USB3 Vision".
  std::string name;                        ///< Vendor and model (V4L2: the driver's card name).
  std::string serial;                      ///< Serial number (GenICam), bus info (V4L2).
  std::string address;                     ///< IP address (GigE Vision), empty otherwise.
  int width = 0;                           ///< Current image width [px] (0 when unknown).
  int height = 0;                          ///< Current image height [px].
  int sensor_width = 0;                    ///< Full sensor width [px] (GenICam; 0 when unknown).
  int sensor_height = 0;                   ///< Full sensor height [px].
  std::string pixel_format;                ///< Current pixel format.
  std::vector<std::string> pixel_formats;  ///< Formats offered (PFNC names or V4L2 fourccs).
  std::string note;                        ///< Why the details are missing, when they are.
};

/// What listCameras looks at.
struct CameraListOptions {
  bool v4l2 = true;    ///< Look at /dev/video*.
  bool aravis = true;  ///< Run Aravis discovery.
};

/// The cameras found (see the header comment); V4L2 first, then GenICam cameras.
std::vector<CameraInfo> listCameras(const CameraListOptions& options = {});

}  // namespace armcal
