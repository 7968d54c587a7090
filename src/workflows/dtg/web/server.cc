#include "dtg/web/server.h"

#include <arpa/inet.h>
#include <stdlib.h>
#include <sys/socket.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

#include "dtg/app/equipment.h"
#include "dtg/error.h"
#include "dtg/hw/archive/pg_db.h"
#include "dtg/report/approve.h"
#include "dtg/report/certificate.h"
#include "dtg/report/gyro_history.h"
#include "dtg/report/history_plot.h"
#include "dtg/report/report_writer.h"
#include "dtg/web/archive_reads.h"
#include "dtg/web/html.h"
#include "dtg/web/pages.h"
#include "dtg/web/sign_in_sessions.h"

// After the project's headers: httplib.h brings in system headers whose macros clash with Eigen's
// (included through the report's).
#include <httplib.h>

namespace dtg::web {

namespace {

constexpr const char* kCookie = "dtg_session";

// The page of a request may not be framed, sniffed or load anything from elsewhere; the inline
// style and the progress script are the pages' own.
const httplib::Headers& SecurityHeaders() {
  static const httplib::Headers h = {
      {"X-Content-Type-Options", "nosniff"},
      {"X-Frame-Options", "DENY"},
      {"Referrer-Policy", "same-origin"},
      {"Cache-Control", "no-store"},
      {"Content-Security-Policy",
       "default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; img-src 'self' "
       "data:; connect-src 'self'; form-action 'self'; frame-ancestors 'none'; base-uri 'none'"}};
  return h;
}

std::string CookieValue(const httplib::Request& req, const std::string& name) {
  const std::string header = req.get_header_value("Cookie");
  std::size_t pos = 0;
  while (pos < header.size()) {
    std::size_t end = header.find(';', pos);
    if (end == std::string::npos) end = header.size();
    std::string part = header.substr(pos, end - pos);
    const std::size_t first = part.find_first_not_of(' ');
    part = first == std::string::npos ? "" : part.substr(first);
    if (part.rfind(name + "=", 0) == 0) return part.substr(name.size() + 1);
    pos = end + 1;
  }
  return "";
}

// A cross-site form post carries an Origin naming another site: refused before the CSRF token
// is even looked at (the token is the check that counts; this one costs nothing).
bool SameOrigin(const httplib::Request& req) {
  const std::string origin = req.get_header_value("Origin");
  if (origin.empty() || origin == "null") return origin.empty();
  const std::size_t scheme = origin.find("://");
  return scheme != std::string::npos && origin.substr(scheme + 3) == req.get_header_value("Host");
}

// $DTGCAL_TODAY when set (app::Today: tests fix the date), else the UTC date.
std::string Today() { return app::Today(""); }

// `text` with the signed-in user's archive URI (which carries their password on PostgreSQL)
// spelled without the password.
std::string WithoutLogin(std::string text, const SignedIn& in) {
  const std::string& uri = in.who.archive;
  if (uri.empty()) return text;
  const std::string shown = hw::RedactedUri(uri);
  for (std::size_t p = text.find(uri); p != std::string::npos; p = text.find(uri, p + shown.size()))
    text.replace(p, uri.size(), shown);
  return text;
}

// A request field as the page's reader knows it: the approval form's field by its label, the
// server's own options (the spec, the archive) by the name they have on the command line.
std::string WebField(const FieldRef& ref) {
  if (ref.field == "amendment_reason") return "the reason for the amendment";
  if (ref.field == "spec_file") return "serve's --spec";
  if (ref.field == "lab_file")
    return "a lab file (dtgcal report --lab once: the archive keeps it for the pages)";
  if (ref.field == "key_file") return "the signatory's key file (the users file's key_file)";
  if (ref.field == "signatory") return "the users file's signatory name";
  return NeutralField(ref);
}

std::string ErrorText(const std::exception& e) {
  if (const auto* d = dynamic_cast<const Error*>(&e))
    return d->Render(WebField) + " [" + d->id() + "]";
  return e.what();
}

// A local path for a next= given to sign-in (never another site: no scheme, no //host).
std::string LocalPath(const std::string& next) {
  // A browser drops tabs and newlines from a URL ("/\t/evil" is "//evil"): no control character.
  const bool control = std::any_of(next.begin(), next.end(),
                                   [](char c) { return static_cast<unsigned char>(c) < 0x20; });
  if (next.empty() || next[0] != '/' || next.rfind("//", 0) == 0 || next.find('\\') != next.npos ||
      control)
    return "/gyros";
  return next;
}

}  // namespace

void ServeRequest::Validate() const {
  if (archive.empty())
    ThrowBadField("request.archive", "no archive given", {"archive", "", "", "", {}});
  // A PostgreSQL archive signs users in with their database logins (pg_authenticator.h).
  if (users_file.empty() && !hw::IsServerLocation(archive))
    ThrowBadField("request.users_file",
                  "no users file given: " + RequestField("users_file") +
                      " lists who may sign in (docs/web.md#users-file)",
                  {"users_file", "", "", "", {}});
  const ListenAddress a = ParseListen(listen);
  if (!allow_remote && !IsLoopback(a.host))
    ThrowBadField("request.listen",
                  RequestField("listen") + "=" + listen +
                      " is not this machine's loopback: the pages are served to this machine "
                      "only unless " +
                      RequestField("allow_remote", "true") +
                      " is given; on a lab network put them behind a TLS reverse proxy "
                      "(docs/web.md#reverse-proxy)",
                  {"listen", listen, "127.0.0.1, ::1, localhost", "", {{"allow_remote", "true"}}});
  if (interval_months)
    CheckInRange("request.interval_months", "interval_months", *interval_months,
                 kIntervalRange_months, "months");
  CheckInRange("request.threads", "threads", threads, kThreadsRange, "");
}

ListenAddress ParseListen(const std::string& listen) {
  auto bad = [&](const std::string& why) -> ListenAddress {
    ThrowBadField("request.listen",
                  RequestField("listen") + "=" + Excerpt(listen) + " " + why +
                      " (expected HOST:PORT, e.g. 127.0.0.1:8080)",
                  {"listen", listen, "HOST:PORT, PORT 0-65535", "", {}});
  };
  const std::size_t colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0) return bad("has no host and port");
  std::string host = listen.substr(0, colon);
  const std::string port = listen.substr(colon + 1);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  else if (host.find(':') != std::string::npos)
    return bad("has an IPv6 address without [ ]");
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != port.npos ||
      std::stoi(port) > 65535)
    return bad("has no port 0-65535");
  for (char c : host)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == ':'))
      return bad("has a host that is neither an address nor a name");
  return {host, std::stoi(port)};
}

