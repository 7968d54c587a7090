#include "dtg/hw/protocol/emulator_server.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <asio.hpp>
#include <chrono>
#include <thread>

#include "dtg/error.h"
#include "dtg/hw/hw_error.h"

namespace dtg::hw::protocol {

struct EmulatorServer::Impl {
  asio::io_context io;
  std::unique_ptr<asio::ip::tcp::acceptor> acceptor;
  int pty_master = -1;
  int pty_slave = -1;  // kept open so the master never sees a hang-up between clients
  std::chrono::steady_clock::time_point drop_until{};
};

EmulatorServer::EmulatorServer(std::unique_ptr<SimRig> rig, FaultSpec faults, bool base_command)
    : impl_(std::make_unique<Impl>()),
      rig_(std::move(rig)),
      firmware_(*rig_, base_command),
      faults_(faults),
      garble_rng_(faults.garble_seed) {
  firmware_.Reset();
}

EmulatorServer::~EmulatorServer() {
  if (impl_->pty_master >= 0) close(impl_->pty_master);
  if (impl_->pty_slave >= 0) close(impl_->pty_slave);
}

std::string EmulatorServer::ListenTcp(const std::string& address) {
  const std::size_t colon = address.rfind(':');
  if (colon == std::string::npos)
    ThrowBadInput("emulator.address", "--tcp HOST:PORT, not '" + address + "'");
  const std::string host = address.substr(0, colon);
  const std::string port = address.substr(colon + 1);
  asio::error_code ec;
  const asio::ip::address ip = asio::ip::make_address(host == "localhost" ? "127.0.0.1" : host, ec);
  if (ec || !ip.is_loopback())
    ThrowBadInput("emulator.address",
                  "--tcp: the emulator only listens on a loopback address "
                  "(127.0.0.1 or ::1), not '" +
                      host + "'");
  unsigned long port_number = 0;
  try {
    port_number = std::stoul(port);
  } catch (...) {
    port_number = 70000;
  }
  if (port_number > 65535) ThrowBadInput("emulator.address", "--tcp: bad port '" + port + "'");
  const asio::ip::tcp::endpoint endpoint(ip, static_cast<unsigned short>(port_number));
  impl_->acceptor = std::make_unique<asio::ip::tcp::acceptor>(impl_->io);
  impl_->acceptor->open(endpoint.protocol(), ec);
  if (!ec) impl_->acceptor->set_option(asio::ip::tcp::acceptor::reuse_address(true), ec);
  if (!ec) impl_->acceptor->bind(endpoint, ec);
  if (!ec) impl_->acceptor->listen(1, ec);
  if (ec) ThrowHardware("emulator.listen", "cannot listen on " + address + ": " + ec.message());
  const asio::ip::tcp::endpoint bound = impl_->acceptor->local_endpoint();
  return bound.address().to_string() + ":" + std::to_string(bound.port());
}

std::string EmulatorServer::OpenPty() {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0)
    ThrowHardware("emulator.pty", "cannot open a pseudo-terminal");
  const char* name = ptsname(master);
  if (!name) ThrowHardware("emulator.pty", "no pseudo-terminal name");
  const std::string path = name;
  const int slave = open(path.c_str(), O_RDWR | O_NOCTTY);
  if (slave < 0) ThrowHardware("emulator.pty", "cannot open " + path);
  // Raw: the protocol carries binary blocks; no echo, no line editing, no CR/LF translation.
  termios tio{};
  tcgetattr(slave, &tio);
  cfmakeraw(&tio);
  tcsetattr(slave, TCSANOW, &tio);
  impl_->pty_master = master;
  impl_->pty_slave = slave;
  return path;
}

bool EmulatorServer::DropNow() {
  ++requests_;
  if (dropped_ || !faults_.link_drop_after_requests ||
      requests_ <= *faults_.link_drop_after_requests)
    return false;
  dropped_ = true;
  impl_->drop_until = std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(faults_.link_drop_for_s));
  return true;
}

std::string EmulatorServer::Reply(const std::string& line) {
  std::string reply = firmware_.Handle(line);
  if (faults_.garble_probability > 0.0 &&
      std::uniform_real_distribution<double>(0.0, 1.0)(garble_rng_) < faults_.garble_probability &&
      reply.size() > 6) {
    // Flip one bit of one byte before the CRC: what a noisy line does.
    const std::size_t at =
        std::uniform_int_distribution<std::size_t>(0, reply.size() - 7)(garble_rng_);
    reply[at] = static_cast<char>(reply[at] ^ 0x04);
  }
  return reply;
}

void EmulatorServer::Serve() {
  if (impl_->acceptor)
    ServeTcp();
  else
    ServePty();
}

void EmulatorServer::ServeTcp() {
  for (;;) {
    asio::ip::tcp::socket socket(impl_->io);
    asio::error_code ec;
    impl_->acceptor->accept(socket, ec);
    if (ec) continue;
    if (std::chrono::steady_clock::now() < impl_->drop_until) continue;  // link down: refuse
    socket.set_option(asio::ip::tcp::no_delay(true), ec);
    std::string buffer;
    for (;;) {
      const std::size_t n = asio::read_until(socket, asio::dynamic_buffer(buffer), '\n', ec);
      if (ec) break;
      const std::string line = buffer.substr(0, n - 1);
      buffer.erase(0, n);
      if (DropNow()) break;  // the socket closes: the client sees the link go
      asio::write(socket, asio::buffer(Reply(line)), ec);
      if (ec) break;
    }
  }
}

void EmulatorServer::ServePty() {
  std::string buffer;
  char chunk[4096];
  for (;;) {
    pollfd p{impl_->pty_master, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = read(impl_->pty_master, chunk, sizeof chunk);
    if (n <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    // A dropped serial line: bytes go nowhere, nothing comes back.
    if (std::chrono::steady_clock::now() < impl_->drop_until) {
      buffer.clear();
      continue;
    }
    buffer.append(chunk, static_cast<std::size_t>(n));
    std::size_t eol;
    while ((eol = buffer.find('\n')) != std::string::npos) {
      const std::string line = buffer.substr(0, eol);
      buffer.erase(0, eol + 1);
      if (DropNow()) {
        buffer.clear();
        break;
      }
      const std::string reply = Reply(line);
      std::size_t written = 0;
      while (written < reply.size()) {
        const ssize_t w = write(impl_->pty_master, reply.data() + written, reply.size() - written);
        if (w <= 0) break;
        written += static_cast<std::size_t>(w);
      }
    }
  }
}

}  // namespace dtg::hw::protocol
