#include "dtg/hw/protocol/link.h"

#include <algorithm>
#include <asio.hpp>
#include <chrono>
#include <cstdio>

#include "dtg/hw/hw_error.h"
#include "dtg/hw/protocol/codec.h"

namespace dtg::hw::protocol {

namespace {

std::chrono::steady_clock::duration Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

// One implementation for both streams: asynchronous operations run for at most the timeout.
template <typename Stream>
class AsioLink : public Link {
 public:
  AsioLink() = default;

  void Write(const std::string& bytes, double timeout_s) override {
    RequireOpen();
    asio::error_code result = asio::error::would_block;
    asio::async_write(*stream_, asio::buffer(bytes),
                      [&](const asio::error_code& ec, std::size_t) { result = ec; });
    Run(timeout_s, &result, "write");
  }

  std::string ReadReply(double timeout_s, bool* is_block) override {
    RequireOpen();
    const auto deadline = std::chrono::steady_clock::now() + Seconds(timeout_s);
    for (;;) {
      const long n = ReplyFrameLength(buffer_);
      if (n < 0) {
        buffer_.clear();
        ThrowHardware("link.garbled", Name() + ": unparseable reply frame");
      }
      if (n > 0) {
        std::string frame = buffer_.substr(0, static_cast<std::size_t>(n));
        buffer_.erase(0, static_cast<std::size_t>(n));
        return Unframe(frame, is_block);
      }
      const double left_s =
          std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
      if (left_s <= 0) ThrowHardware("link.timeout", Name() + ": no reply within the timeout");
      char chunk[8192];
      std::size_t got = 0;
      asio::error_code result = asio::error::would_block;
      stream_->async_read_some(asio::buffer(chunk), [&](const asio::error_code& ec, std::size_t n) {
        result = ec;
        got = n;
      });
      Run(left_s, &result, "read");
      buffer_.append(chunk, got);
    }
  }

  void Close() override {
    if (stream_) {
      asio::error_code ignored;
      stream_->close(ignored);
    }
    stream_.reset();
    buffer_.clear();
  }

 protected:
  void RequireOpen() {
    if (!stream_) ThrowHardware("link.lost", Name() + ": not connected");
  }

  // Runs the io_context until `*result` is set or the timeout passes (then cancels).
  void Run(double timeout_s, asio::error_code* result, const char* what) {
    io_.restart();
    io_.run_for(Seconds(timeout_s));
    if (*result == asio::error::would_block) {
      asio::error_code ignored;
      stream_->cancel(ignored);
      io_.restart();
      io_.run();
      Close();
      ThrowHardware("link.timeout", Name() + ": " + what + " timed out");
    }
    if (*result) {
      const std::string message = result->message();
      Close();
      ThrowHardware("link.lost", Name() + ": " + what + " failed: " + message);
    }
  }

  std::string Unframe(const std::string& frame, bool* is_block) {
    std::string payload;
    if (UnframeReply(frame, &payload, is_block)) return payload;
    if (*is_block) ThrowHardware("link.garbled", Name() + ": block reply failed its CRC");
    ThrowHardware("link.garbled", Name() + ": reply '" +
                                      frame.substr(0, std::min<std::size_t>(frame.size() - 1, 60)) +
                                      "' failed its CRC");
  }

  asio::io_context io_;
  std::unique_ptr<Stream> stream_;
  std::string buffer_;
};

class TcpLink : public AsioLink<asio::ip::tcp::socket> {
 public:
  TcpLink(std::string host, std::string port) : host_(std::move(host)), port_(std::move(port)) {}
  std::string Name() const override { return "tcp:" + host_ + ":" + port_; }

  void Open(double timeout_s) override {
    Close();
    asio::error_code ec;
    asio::ip::tcp::resolver resolver(io_);
    const auto endpoints = resolver.resolve(host_, port_, ec);
    if (ec) ThrowHardware("link.lost", Name() + ": cannot resolve: " + ec.message());
    stream_ = std::make_unique<asio::ip::tcp::socket>(io_);
    asio::error_code result = asio::error::would_block;
    asio::async_connect(
        *stream_, endpoints,
        [&](const asio::error_code& e, const asio::ip::tcp::endpoint&) { result = e; });
    Run(timeout_s, &result, "connect");
    stream_->set_option(asio::ip::tcp::no_delay(true), ec);
  }

 private:
  std::string host_, port_;
};

class SerialLink : public AsioLink<asio::serial_port> {
 public:
  SerialLink(std::string device, unsigned baud) : device_(std::move(device)), baud_(baud) {}
  std::string Name() const override { return "serial:" + device_; }

  void Open(double) override {
    Close();
    stream_ = std::make_unique<asio::serial_port>(io_);
    asio::error_code ec;
    stream_->open(device_, ec);
    if (!ec) stream_->set_option(asio::serial_port::baud_rate(baud_), ec);
    if (!ec) stream_->set_option(asio::serial_port::character_size(8), ec);
    if (!ec) stream_->set_option(asio::serial_port::parity(asio::serial_port::parity::none), ec);
    if (!ec)
      stream_->set_option(asio::serial_port::stop_bits(asio::serial_port::stop_bits::one), ec);
    if (!ec)
      stream_->set_option(asio::serial_port::flow_control(asio::serial_port::flow_control::none),
                          ec);
    if (ec) {
      stream_.reset();
      ThrowHardware("link.lost", Name() + ": cannot open: " + ec.message());
    }
  }

 private:
  std::string device_;
  unsigned baud_;
};

}  // namespace

std::unique_ptr<Link> MakeTcpLink(const std::string& host, const std::string& port) {
  return std::make_unique<TcpLink>(host, port);
}

std::unique_ptr<Link> MakeSerialLink(const std::string& device, unsigned baud) {
  return std::make_unique<SerialLink>(device, baud);
}

}  // namespace dtg::hw::protocol