bool IsLoopback(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) == 1) return (ntohl(a.s_addr) >> 24) == 127;
  return false;
}

struct WebServer::Impl {
  ServeRequest request;
  std::unique_ptr<Authenticator> auth;
  ListenAddress address;
  SignInSessions sessions;
  SignInThrottle throttle;
  httplib::Server http;
  std::mutex approve_mutex;  // one approval at a time: each takes the archive's write lock
  // Stop may come before, while or after Run starts listening (a signal, a test's teardown).
  std::atomic<bool> stop_requested{false}, run_started{false}, run_finished{false};

  std::optional<SignedIn> Who(const httplib::Request& req) {
    const std::string token = CookieValue(req, kCookie);
    return token.empty() ? std::nullopt : sessions.Find(token);
  }

  PageFrame Frame(const std::string& title, const SignedIn& in) {
    return {title, in.who.user, RoleName(in.who.role), in.csrf, ""};
  }

  void Html(httplib::Response& res, int status, const std::string& html) {
    res.status = status;
    res.set_content(html, "text/html; charset=utf-8");
  }

  void Refuse(httplib::Response& res, int status, const std::optional<SignedIn>& in,
              const std::string& title, const std::string& message) {
    PageFrame f = in ? Frame(title, *in) : PageFrame{title, "", "", "", ""};
    Html(res, status, Page(f, MessageBody(title, message)));
  }

