#include "dtg/hw/protocol/emulator_server.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <asio.hpp>
#include <chrono>
#include <deque>
#include <thread>
#include <utility>

#include "dtg/error.h"
#include "dtg/hw/hw_error.h"
#include "dtg/hw/protocol/codec.h"
#include "dtg/hw/protocol/line_assembler.h"

namespace dtg::hw::protocol {

using asio::ip::tcp;

// One TCP connection. Commands are answered one at a time: the next line is taken only after
// the previous reply is written, and more bytes are read only when no line is waiting, so a
// client that sends without reading holds at most one read's worth of lines here.
struct EmulatorServer::Client {
  Client(asio::io_context& io, tcp::socket s) : socket(std::move(s)), idle(io) {}
  tcp::socket socket;
  asio::steady_timer idle;
  LineAssembler lines;
  std::deque<AssembledLine> waiting;
  std::array<char, 65536> received;
  std::string reply;
  bool open = true;
};

struct EmulatorServer::Impl {
  asio::io_context io;
  std::unique_ptr<tcp::acceptor> acceptor;
  std::shared_ptr<Client> active;  // the client that drives the stand
  // A client that connected after `active` had hung up (its end of stream received, not yet
  // read): it is served as soon as `active`'s last replies are written and its session ends.
  std::shared_ptr<Client> next;
  int pty_master = -1;
  int pty_slave = -1;  // kept open so the master never sees a hang-up between clients
  std::chrono::steady_clock::time_point drop_until{};
};

EmulatorServer::EmulatorServer(std::unique_ptr<SimRig> rig, FaultSpec faults, bool base_command,
                               double idle_timeout_s)
    : impl_(std::make_unique<Impl>()),
      rig_(std::move(rig)),
      faults_(faults),
      garble_rng_(faults.garble_seed),
      idle_timeout_s_(idle_timeout_s) {
  auto firmware = std::make_unique<DeviceFirmware>(*rig_, base_command);
  firmware->Reset();
  device_ = std::move(firmware);
}

EmulatorServer::EmulatorServer(std::unique_ptr<ProtocolDevice> device, FaultSpec faults,
                               double idle_timeout_s)
    : impl_(std::make_unique<Impl>()),
      device_(std::move(device)),
      faults_(faults),
      garble_rng_(faults.garble_seed),
      idle_timeout_s_(idle_timeout_s) {}

EmulatorServer::~EmulatorServer() {
  if (impl_->pty_master >= 0) close(impl_->pty_master);
  if (impl_->pty_slave >= 0) close(impl_->pty_slave);
}

namespace {

// The request field `address` (HOST:PORT) at fault.
[[noreturn]] void BadAddress(const std::string& address, const std::string& why) {
  ThrowBadField("emulator.address", RequestField("address") + " '" + address + "'" + why,
                {"address", address, "127.0.0.1:PORT", "", {}});
}

// True when the peer of `socket` has closed or shut down its sending side (its FIN or a reset
// has arrived), whether or not this server has read up to it yet. On loopback the FIN of a
// client's close() is queued before the handshake of its next connect(), so a client that closed
// and reconnected is seen as gone here (0 busy replies in 60,000 such cycles).
bool PeerHungUp(tcp::socket& socket) {
  pollfd p{socket.native_handle(), POLLRDHUP, 0};
  return poll(&p, 1, 0) > 0 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR)) != 0;
}

}  // namespace

std::string EmulatorServer::ListenTcp(const std::string& address) {
  const std::size_t colon = address.rfind(':');
  if (colon == std::string::npos) BadAddress(address, " is not HOST:PORT");
  const std::string host = address.substr(0, colon);
  const std::string port = address.substr(colon + 1);
  asio::error_code ec;
  const asio::ip::address ip = asio::ip::make_address(host == "localhost" ? "127.0.0.1" : host, ec);
  if (ec || !ip.is_loopback())
    BadAddress(address,
               ": the emulator only listens on a loopback address (127.0.0.1 or ::1), "
               "not '" +
                   host + "'");
  unsigned long port_number = 0;
  try {
    port_number = std::stoul(port);
  } catch (...) {
    port_number = 70000;
  }
  if (port_number > 65535) BadAddress(address, ": bad port '" + port + "'");
  const asio::ip::tcp::endpoint endpoint(ip, static_cast<unsigned short>(port_number));
  impl_->acceptor = std::make_unique<asio::ip::tcp::acceptor>(impl_->io);
  impl_->acceptor->open(endpoint.protocol(), ec);
  if (!ec) impl_->acceptor->set_option(asio::ip::tcp::acceptor::reuse_address(true), ec);
  if (!ec) impl_->acceptor->bind(endpoint, ec);
  // A backlog, so that clients arriving together are all accepted (and told busy) at once.
  if (!ec) impl_->acceptor->listen(64, ec);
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
  std::string reply = device_->Handle(line);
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
  AcceptNext();
  impl_->io.run();  // single-threaded: the firmware sees one command at a time
}

