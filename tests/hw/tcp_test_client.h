// A blocking loopback TCP client for the emulator tests: raw bytes out, reply lines in, every
// wait bounded by poll so that a broken server fails the test instead of hanging it.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace dtg::hw::test {

class TcpTestClient {
 public:
  // "127.0.0.1:PORT"
  explicit TcpTestClient(const std::string& address) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(std::stoi(address.substr(address.rfind(':') + 1))));
    inet_pton(AF_INET, address.substr(0, address.rfind(':')).c_str(), &a.sin_addr);
    if (fd_ < 0 || connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error("cannot connect to " + address);
  }
  ~TcpTestClient() { Close(); }
  TcpTestClient(const TcpTestClient&) = delete;
  TcpTestClient& operator=(const TcpTestClient&) = delete;

  void Close() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }
  // Shuts down the sending side only (a FIN; replies can still be read), as `printf ... | nc`.
  void ShutdownSending() { shutdown(fd_, SHUT_WR); }
  // Sends all bytes; false when the peer closed.
  bool Send(const std::string& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }
  // One line including its '\n'; "" on EOF or after timeout_s (eof() tells which).
  std::string ReadLine(double timeout_s) {
    for (;;) {
      const std::size_t eol = pending_.find('\n');
      if (eol != std::string::npos) {
        const std::string line = pending_.substr(0, eol + 1);
        pending_.erase(0, eol + 1);
        return line;
      }
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(timeout_s * 1000)) <= 0) return "";
      char chunk[65536];
      const ssize_t n = recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) {
        eof_ = true;
        return "";
      }
      pending_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  bool eof() const { return eof_; }

 private:
  int fd_ = -1;
  std::string pending_;
  bool eof_ = false;
};

}  // namespace dtg::hw::test