  // A page for the signed-in: the sign-in page first for anyone else. `body` returns the HTML
  // body (and may set the frame's title and head); a dtg::Error from the archive is a 400 page.
  using Body = std::function<std::string(const httplib::Request&, const SignedIn&, PageFrame&,
                                         httplib::Response&)>;
  void Get(const std::string& pattern, Body body) {
    http.Get(pattern, [this, body](const httplib::Request& req, httplib::Response& res) {
      const std::optional<SignedIn> in = Who(req);
      if (!in) {
        res.set_redirect("/signin?next=" + UrlEncode(req.path), 303);
        return;
      }
      PageFrame frame = Frame("", *in);
      res.status = 200;
      try {
        const std::string html = body(req, *in, frame, res);
        if (!html.empty()) Html(res, res.status, Page(frame, html));
      } catch (const std::exception& e) {
        Refuse(res, 400, in, "Cannot show this page", WithoutLogin(ErrorText(e), *in));
      }
    });
  }

  // JSON for the signed-in; 401 for anyone else.
  void Api(const std::string& pattern,
           std::function<nlohmann::ordered_json(const httplib::Request&, int*)> body) {
    http.Get(pattern, [this, body](const httplib::Request& req, httplib::Response& res) {
      if (!Who(req)) {
        res.status = 401;
        res.set_content(R"({"error": "not signed in"})", "application/json");
        return;
      }
      int status = 200;
      try {
        const nlohmann::ordered_json j = body(req, &status);
        res.status = status;
        res.set_content(j.dump(), "application/json");
      } catch (const std::exception& e) {
        res.status = 400;
        res.set_content(nlohmann::ordered_json{{"error", ErrorText(e)}}.dump(), "application/json");
      }
    });
  }

  // A POST of the signed-in with the session's CSRF token; 403 for anyone else.
  void Post(const std::string& pattern, Body body) {
    http.Post(pattern, [this, body](const httplib::Request& req, httplib::Response& res) {
      const std::optional<SignedIn> in = Who(req);
      if (!in) return Refuse(res, 403, in, "Not signed in", "Sign in first.");
      if (!SameOrigin(req))
        return Refuse(res, 403, in, "Refused", "The form was posted from another site.");
      if (!req.has_param("csrf") || !SameSecret(req.get_param_value("csrf"), in->csrf))
        return Refuse(res, 403, in, "Refused",
                      "The form's token is missing or not this session's: reload the page and "
                      "submit it again.");
      PageFrame frame = Frame("", *in);
      res.status = 200;
      try {
        const std::string html = body(req, *in, frame, res);
        if (!html.empty()) Html(res, res.status, Page(frame, html));
      } catch (const std::exception& e) {
        Refuse(res, 400, in, "Refused", WithoutLogin(ErrorText(e), *in));
      }
    });
  }

  std::vector<SessionProgress> AllProgress(hw::Archive& a) {
    std::vector<SessionProgress> out;
    for (const hw::SessionRecord& s : a.Sessions()) out.push_back(ProgressOf(a, s));
    return out;
  }

  std::int64_t LatestOf(hw::Archive& a, const hw::SessionRecord& s) {
    const std::vector<hw::ResultRecord> r = a.Results(s.id);
    return r.empty() ? 0 : r.back().id;
  }

  // Result `id` and its session's latest result (0 when there is no such result): the approval
  // and the draft are of the latest only, as the report workflow certifies it.
  std::pair<std::optional<ResultRef>, std::int64_t> ResultAndLatest(std::int64_t id) {
    auto a = OpenForReading(request.archive);
    std::optional<ResultRef> ref = FindResult(*a, id);
    const std::int64_t latest = ref ? LatestOf(*a, ref->session) : 0;
    return {std::move(ref), latest};
  }

