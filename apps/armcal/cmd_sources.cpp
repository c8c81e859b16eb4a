// `armcal sources`: the cameras this computer can see (V4L2 and GenICam through Aravis).
#include <iostream>
#include <memory>

#include "armcal/core/atomic_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/devices/camera_list.hpp"
#include "armcal/report/table.hpp"
#include "command.hpp"
#include "json_output.hpp"

namespace {

struct Options {
  bool no_v4l2 = false;
  bool no_aravis = false;
  std::string json;
  bool force = false;
};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

std::string sizeText(int w, int h) { return w > 0 && h > 0 ? std::to_string(w) + "x" + std::to_string(h) : ""; }

armcal::Table camerasTable(const std::vector<armcal::CameraInfo>& cams) {
  armcal::Table t("Cameras");
  t.addColumn("source spec")
      .addColumn("transport")
      .addColumn("camera")
      .addColumn("serial / bus")
      .addColumn("size")
      .addColumn("sensor")
      .addColumn("pixel format")
      .addColumn("offers")
      .addColumn("note");
  for (const auto& c : cams) {
    t.addRow({c.spec, c.transport, c.name, c.serial, sizeText(c.width, c.height),
              sizeText(c.sensor_width, c.sensor_height), c.pixel_format, joined(c.pixel_formats), c.note});
  }
  return t;
}

int run(const Options& o) {
  using namespace armcal;
  if (o.no_v4l2 && o.no_aravis) throw InputError("--no-v4l2 and --no-aravis together leave nothing to look at");
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  armcal::cli::checkJsonOutput(o.json, policy);
  CameraListOptions lo;
  lo.v4l2 = !o.no_v4l2;
  lo.aravis = !o.no_aravis;
  const std::vector<CameraInfo> cams = listCameras(lo);
  if (cams.empty()) {
    std::cout << "no camera found (looked at " << (lo.v4l2 ? "/dev/video*" : "")
              << (lo.v4l2 && lo.aravis ? " and " : "") << (lo.aravis ? "GigE Vision / USB3 Vision through Aravis" : "")
              << ")\n";
  } else {
    std::cout << camerasTable(cams).toText();
  }
  if (!o.json.empty()) {
    nlohmann::json doc = {{"format", "armcal.sources"}, {"version", 1}, {"cameras", nlohmann::json::array()}};
    for (const auto& c : cams) {
      doc["cameras"].push_back({{"spec", c.spec},
                                {"transport", c.transport},
                                {"name", c.name},
                                {"serial", c.serial},
                                {"address", c.address},
                                {"width", c.width},
                                {"height", c.height},
                                {"sensor_width", c.sensor_width},
                                {"sensor_height", c.sensor_height},
                                {"pixel_format", c.pixel_format},
                                {"pixel_formats", c.pixel_formats},
                                {"note", c.note}});
    }
    armcal::cli::writeJsonOutput(o.json, doc, policy);
  }
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "sources", "List the cameras this computer sees (V4L2, GigE/USB3 Vision) and the spec that opens each",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Looks at every /dev/video* that captures video (UVC webcams, capture cards: name, bus, current\n"
          "size, the fourcc formats it offers) and asks Aravis for GenICam cameras: GigE Vision cameras\n"
          "that answer discovery on any network interface (the loopback included) and USB3 Vision\n"
          "cameras. Each GenICam camera is opened briefly to read Width x Height, SensorWidth x\n"
          "SensorHeight and the PixelFormat entries it offers; one that answers but cannot be opened (held\n"
          "by another program, or outside this computer's subnet) is listed with a note. The first column\n"
          "is the source spec to give `track`, `capture` or a run config (docs/devices.md):\n"
          "  /dev/video0                          a V4L2 camera\n"
          "  aravis:Basler-22345678               a GenICam camera by id, serial, model or vendor-serial\n"
          "  aravis:192.168.1.20?fps=23&pixel_format=Mono8&exposure_us=5000&trigger=software\n"
          "A GigE camera missing from the list: check that its IP address is in the subnet of the network\n"
          "card it is plugged into (or open it by IP: aravis:<ip> is tried directly), and that no\n"
          "firewall drops UDP port 3956.\n"
          "Exit codes: 0 listed (also when none is found); 2 bad options.\n\n"
          "Examples:\n"
          "  armcal sources\n"
          "  armcal sources --no-v4l2 --json cameras.json");
      app.add_flag("--no-v4l2", o->no_v4l2, "Do not look at /dev/video*");
      app.add_flag("--no-aravis", o->no_aravis, "Do not run GenICam discovery");
      armcal::cli::addJsonOption(app, o->json, "Also write the list as JSON (armcal.sources v1)");
      app.add_flag("--force", o->force, "Overwrite an existing --json file");
      return [o]() { return run(*o); };
    },
    12);

}  // namespace
