// The firmware's portable core on the host's simulated board (hw/firmware/host/fw_host.h), as the
// tests talk to it: bytes in, the device's output back, replies cut and CRC-checked by the host's
// own codec (hw/dtg/hw/protocol/codec.h), which shares no code with the core.
#pragma once

#include <string>
#include <vector>

#include "fw_host.h"

namespace dtg::firmware::test {

fw_host_options DefaultHostOptions();

// One reply as the host's link reads it.
struct Reply {
  std::string frame;    // as sent, '\n' included
  std::string payload;  // the line's text or the block's data
  bool block = false;
  bool crc_ok = false;
};

// The board is one per process: one HostDevice at a time.
class HostDevice {
 public:
  explicit HostDevice(const fw_host_options& options = DefaultHostOptions());
  // Sends `bytes` and runs the device until it has taken them and answers nothing more (or
  // limit_s of device time); returns what it sent meanwhile.
  std::string Exchange(const std::string& bytes, double limit_s = 2000.0);
  // One command line ('\n' added) and its replies.
  std::vector<Reply> Command(const std::string& line, double limit_s = 2000.0);
  // The one reply's payload ("" when there is not exactly one reply with a good CRC).
  std::string Query(const std::string& line, double limit_s = 2000.0);
  void Advance(double seconds) { fw_host_advance(seconds); }
  double Time_s() const { return fw_host_time_s(); }

 private:
  static void Sink(void* context, unsigned char byte);
  std::string output_;
};

// Cuts a byte stream into reply frames (protocol::ReplyFrameLength) and checks each CRC.
std::vector<Reply> SplitReplies(const std::string& stream);

}  // namespace dtg::firmware::test