  std::string ResultPage(const httplib::Request& req, const SignedIn& in, PageFrame& f,
                         httplib::Response& res, const std::string& message) {
    const std::int64_t id = std::stoll(req.matches[1]);
    auto a = OpenForReading(request.archive);
    const std::optional<ResultRef> ref = FindResult(*a, id);
    f.title = "Result " + std::to_string(id);
    if (!ref) {
      res.status = 404;
      return MessageBody("No such result",
                         "The archive holds no result " + std::to_string(id) + ".");
    }
    ResultView v{*ref,   ApprovalsOf(*a, id), LatestOf(*a, ref->session), in.who.role, in.csrf,
                 message};
    return ResultBody(v);
  }

  std::string Approve(const httplib::Request& req, const SignedIn& in, PageFrame& f,
                      httplib::Response& res) {
    if (!CanApprove(in.who.role)) {
      res.status = 403;
      f.title = "Refused";
      return MessageBody("Refused",
                         "Only a signatory approves certificates; you are signed in as " +
                             RoleName(in.who.role) + ".");
    }
    const std::int64_t id = std::stoll(req.matches[1]);
    const auto [ref, latest] = ResultAndLatest(id);
    if (!ref || latest != id) {
      res.status = ref ? 409 : 404;
      return MessageBody("Refused", ref ? "Result " + std::to_string(id) +
                                              " is not its session's latest: its certificate is "
                                              "about result " +
                                              std::to_string(latest) + "."
                                        : "No such result.");
    }
    report::ApproveRequest r;
    // Written as the signed-in user (their own login on PostgreSQL): the database decides.
    r.report.certificate.archive = in.who.archive.empty() ? request.archive : in.who.archive;
    r.report.certificate.session = ref->session.name;
    r.report.certificate.spec_file = request.spec_file;
    r.report.pdf = request.approve_pdf;
    r.signatory = in.who.signatory;
    r.key_file = in.who.key_file;
    r.amendment_reason =
        req.has_param("amendment_reason") ? req.get_param_value("amendment_reason") : "";
    // Approve writes the files it signs into a folder; the archive keeps them (the approvals
    // table), so the folder is only a staging place, removed after.
    std::string folder =
        (std::filesystem::temp_directory_path() / "dtgcal-approve-XXXXXX").string();
    if (!::mkdtemp(folder.data()))
      ThrowBadInput("serve.approve", "cannot make a temporary folder for the approval");
    r.report.out_dir = folder + "/certificate";
    std::string number, message;
    try {
      std::lock_guard<std::mutex> lock(approve_mutex);
      number = report::Approve(r).certificate_number;
    } catch (const std::exception& e) {
      message = WithoutLogin(ErrorText(e), in);
    }
    std::error_code ignored;
    std::filesystem::remove_all(folder, ignored);
    if (!message.empty()) {
      res.status = 409;
      return ResultPage(req, in, f, res, "The approval was refused: " + message);
    }
    res.set_redirect("/certificates/" + UrlEncode(number), 303);
    return "";
  }

  void Routes() {
    http.set_default_headers(SecurityHeaders());
    SignInRoutes();
    GyroRoutes();
    SessionRoutes();
    ResultRoutes();
    RecordRoutes();
  }

  // /, sign-in and sign-out.
  void SignInRoutes() {
    http.Get("/", [](const httplib::Request&, httplib::Response& res) {
      res.set_redirect("/gyros", 303);
    });
    http.Get("/signin", [this](const httplib::Request& req, httplib::Response& res) {
      Html(res, 200,
           Page({"Sign in", "", "", "", ""},
                SignInBody(LocalPath(req.get_param_value("next")), "")));
    });
    http.Post("/signin", [this](const httplib::Request& req, httplib::Response& res) {
      const std::string user = req.get_param_value("user");
      const std::string next = LocalPath(req.get_param_value("next"));
      if (!SameOrigin(req))
        return Refuse(res, 403, std::nullopt, "Refused", "Another site's form.");
      if (!throttle.Allowed(user, req.remote_addr)) {
        Html(res, 429,
             Page({"Sign in", "", "", "", ""},
                  SignInBody(next, "Too many failed sign-ins: wait a few minutes.")));
        return;
      }
      const std::optional<Identity> who = auth->SignIn(user, req.get_param_value("password"));
      if (!who) {
        throttle.Failed(user, req.remote_addr);
        Html(res, 401,
             Page({"Sign in", "", "", "", ""}, SignInBody(next, "Wrong user name or password.")));
        return;
      }
      throttle.Succeeded(user);
      const std::string token = sessions.Open(*who);
      res.set_header("Set-Cookie", std::string(kCookie) + "=" + token +
                                       "; Path=/; HttpOnly; SameSite=Strict" +
                                       (request.secure_cookie ? "; Secure" : ""));
      res.set_redirect(next, 303);
    });
    Post("/signout",
         [this](const httplib::Request& req, const SignedIn&, PageFrame&, httplib::Response& res) {
           sessions.Close(CookieValue(req, kCookie));
           res.set_header("Set-Cookie",
                          std::string(kCookie) + "=; Path=/; HttpOnly; SameSite=Strict; Max-Age=0");
           res.set_redirect("/signin", 303);
           return std::string();
         });
  }

