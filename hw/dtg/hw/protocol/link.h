// The host side of the wire: a byte stream to the stand's controller over TCP or a serial port
// (standalone Asio), with a timeout on every operation. Failures are dtg::Error (hardware) with
// ids "link.lost" (closed, reset, cannot connect), "link.timeout", "link.garbled" (bad CRC or an
// unparseable frame): IsLinkError() is true for all of them, so the caller may reconnect.
#pragma once

#include <memory>
#include <string>

namespace dtg::hw::protocol {

class Link {
 public:
  virtual ~Link() = default;
  virtual void Open(double timeout_s) = 0;
  virtual void Close() = 0;
  virtual void Write(const std::string& bytes, double timeout_s) = 0;
  // One framed reply (line or block, see codec.h), CRC checked; returns the payload (for a block:
  // the data). `is_block` tells which.
  virtual std::string ReadReply(double timeout_s, bool* is_block) = 0;
  virtual std::string Name() const = 0;
};

std::unique_ptr<Link> MakeTcpLink(const std::string& host, const std::string& port);
std::unique_ptr<Link> MakeSerialLink(const std::string& device, unsigned baud);

}  // namespace dtg::hw::protocol
