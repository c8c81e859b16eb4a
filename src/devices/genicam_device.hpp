// Private to src/devices: one opened GenICam camera (an ArvCamera) whose feature access throws in
// armcal's words, naming the camera, the feature and the option that asked for it: InputError when
// the request does not fit the camera (no such feature or entry, read-only, out of range),
// DeviceError when the camera fails (cannot be opened or read, refuses a value it offered).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aravis_support.hpp"

namespace armcal {

/// One camera of Aravis's device list.
struct GenICamDeviceEntry {
  std::string id;        ///< Aravis device id ("Basler-22345678", "Aravis-Fake-GV01").
  std::string vendor;    ///< Vendor name.
  std::string model;     ///< Model name.
  std::string serial;    ///< Serial number.
  std::string address;   ///< IP address (GigE Vision), bus address (USB3 Vision).
  std::string protocol;  ///< "GigEVision", "USB3Vision", "Fake".
};

/// Runs Aravis's discovery (GigE Vision broadcast on every interface including loopback, USB3
/// Vision enumeration) and returns what answered.
std::vector<GenICamDeviceEntry> discoverGenICamDevices();

/// An opened camera (see the header comment). Not copyable.
class GenICamDevice {
 public:
  GenICamDevice(std::string spec, aravis::Owned<ArvCamera> camera, std::string label);
  GenICamDevice(GenICamDevice&&) noexcept;
  GenICamDevice& operator=(GenICamDevice&&) = delete;
  ~GenICamDevice();

  /// "Aravis Fake, serial GV01, 127.0.0.1".
  const std::string& label() const;
  /// True when the camera has `feature` and it is available now.
  bool has(const std::string& feature) const;
  /// Throws "camera '<spec>' (<label>) has no feature <feature> (needed for <for_what>)".
  [[noreturn]] void missing(const std::string& feature, const std::string& for_what) const;
  /// Sets an enumeration to `value`; an entry the camera lacks is named with the entries it has.
  void setEnum(const std::string& feature, const std::string& value, const std::string& for_what);
  /// Sets a float feature, checking writability and the camera's range first.
  void setFloat(const std::string& feature, double value, const std::string& for_what, const std::string& hint = "");
  /// Sets an integer feature, checking writability and the camera's range first.
  void setInteger(const std::string& feature, long value, const std::string& for_what, const std::string& hint = "");
  /// Sets a boolean feature.
  void setBoolean(const std::string& feature, bool value, const std::string& for_what);
  /// Executes a command feature.
  void execute(const std::string& feature, const std::string& for_what);
  /// Reads an integer feature (throws naming it when the camera cannot).
  std::int64_t getInteger(const std::string& feature) const;
  /// Reads an enumeration as its entry name.
  std::string getEnum(const std::string& feature) const;
  /// The entries an enumeration offers now, comma-separated.
  std::string enumEntries(const std::string& feature) const;
  /// Every entry an enumeration offers now.
  std::vector<std::string> enumEntryList(const std::string& feature) const;
  /// Current frame rate [frames/s], 0 when the camera does not say.
  double frameRate() const;
  /// Bytes per frame.
  std::size_t payload() const;
  /// Creates the stream (GigE Vision: packet size `packet_size`, or negotiated when 0).
  aravis::Owned<ArvStream> createStream(int packet_size = 0);
  /// Starts / stops acquisition.
  void startAcquisition();
  void stopAcquisition() noexcept;
  /// False when another program (or another source in this process) holds the camera's control
  /// channel: features can be read, not written, and it cannot stream to us.
  bool isController() const;
  /// True after the device reported that its control connection was lost.
  bool controlLost() const;

 private:
  struct State;
  [[noreturn]] void fail(const std::string& what) const;   // DeviceError
  [[noreturn]] void unfit(const std::string& what) const;  // InputError
  void requireWritable(const std::string& feature, const std::string& for_what, const std::string& hint) const;
  void requireInRange(const std::string& feature, const std::string& for_what, double value, double lo,
                      double hi) const;
  std::unique_ptr<State> s_;
};

/// Opens the camera `device` names (empty = the first found; else an id, serial, model,
/// "vendor-serial"; an IP address is opened directly, without discovery).
/// `spec` is the user's spec, for messages.
GenICamDevice openGenICamDevice(const std::string& spec, const std::string& device);

/// Opens a camera of discoverGenICamDevices() without running discovery again.
GenICamDevice openGenICamEntry(const std::string& spec, const GenICamDeviceEntry& entry);

}  // namespace armcal