void EmulatorServer::AcceptNext() {
  impl_->acceptor->async_accept([this](asio::error_code ec, tcp::socket socket) {
    if (ec) {
      // Out of descriptors and the like: try again shortly rather than spin.
      auto retry = std::make_shared<asio::steady_timer>(impl_->io, std::chrono::milliseconds(100));
      retry->async_wait([this, retry](asio::error_code) { AcceptNext(); });
      return;
    }
    auto client = std::make_shared<Client>(impl_->io, std::move(socket));
    // A waiting client that has left meanwhile without a command gives up its place (one that
    // sent commands before hanging up is still owed their replies: it keeps it).
    asio::error_code unread_ec;
    if (impl_->next && PeerHungUp(impl_->next->socket) &&
        impl_->next->socket.available(unread_ec) == 0) {
      const std::shared_ptr<Client> gone = impl_->next;  // Close resets impl_->next
      Close(gone);
    }
    if (std::chrono::steady_clock::now() < impl_->drop_until) {
      Close(client);  // link down: refuse
    } else if (!impl_->active) {
      Activate(client);
    } else if (!impl_->next && PeerHungUp(impl_->active->socket)) {
      // The session's client has hung up, but its end of stream (and maybe some commands before
      // it) is still to be read: the busy reply is for a client that is still connected, so this
      // one waits until that session is released (Close) instead.
      impl_->next = client;
    } else {
      Refuse(client);
    }
    AcceptNext();
  });
}

void EmulatorServer::Activate(const std::shared_ptr<Client>& client) {
  asio::error_code ignored;
  client->socket.set_option(tcp::no_delay(true), ignored);
  impl_->active = client;
  ArmIdle(client);
  ReadMore(client);
}

void EmulatorServer::Refuse(std::shared_ptr<Client> client) {
  // Not queued in SYST:ERR?: the queue belongs to the client that drives the stand.
  client->reply = FrameLine(kBusyPayload);
  asio::async_write(client->socket, asio::buffer(client->reply),
                    [this, client](asio::error_code, std::size_t) { Close(client); });
}

void EmulatorServer::ArmIdle(const std::shared_ptr<Client>& client) {
  if (!(idle_timeout_s_ > 0.0)) return;
  client->idle.expires_after(std::chrono::duration_cast<asio::steady_timer::duration>(
      std::chrono::duration<double>(idle_timeout_s_)));
  client->idle.async_wait([this, client](asio::error_code ec) {
    // A wait cancelled by re-arming, or one whose expiry was moved on after it had fired.
    if (ec || !client->open || client->idle.expiry() > asio::steady_timer::clock_type::now())
      return;
    Close(client);
  });
}

void EmulatorServer::ReadMore(const std::shared_ptr<Client>& client) {
  client->socket.async_read_some(
      asio::buffer(client->received), [this, client](asio::error_code ec, std::size_t n) {
        if (ec || !client->open) return Close(client);
        ArmIdle(client);
        for (AssembledLine& line : client->lines.Feed(client->received.data(), n))
          client->waiting.push_back(std::move(line));
        Process(client);
      });
}

void EmulatorServer::Process(const std::shared_ptr<Client>& client) {
  if (!client->open) return;
  if (client->waiting.empty()) return ReadMore(client);
  const AssembledLine line = std::move(client->waiting.front());
  client->waiting.pop_front();
  if (DropNow()) return Close(client);  // the socket closes: the client sees the link go
  client->reply = line.too_long ? device_->LineTooLong(kMaxCommandLine) : Reply(line.text);
  asio::async_write(client->socket, asio::buffer(client->reply),
                    [this, client](asio::error_code ec, std::size_t) {
                      if (ec) return Close(client);
                      ArmIdle(client);
                      Process(client);
                    });
}

void EmulatorServer::Close(const std::shared_ptr<Client>& client) {
  client->open = false;
  asio::error_code ignored;
  client->idle.cancel();
  client->socket.shutdown(tcp::socket::shutdown_both, ignored);
  client->socket.close(ignored);
  if (impl_->next == client) impl_->next.reset();
  if (impl_->active != client) return;
  impl_->active.reset();
  if (!impl_->next) return;
  const std::shared_ptr<Client> waiting = std::exchange(impl_->next, nullptr);
  if (std::chrono::steady_clock::now() < impl_->drop_until)
    Close(waiting);  // the session ended in a link drop: the link is down for it too
  else
    Activate(waiting);
}

void EmulatorServer::ServePty() {
  LineAssembler lines;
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
      lines.Clear();
      continue;
    }
    for (const AssembledLine& line : lines.Feed(chunk, static_cast<std::size_t>(n))) {
      if (DropNow()) {
        lines.Clear();
        break;
      }
      const std::string reply =
          line.too_long ? device_->LineTooLong(kMaxCommandLine) : Reply(line.text);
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