  // The gyros with their due dates, their history figures.
  void GyroRoutes() {
    Get("/gyros",
        [this](const httplib::Request&, const SignedIn&, PageFrame& f, httplib::Response&) {
          f.title = "Gyros";
          auto a = OpenForReading(request.archive);
          std::optional<report::LabFile> lab;
          std::string lab_error;
          try {
            lab = KeptLab(*a);
          } catch (const std::exception& e) {
            lab_error = "The lab file the archive keeps does not read: " + ErrorText(e);
          }
          return GyrosBody(GyroSummaries(*a, request.interval_months, Today()), lab, lab_error,
                           Today(), a->Equipment("instrument"));
        });
    Get(R"(/gyros/([^/]+)/history)",
        [this](const httplib::Request& req, const SignedIn&, PageFrame& f, httplib::Response&) {
          const std::string gyro = req.matches[1];
          f.title = "History of " + gyro;
          std::string error;
          try {
            report::ReadGyroHistory(request.archive, gyro);
          } catch (const std::exception& e) {
            error = ErrorText(e);
          }
          return HistoryBody(gyro, error);
        });
    http.Get(R"(/gyros/([^/]+)/history\.svg)",
             [this](const httplib::Request& req, httplib::Response& res) {
               if (!Who(req)) {
                 res.status = 401;
                 return;
               }
               try {
                 const std::string gyro = req.matches[1];
                 const report::GyroHistory h = report::ReadGyroHistory(request.archive, gyro);
                 res.set_content(report::HistorySvg(report::HistoryJson(h, gyro), "gyro " + gyro),
                                 "image/svg+xml");
               } catch (const std::exception& e) {
                 res.status = 400;
                 res.set_content(ErrorText(e), "text/plain; charset=utf-8");
               }
             });
  }

  // The sessions with their progress, as pages and as JSON.
  void SessionRoutes() {
    Get("/sessions",
        [this](const httplib::Request&, const SignedIn&, PageFrame& f, httplib::Response&) {
          f.title = "Sessions";
          auto a = OpenForReading(request.archive);
          const std::vector<SessionProgress> all = AllProgress(*a);
          for (const SessionProgress& p : all)
            if (p.session.state == "running" || p.session.state == "new") {
              f.head_extra = ProgressScript("/api/sessions", 2000) +
                             "<noscript><meta http-equiv=\"refresh\" content=\"5\"></noscript>";
              break;
            }
          return SessionsBody(all);
        });
    Get(R"(/sessions/(.+))",
        [this](const httplib::Request& req, const SignedIn&, PageFrame& f, httplib::Response& res) {
          const std::string name = req.matches[1];
          f.title = "Session " + name;
          auto a = OpenForReading(request.archive);
          const std::optional<hw::SessionRecord> s = a->FindSession(name);
          if (!s) {
            res.status = 404;
            return MessageBody("No such session", "The archive holds no session " + name + ".");
          }
          if (s->state == "running" || s->state == "new")
            f.head_extra = ProgressScript("/api/sessions/" + UrlEncode(name) + "/progress", 1000) +
                           "<noscript><meta http-equiv=\"refresh\" content=\"5\"></noscript>";
          return SessionBody(ProgressOf(*a, *s), a->Events(s->id), a->Results(s->id));
        });
    Api("/api/sessions", [this](const httplib::Request&, int*) {
      auto a = OpenForReading(request.archive);
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      for (const SessionProgress& p : AllProgress(*a)) list.push_back(ProgressJson(p));
      return list;
    });
    Api(R"(/api/sessions/(.+)/progress)", [this](const httplib::Request& req, int* status) {
      auto a = OpenForReading(request.archive);
      const std::optional<hw::SessionRecord> s = a->FindSession(req.matches[1]);
      if (!s) {
        *status = 404;
        return nlohmann::ordered_json{{"error", "no such session"}};
      }
      const SessionProgress p = ProgressOf(*a, *s);
      nlohmann::ordered_json j = ProgressJson(p);
      j["positions"] = PositionsJson(p);  // the session page's table, refreshed with the bar
      return j;
    });
  }

