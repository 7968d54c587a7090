// The `serve` workflow: the archive's web view (docs/web.md) over HTTP (cpp-httplib, Debian's
// libcpp-httplib-dev), server-rendered pages for the lab: gyros with their due dates, sessions
// with live progress, results with their certificates (approved, or as a draft), history plots,
// stand passports and the audit trail; sign-in through an Authenticator mapped to the roles, and
// approval by a signatory through the page, each form carrying the session's CSRF token. Every
// page reads the archive read-only (archive_reads.h); only an approval (report::Approve) and a
// draft (which takes its certificate number) write. Never prints.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "dtg/request_checks.h"
#include "dtg/web/authenticator.h"

namespace dtg::web {

// A lab's recalibration interval, months (a gyro is due again that long after its certificate).
inline constexpr Range kIntervalRange_months{1, 120};
// Threads that answer requests at once (each held by one connection while it is kept alive).
inline constexpr Range kThreadsRange{1, 256};

// Request fields (dtg/error.h): archive, listen, allow_remote, users_file, interval_months,
// spec_file, approve_pdf, secure_cookie, threads.
struct ServeRequest {
  std::string archive;
  std::string listen = "127.0.0.1:8080";  // HOST:PORT; port 0: any free port
  // The pages are only for this machine unless this is set: a lab network reaches them through a
  // TLS reverse proxy (docs/web.md#reverse-proxy).
  bool allow_remote = false;
  // users_file.h; required for a SQLite archive. On PostgreSQL the database's logins sign in
  // (pg_authenticator.h) and the file, when given, names the signatories' key files.
  std::string users_file;
  std::optional<int> interval_months;  // the lab's recalibration interval; none: not recorded
  std::string spec_file;               // the gyro specification of drafts and approvals
  bool approve_pdf = false;            // an approval also prints and signs the PDF (Chromium)
  bool secure_cookie = false;          // the cookie is sent over HTTPS only (behind the proxy)
  int threads = 16;
  // Throws dtg::Error (bad input, request.<field>): archive given, users_file for a SQLite archive,
  // listen as ParseListen reads it and loopback unless allow_remote, interval_months and threads in
  // range.
  void Validate() const;
};

struct ListenAddress {
  std::string host;
  int port = 0;
};
// "HOST:PORT" or "[V6]:PORT". Throws dtg::Error (bad input, request.listen).
ListenAddress ParseListen(const std::string& listen);
// 127.0.0.0/8, ::1 or localhost.
bool IsLoopback(const std::string& host);

class WebServer {
 public:
  // Throws as Validate, and as the archive does when it cannot be read (a missing file,
  // archive.not-an-archive).
  WebServer(const ServeRequest& request, std::unique_ptr<Authenticator> authenticator);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;
  // Binds the listening socket; returns the port (the one chosen for port 0). Throws dtg::Error
  // (hardware kind: exit 4, `serve.listen`) when the address cannot be bound (in use, not this
  // machine's).
  int Bind();
  // Answers requests until Stop (from another thread); returns once the requests under way are
  // answered.
  void Run();
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dtg::web
