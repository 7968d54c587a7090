// dtgcal serve --archive A.db --users USERS.yaml [--listen 127.0.0.1:8080] [--allow-remote]
//   [--interval-months N] [--spec SPEC.yaml] [--approve-pdf] [--secure-cookie] [--threads N]
// dtgcal serve --users USERS.yaml --add-user NAME --role ROLE [--signatory NAME --key FILE]
// The archive's web view (dtg/web/server.h, docs/web.md) until SIGINT or SIGTERM, which end it
// cleanly (the requests under way answered, exit 0); or a user added to the users file, the
// password read from standard input. The work is dtg_web's; this file declares, waits for the
// signal and prints.
#include <pthread.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <ctime>
#include <iostream>
#include <memory>
#include <thread>

#include "cli_common.h"
#include "dtg/error.h"
#include "dtg/hw/archive/sql_db.h"
#include "dtg/web/pg_authenticator.h"
#include "dtg/web/server.h"
#include "dtg/web/users_file.h"

namespace dtg::cli {

namespace {

struct ServeCliOptions {
  web::ServeRequest request;
  int interval_months = 0;  // 0: none recorded
  std::string add_user, role, signatory, key_file;
};

// One line of standard input, not echoed when it is a terminal.
std::string ReadPassword() {
  const bool tty = ::isatty(STDIN_FILENO);
  termios old{};
  if (tty) {
    std::cerr << "password for the new user: " << std::flush;
    ::tcgetattr(STDIN_FILENO, &old);
    termios quiet = old;
    quiet.c_lflag &= ~static_cast<tcflag_t>(ECHO);
    ::tcsetattr(STDIN_FILENO, TCSANOW, &quiet);
  }
  std::string line;
  std::getline(std::cin, line);
  if (tty) {
    ::tcsetattr(STDIN_FILENO, TCSANOW, &old);
    std::cerr << "\n";
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

int RunAddUser(const ServeCliOptions& o) {
  const std::optional<web::Role> role = web::RoleOf(o.role);
  if (!role)
    ThrowBadInput("cli.option", "--role must be viewer, operator, signatory or administrator");
  if ((*role == web::Role::kSignatory) != (!o.signatory.empty() && !o.key_file.empty()))
    ThrowBadInput("cli.option", *role == web::Role::kSignatory
                                    ? "a signatory needs --signatory (the lab file's name) and "
                                      "--key (the key file the server signs with)"
                                    : "--signatory and --key are for --role signatory only");
  web::UserEntry u{o.add_user, *role, web::HashPassword(ReadPassword()), o.signatory, o.key_file};
  web::AddUser(o.request.users_file, u);
  TextOut() << "added " << u.name << " (" << o.role << ") to " << o.request.users_file << "\n";
  return 0;
}

int RunServe(ServeCliOptions o) {
  if (!o.add_user.empty()) return RunAddUser(o);
  if (o.interval_months != 0) o.request.interval_months = o.interval_months;
  o.request.Validate();
  // SIGINT and SIGTERM are taken by this thread alone (sigtimedwait below): blocked before the
  // server's threads exist, so that every one of them inherits the mask.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  // A PostgreSQL archive: its logins sign in; a file: the users file's.
  std::unique_ptr<web::Authenticator> auth;
  if (hw::IsServerLocation(o.request.archive))
    auth = std::make_unique<web::PgLoginAuthenticator>(o.request.archive, o.request.users_file);
  else
    auth = std::make_unique<web::UsersFileAuthenticator>(o.request.users_file);
  web::WebServer server(o.request, std::move(auth));
  const int port = server.Bind();
  const web::ListenAddress a = web::ParseListen(o.request.listen);
  const std::string host = a.host.find(':') != std::string::npos ? "[" + a.host + "]" : a.host;
  TextOut() << "serving " << o.request.archive << " on http://" << host << ":" << port
            << "/ (Ctrl-C stops)" << std::endl;
  std::atomic<bool> ended{false};
  std::thread serving([&server, &ended] {
    server.Run();
    ended = true;
  });
  const timespec tick{0, 200'000'000};
  int signal = -1;
  while (signal < 0 && !ended) signal = sigtimedwait(&stop_signals, nullptr, &tick);
  server.Stop();
  serving.join();
  if (signal < 0)  // the listening socket failed under the server: not a stop anyone asked for
    throw Error(ErrorKind::kHardware, "serve.listen",
                "stopped listening on " + o.request.listen + " without a signal");
  TextOut() << "stopped (" << (signal == SIGINT ? "SIGINT" : "SIGTERM") << ")" << std::endl;
  return 0;
}

}  // namespace

void RegisterServe(CLI::App& app, Action* action);
const CommandRegistration kRegistration("serve", &RegisterServe);

void RegisterServe(CLI::App& app, Action* action) {
  auto o = std::make_shared<ServeCliOptions>();
  web::ServeRequest& r = o->request;
  CLI::App* sub = app.add_subcommand(
      "serve",
      "The archive's web view (docs/web.md): gyros with due dates, sessions with live progress, "
      "results and their certificates, history plots, passports, the audit trail; sign-in with "
      "roles from --users, approval by a signatory through the page. Loopback only unless "
      "--allow-remote (use a TLS reverse proxy). SIGINT or SIGTERM stop it (exit 0). With "
      "--add-user: add a user to the users file, the password read from standard input.");
  sub->add_option("--archive", r.archive, "session archive (A.db or postgresql://...)");
  sub->add_option("--users", r.users_file,
                  "users file (dtg-web-users/1: names, roles, Argon2id password hashes); "
                  "required for a SQLite archive. On PostgreSQL the database's logins sign in "
                  "and the file, when given, names the signatories' key files");
  sub->add_option("--listen", r.listen, "HOST:PORT to listen on (port 0: any free port)")
      ->capture_default_str();
  sub->add_flag("--allow-remote", r.allow_remote,
                "listen on an address that is not loopback (behind a TLS reverse proxy: "
                "docs/web.md#reverse-proxy)");
  sub->add_option("--interval-months", o->interval_months,
                  "the lab's recalibration interval: a gyro is due that long after its last "
                  "certificate (default: no interval recorded)");
  sub->add_option("--spec", r.spec_file,
                  "gyro specification (dtg-gyro-spec/1) of the drafts and approvals");
  sub->add_flag("--approve-pdf", r.approve_pdf,
                "an approval also prints and signs the PDF (headless Chromium)");
  sub->add_flag("--secure-cookie", r.secure_cookie,
                "mark the sign-in cookie Secure (HTTPS only; behind the TLS proxy)");
  sub->add_option("--threads", r.threads, "requests answered at once")->capture_default_str();
  sub->add_option("--add-user", o->add_user,
                  "add this user to --users (password from standard input) and exit");
  sub->add_option("--role", o->role, "with --add-user: viewer, operator, signatory, administrator");
  sub->add_option("--signatory", o->signatory,
                  "with --add-user --role signatory: the signatory's name in the lab file");
  sub->add_option("--key", o->key_file,
                  "with --add-user --role signatory: the key file (dtgcal keygen) the server signs "
                  "with, relative to the users file's folder or absolute");
  sub->callback([o, action] { *action = [o] { return RunServe(*o); }; });
}

}  // namespace dtg::cli