  // The results, their drafts, the approval and the approved certificates.
  void ResultRoutes() {
    Get("/results",
        [this](const httplib::Request&, const SignedIn&, PageFrame& f, httplib::Response&) {
          f.title = "Results";
          auto a = OpenForReading(request.archive);
          return ResultsBody(AllResults(*a), a->Approvals());
        });
    Get(R"(/results/(\d{1,18}))",
        [this](const httplib::Request& req, const SignedIn& in, PageFrame& f,
               httplib::Response& res) { return ResultPage(req, in, f, res, ""); });
    Get(R"(/results/(\d{1,18})/draft)", [this](const httplib::Request& req, const SignedIn& in,
                                               PageFrame& f, httplib::Response& res) {
      f.title = "Draft";
      if (!CanDraft(in.who.role)) {
        res.status = 403;
        return MessageBody("Refused",
                           "A draft takes its certificate number in the archive: an "
                           "operator, signatory or administrator builds it.");
      }
      const std::int64_t id = std::stoll(req.matches[1]);
      const auto [ref, latest] = ResultAndLatest(id);
      if (!ref || latest != id) {
        res.status = ref ? 409 : 404;
        return MessageBody("No draft",
                           ref ? "Result " + std::to_string(id) + " is not its session's latest."
                               : "No such result.");
      }
      report::CertificateRequest c;
      c.archive = in.who.archive.empty() ? request.archive : in.who.archive;
      c.session = ref->session.name;
      c.spec_file = request.spec_file;
      res.set_content(report::RenderCertificate(report::BuildCertificate(c), false).html,
                      "text/html; charset=utf-8");
      return std::string();
    });
    Post(R"(/results/(\d{1,18})/approve)",
         [this](const httplib::Request& req, const SignedIn& in, PageFrame& f,
                httplib::Response& res) { return Approve(req, in, f, res); });
    Get(R"(/certificates/([^/]+))",
        [this](const httplib::Request& req, const SignedIn&, PageFrame& f, httplib::Response& res) {
          auto a = OpenForReading(request.archive);
          const std::optional<hw::ApprovalRecord> ap = FindApproval(*a, req.matches[1]);
          if (!ap) {
            res.status = 404;
            f.title = "No such certificate";
            return MessageBody(f.title, "The archive holds no approved certificate " +
                                            std::string(req.matches[1]) + ".");
          }
          res.set_content(ap->html, "text/html; charset=utf-8");
          return std::string();
        });
    // The approved certificate's other files as signed, and its signature file: what
    // `dtgcal verify` checks (a file missing from the approval, the PDF without --approve-pdf,
    // is 404).
    Get(R"(/certificates/([^/]+)/certificate\.(sig|json|dcc\.xml|pdf))",
        [this](const httplib::Request& req, const SignedIn&, PageFrame& f, httplib::Response& res) {
          auto a = OpenForReading(request.archive);
          const std::optional<hw::ApprovalRecord> ap = FindApproval(*a, req.matches[1]);
          const std::string kind = req.matches[2];
          const std::string* body = !ap                 ? nullptr
                                    : kind == "json"    ? &ap->json
                                    : kind == "dcc.xml" ? &ap->dcc
                                    : kind == "pdf"     ? &ap->pdf
                                                        : nullptr;
          if (ap && kind == "sig") {
            res.set_content(ap->manifest + "signature " + ap->signature + "\n",
                            "text/plain; charset=utf-8");
            return std::string();
          }
          if (!body || body->empty()) {
            res.status = 404;
            f.title = "No such file";
            return MessageBody(f.title,
                               "The archive holds no such file of an approved certificate.");
          }
          res.set_content(*body, kind == "json"  ? "application/json"
                                 : kind == "pdf" ? "application/pdf"
                                                 : "application/xml");
          res.set_header("Content-Disposition",
                         "attachment; filename=\"certificate." + kind + "\"");
          return std::string();
        });
  }

