#include "host_device.h"

#include "dtg/hw/protocol/codec.h"

namespace dtg::firmware::test {

fw_host_options DefaultHostOptions() {
  fw_host_options o;
  fw_host_default_options(&o);
  return o;
}

HostDevice::HostDevice(const fw_host_options& options) {
  fw_host_start(&options, &HostDevice::Sink, this);
}

void HostDevice::Sink(void* context, unsigned char byte) {
  static_cast<HostDevice*>(context)->output_.push_back(static_cast<char>(byte));
}

std::string HostDevice::Exchange(const std::string& bytes, double limit_s) {
  output_.clear();
  fw_host_feed(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  fw_host_run(limit_s);
  return output_;
}

std::vector<Reply> HostDevice::Command(const std::string& line, double limit_s) {
  return SplitReplies(Exchange(line + "\n", limit_s));
}

std::string HostDevice::Query(const std::string& line, double limit_s) {
  const std::vector<Reply> r = Command(line, limit_s);
  return r.size() == 1 && r[0].crc_ok ? r[0].payload : "";
}

std::vector<Reply> SplitReplies(const std::string& stream) {
  std::vector<Reply> out;
  std::string rest = stream;
  for (;;) {
    const long n = hw::protocol::ReplyFrameLength(rest);
    if (n <= 0) break;
    Reply r;
    r.frame = rest.substr(0, static_cast<std::size_t>(n));
    rest.erase(0, static_cast<std::size_t>(n));
    r.crc_ok = hw::protocol::UnframeReply(r.frame, &r.payload, &r.block);
    out.push_back(r);
  }
  if (!rest.empty()) out.push_back({rest, "", false, false});  // a partial frame: never valid
  return out;
}

}  // namespace dtg::firmware::test