  // The passports and the audit trail.
  void RecordRoutes() {
    Get("/passports",
        [this](const httplib::Request&, const SignedIn&, PageFrame& f, httplib::Response&) {
          f.title = "Passports";
          auto a = OpenForReading(request.archive);
          return PassportsBody(a->Passports(""));
        });
    Get(R"(/passports/([^/]+)/(\d{1,9}))",
        [this](const httplib::Request& req, const SignedIn&, PageFrame& f, httplib::Response& res) {
          auto a = OpenForReading(request.archive);
          const int version = std::stoi(req.matches[2]);
          for (const hw::PassportRecord& p : a->Passports(req.matches[1]))
            if (p.version == version) {
              f.title = "Passport " + p.stand_serial;
              return PassportBody(p);
            }
          res.status = 404;
          f.title = "No such passport";
          return MessageBody(f.title, "No such passport version.");
        });
    Get("/audit",
        [this](const httplib::Request&, const SignedIn&, PageFrame& f, httplib::Response&) {
          f.title = "Audit";
          auto a = OpenForReading(request.archive);
          return AuditBody(AuditTrail(*a));
        });
  }
};

WebServer::WebServer(const ServeRequest& request, std::unique_ptr<Authenticator> authenticator)
    : impl_(std::make_unique<Impl>()) {
  request.Validate();
  impl_->request = request;
  impl_->address = ParseListen(request.listen);
  impl_->auth = std::move(authenticator);
  OpenForReading(request.archive);  // a missing file or not an archive: refused before listening
  const int threads = request.threads;
  impl_->http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  impl_->http.set_payload_max_length(64 * 1024);  // forms only
  // The headers and the body are written separately: without TCP_NODELAY the body waits for the
  // client's delayed ACK of the headers, 40 ms on every answer of a kept-alive connection.
  impl_->http.set_tcp_nodelay(true);
  // SO_REUSEADDR only: cpp-httplib's default adds SO_REUSEPORT, with which a second serve on the
  // same port would bind too and share its connections instead of being told the port is in use.
  impl_->http.set_socket_options([](int sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  impl_->Routes();
}

WebServer::~WebServer() { Stop(); }

int WebServer::Bind() {
  const ListenAddress& a = impl_->address;
  errno = 0;
  const int port = a.port == 0 ? impl_->http.bind_to_any_port(a.host)
                               : (impl_->http.bind_to_port(a.host, a.port) ? a.port : -1);
  if (port <= 0) {
    const int err = errno;
    throw Error(ErrorKind::kHardware, "serve.listen",
                "cannot listen on " + impl_->request.listen +
                    (err == EADDRINUSE ? ": the port is in use (another server, or a serve still "
                                         "running); choose another with " +
                                             RequestField("listen")
                     : err ? std::string(": ") + std::strerror(err)
                           : std::string(": the address is not this "
                                         "machine's or the port is in use")));
  }
  return port;
}

void WebServer::Run() {
  impl_->run_started = true;
  if (!impl_->stop_requested) impl_->http.listen_after_bind();
  impl_->run_finished = true;
}

void WebServer::Stop() {
  if (!impl_) return;
  impl_->stop_requested = true;
  if (!impl_->run_started) return;  // Run will not listen now
  while (!impl_->run_finished && !impl_->http.is_running())
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  impl_->http.stop();
}

}  // namespace dtg::web
