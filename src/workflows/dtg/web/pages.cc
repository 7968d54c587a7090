#include "dtg/web/pages.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <utility>

#include "dtg/web/html.h"

namespace dtg::web {

namespace {

// The label colour of a state (the word is there too, for paper in black and white); any other
// state (new, planned) is muted. The polling script colours the states it updates by this table.
constexpr std::pair<const char*, const char*> kStateClasses[] = {
    {"complete", "ok"}, {"running", "run"}, {"measuring", "run"},
    {"failed", "bad"},  {"aborted", "bad"}, {"interrupted", "warn"}};

const char* StateClass(const std::string& state) {
  for (const auto& [name, cls] : kStateClasses)
    if (state == name) return cls;
  return "muted";
}

// `field`: the attribute the polling script finds it by (data-field="state" for the session's
// state, data-pos="state" for a position's).
std::string StateTag(const std::string& state, const char* field = "data-field") {
  return "<span class=\"tag " + std::string(StateClass(state)) + "\" " + field + "=\"state\">" +
         Escape(state) + "</span>";
}

double Fraction(const SessionProgress& p) {
  return p.planned_samples > 0
             ? std::min(1.0, static_cast<double>(p.measured_samples) / p.planned_samples)
             : 0.0;
}

std::string Bar(double fraction) {
  return fmt::format(
      "<span class=\"t\"><span class=\"bar\"><span data-field=\"bar\" "
      "style=\"width:{:.1f}%\"></span></span>&nbsp;<span data-field=\"percent\">{:.0f}&nbsp;%"
      "</span></span>",
      100 * fraction, 100 * fraction);
}

// A serial such as SIM-STAND-1 on one line (a browser breaks it at the hyphen).
std::string Name(const std::string& text) {
  return "<span class=\"t\">" + Escape(text) + "</span>";
}

std::string Operator(const std::string& name) {
  return name.empty() ? "<span class=\"muted t\">not recorded</span>" : Escape(name);
}

// A JSON array of texts (a passport's sources) as "a, b"; another text as it is.
std::string Sources(const std::string& json) {
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, false);
  if (!j.is_array()) return Escape(json);
  std::string out;
  for (const nlohmann::json& e : j)
    out += (out.empty() ? "" : ", ") + Escape(e.is_string() ? e.get<std::string>() : e.dump());
  return out;
}

std::string SessionLink(const std::string& name) {
  return "<a href=\"/sessions/" + UrlEncode(name) + "\">" + Escape(name) + "</a>";
}

std::string ProgressCells(const SessionProgress& p) {
  return fmt::format(
      "<td class=\"num\"><span data-field=\"complete_positions\">{}</span> / {}</td>"
      "<td class=\"num\"><span data-field=\"measured_samples\">{}</span> / {}</td><td>{}</td>",
      p.complete_positions, p.planned_positions, p.measured_samples, p.planned_samples,
      Bar(Fraction(p)));
}

std::string Estimate(const nlohmann::json& e) {
  if (!e.is_object() || !e.contains("value")) return "-";
  std::string out = fmt::format("{:.6g}", e["value"].get<double>());
  if (e.contains("sigma") && e["sigma"].is_number())
    out += fmt::format(" &plusmn; {:.2g}", e["sigma"].get<double>());
  if (e.contains("unit")) out += " " + Escape(e["unit"].get<std::string>());
  if (e.contains("fitted") && e["fitted"] == false) out += " <span class=\"muted\">(held)</span>";
  return out;
}

}  // namespace

std::string SignInBody(const std::string& next, const std::string& message) {
  std::string out = "<h1>Sign in</h1>";
  if (!message.empty()) out += "<div class=\"box error\">" + Escape(message) + "</div>";
  out +=
      "<form class=\"box\" method=\"post\" action=\"/signin\">"
      "<input type=\"hidden\" name=\"next\" value=\"" +
      Escape(next) +
      "\"><label for=\"user\">User</label><input type=\"text\" id=\"user\" name=\"user\" "
      "autocomplete=\"username\" autofocus required>"
      "<label for=\"password\">Password</label><input type=\"password\" id=\"password\" "
      "name=\"password\" autocomplete=\"current-password\" required>"
      "<p><button type=\"submit\" id=\"signin\">Sign in</button></p></form>";
  return out;
}

std::string GyrosBody(const std::vector<GyroSummary>& gyros,
                      const std::optional<report::LabFile>& lab, const std::string& lab_error,
                      const std::string& today,
                      const std::vector<hw::EquipmentRecord>& instruments) {
  std::string out =
      "<h1>Gyros</h1><p class=\"muted\">Every gyro the archive's sessions name, with "
      "its last approved certificate and when it is due again (today: " +
      Escape(today) + ").</p>";
  if (gyros.empty())
    out += "<p>No session names a gyro yet.</p>";
  else {
    out +=
        "<table><tr><th>Gyro</th><th class=\"num\">Sessions</th><th class=\"num\">Results</th>"
        "<th>Last result</th><th>Last certificate</th><th>Due</th><th></th></tr>";
    for (const GyroSummary& g : gyros) {
      std::string due;
      if (!g.interval_months)
        due = "<span class=\"muted\">no interval recorded</span>";
      else if (g.last_certificate.empty())
        due = "<span class=\"warn\">no certificate yet</span>";
      else
        due = Escape(g.due) +
              (g.overdue ? " <span class=\"tag bad\">overdue</span>"
                         : " <span class=\"tag ok\">in date</span>") +
              fmt::format(" <span class=\"muted\">({} months, {})</span>", *g.interval_months,
                          g.registered ? "register" : "lab-wide interval");
      const std::string cert = g.last_certificate.empty()
                                   ? "<span class=\"muted\">none approved</span>"
                                   : "<a href=\"/certificates/" + UrlEncode(g.last_certificate) +
                                         "\">" + Escape(g.last_certificate) + "</a> " +
                                         Utc(g.last_certificate_utc);
      out += fmt::format(
          "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td><td>{}</td>"
          "<td>{}</td><td><a href=\"/gyros/{}/history\">history</a></td></tr>",
          Escape(g.serial) + (g.registered ? "<br><span class=\"muted\">" + Escape(g.model) + ", " +
                                                 Escape(g.owner) + "</span>"
                                           : std::string()),
          g.sessions, g.results, g.last_result_utc.empty() ? "-" : Utc(g.last_result_utc), cert,
          due, UrlEncode(g.serial));
    }
    out += "</table>";
  }
  out += "<h2>Current-measurement chain</h2>";
  if (!instruments.empty()) {
    out +=
        "<p class=\"muted\">The instruments of the archive's equipment register (their latest "
        "versions); certificates cite these.</p><table id=\"instruments\"><tr><th>Instrument</th>"
        "<th>Calibration</th><th>Due</th></tr>";
    for (const hw::EquipmentRecord& i : instruments)
      out += "<tr><td>" + Escape(i.serial) + ": " + Escape(i.description) + "</td><td>" +
             Escape(i.certificate) + " (" + Escape(i.issuer) + ")</td><td>" + Escape(i.due) +
             (i.due < today ? " <span class=\"tag bad\">overdue</span>"
                            : " <span class=\"tag ok\">in date</span>") +
             "</td></tr>";
    out += "</table>";
  } else if (!lab_error.empty())
    out += "<div class=\"box error\">" + Escape(lab_error) + "</div>";
  else if (!lab)
    out +=
        "<p class=\"muted\">The archive keeps no lab file (give --lab to certify or report).</p>";
  else if (lab->current_chain.empty())
    out += "<p class=\"muted\">" + Escape(lab->name) +
           "'s lab file lists no instrument and the equipment register holds none: no "
           "certificate can be issued until one of them names the chain.</p>";
  else {
    out += "<p class=\"muted\">The instruments of " + Escape(lab->name) +
           "'s lab file, as the archive keeps it.</p><table><tr><th>Instrument</th>"
           "<th>Calibration</th><th>Due</th></tr>";
    for (const report::LabInstrument& i : lab->current_chain)
      out += "<tr><td>" + Escape(i.instrument) + "</td><td>" + Escape(i.calibration) + "</td><td>" +
             Escape(i.due) +
             (i.due < today ? " <span class=\"tag bad\">overdue</span>"
                            : " <span class=\"tag ok\">in date</span>") +
             "</td></tr>";
    out += "</table>";
  }
  return out;
}

// Where samples the server lacks are: the stands' buffers of a session whose run lost it.
static std::string BufferNote(const SessionProgress& p) {
  std::string out;
  for (const hw::BufferState& b : p.buffers)
    out += " <span class=\"muted\" data-field=\"buffer\">" +
           (b.waiting ? fmt::format("{} sample(s) wait in the buffer ", b.waiting->samples)
                      : std::string("samples may wait in the buffer ")) +
           Escape(b.place.host + ":" + b.place.path) + "</span>";
  return out;
}

std::string SessionsBody(const std::vector<SessionProgress>& sessions) {
  std::string out = "<h1>Sessions</h1>";
  if (sessions.empty()) return out + "<p>The archive holds no session yet.</p>";
  out +=
      "<table><tr><th>Session</th><th>Gyro</th><th>Stand</th><th>Operator</th>"
      "<th>Created (UTC)</th><th>State</th><th class=\"num\">Positions</th>"
      "<th class=\"num\">Samples</th><th>Progress</th></tr>";
  for (const SessionProgress& p : sessions) {
    const hw::SessionRecord& s = p.session;
    out += "<tr data-progress=\"" + Escape(s.name) + "\"><td>" + SessionLink(s.name) + "</td><td>" +
           Name(s.gyro_serial) + "</td><td>" + Name(s.stand_serial) + "</td><td>" +
           Operator(s.operator_name) + "</td><td>" + Utc(s.created_utc) + "</td><td>" +
           StateTag(s.state) + (s.orphaned ? " <span class=\"muted\">(process gone)</span>" : "") +
           BufferNote(p) + "</td>" + ProgressCells(p) + "</tr>";
  }
  return out + "</table>";
}

std::string SessionBody(const SessionProgress& p, const std::vector<hw::EventRecord>& events,
                        const std::vector<hw::ResultRecord>& results) {
  const hw::SessionRecord& s = p.session;
  std::string out = "<h1>Session " + Escape(s.name) + "</h1>";
  out += "<table data-progress=\"" + Escape(s.name) + "\">";
  auto row = [&](const std::string& k, const std::string& v) {
    out += "<tr><th>" + k + "</th><td>" + v + "</td></tr>";
  };
  row("State",
      StateTag(s.state) + (s.orphaned ? " (its process is gone: resumable)" : "") + BufferNote(p));
  row("Progress", fmt::format("<span data-field=\"complete_positions\">{}</span> of {} positions, "
                              "<span data-field=\"measured_samples\">{}</span> of {} samples ",
                              p.complete_positions, p.planned_positions, p.measured_samples,
                              p.planned_samples) +
                      Bar(Fraction(p)));
  row("Gyro", Escape(s.gyro_serial));
  row("Stand", Escape(s.stand_serial));
  row("Plan", Escape(s.plan_name));
  row("Operator", Operator(s.operator_name));
  row("Backend", Escape(s.backend));
  row("Software", Escape(s.software_version));
  row("Created (UTC)", Escape(s.created_utc));
  row("Device time",
      fmt::format("{:.0f} s of {:.0f} s planned", s.actual_duration_s, s.planned_duration_s));
  out += "</table>";
  out += "<h2>Results</h2>";
  if (results.empty())
    out += "<p class=\"muted\">No calibration result stored yet.</p>";
  else {
    out += "<table><tr><th>Result</th><th>Stored (UTC)</th><th>Method</th></tr>";
    for (const hw::ResultRecord& r : results)
      out += fmt::format(
          "<tr><td><a href=\"/results/{0}\">result {0}</a></td><td>{1}</td>"
          "<td>{2}</td></tr>",
          r.id, Utc(r.created_utc), Escape(r.method));
    out += "</table>";
  }
  // Rows by execution order (data-seq) with their state, samples and attempts (data-pos): the
  // polling script updates them from the progress JSON's positions.
  out += "<h2>Positions</h2><table id=\"positions\" data-positions=\"" + Escape(s.name) +
         "\"><tr><th class=\"num\">#</th><th>Position</th><th>Start</th>"
         "<th>State</th><th class=\"num\">Samples</th><th class=\"num\">Planned</th>"
         "<th class=\"num\">Attempts</th></tr>";
  for (const PositionProgress& pp : p.positions)
    out += fmt::format(
        "<tr data-seq=\"{}\"><td class=\"num\">{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td class=\"num\" data-pos=\"samples\">{}</td><td class=\"num\">{}</td>"
        "<td class=\"num\" data-pos=\"attempts\">{}</td></tr>",
        pp.position.seq, pp.position.seq + 1, Escape(pp.position.label),
        Escape(pp.position.start_id), StateTag(pp.state, "data-pos"), pp.samples,
        pp.position.planned_samples, pp.attempts);
  out += "</table><h2>Events</h2>";
  if (events.empty())
    out += "<p class=\"muted\">None.</p>";
  else {
    out += "<table><tr><th>Time (UTC)</th><th>Kind</th><th>Message</th></tr>";
    for (const hw::EventRecord& e : events)
      out += "<tr><td>" + Utc(e.time_utc) + "</td><td>" + Escape(e.kind) + "</td><td>" +
             Escape(e.message) + "</td></tr>";
    out += "</table>";
  }
  return out;
}

std::string ResultsBody(const std::vector<ResultRef>& results,
                        const std::vector<hw::ApprovalRecord>& approvals) {
  std::string out = "<h1>Results</h1>";
  if (results.empty()) return out + "<p>No calibration result is stored yet.</p>";
  out +=
      "<table><tr><th>Result</th><th>Stored (UTC)</th><th>Session</th><th>Gyro</th>"
      "<th>Method</th><th>Certificate</th></tr>";
  for (auto it = results.rbegin(); it != results.rend(); ++it) {
    std::string cert = "<span class=\"muted\">not approved</span>";
    for (const hw::ApprovalRecord& a : approvals)
      if (a.result_id == it->result.id)
        cert = "<a href=\"/certificates/" + UrlEncode(a.number) + "\">" + Escape(a.number) + "</a>";
    out += fmt::format(
        "<tr><td><a href=\"/results/{0}\">result {0}</a></td><td>{1}</td><td>{2}</td><td>{3}</td>"
        "<td>{4}</td><td>{5}</td></tr>",
        it->result.id, Utc(it->result.created_utc), SessionLink(it->session.name),
        Escape(it->session.gyro_serial), Escape(it->result.method), cert);
  }
  return out + "</table>";
}

std::string ResultBody(const ResultView& v) {
  const hw::ResultRecord& r = v.ref.result;
  std::string out = fmt::format("<h1>Result {}</h1>", r.id);
  out += "<table><tr><th>Session</th><td>" + SessionLink(v.ref.session.name) +
         "</td></tr><tr><th>Gyro</th><td>" + Escape(v.ref.session.gyro_serial) +
         "</td></tr><tr><th>Stored (UTC)</th><td>" + Escape(r.created_utc) +
         "</td></tr><tr><th>Method</th><td>" + Escape(r.method) + "</td></tr>";
  nlohmann::json j = nlohmann::json::parse(r.json, nullptr, false);
  if (j.is_object() && j.contains("fit") && j["fit"].is_object() && j["fit"].contains("consistent"))
    out += std::string("<tr><th>Consistency test</th><td>") +
           (j["fit"]["consistent"] == true ? "<span class=\"tag ok\">consistent</span>"
                                           : "<span class=\"tag bad\">inconsistent</span>") +
           "</td></tr>";
  out += "</table>";
  if (j.is_object() && j.contains("gyros") && j["gyros"].is_array() && !j["gyros"].empty() &&
      j["gyros"][0].contains("parameters")) {
    out += "<h2>Parameters</h2><table><tr><th>Parameter</th><th>Value &plusmn; u</th></tr>";
    for (const auto& [name, e] : j["gyros"][0]["parameters"].items())
      out += "<tr><td>" + Escape(name) + "</td><td class=\"num\">" + Estimate(e) + "</td></tr>";
    out += "</table>";
  }

  out += "<h2>Certificate</h2>";
  if (!v.message.empty())
    out += "<div class=\"box error\" id=\"message\">" + Escape(v.message) + "</div>";
  const bool latest = r.id == v.latest_of_session;
  if (!v.approvals.empty()) {
    out +=
        "<table><tr><th>Number</th><th>Version</th><th>Signatory</th><th>Signed (UTC)</th>"
        "<th>Substitutes</th><th>Files</th></tr>";
    for (const hw::ApprovalRecord& a : v.approvals) {
      const std::string at = "/certificates/" + UrlEncode(a.number);
      std::string files = "<a href=\"" + at + "/certificate.json\">JSON</a> <a href=\"" + at +
                          "/certificate.dcc.xml\">DCC</a>";
      if (!a.pdf.empty()) files += " <a href=\"" + at + "/certificate.pdf\">PDF</a>";
      files += " <a href=\"" + at + "/certificate.sig\">signature</a>";
      out += fmt::format(
          "<tr><td><a href=\"{0}\">{1}</a></td><td class=\"num\">{2}</td>"
          "<td>{3}</td><td>{4}</td><td>{5}</td><td>{6}</td></tr>",
          at, Escape(a.number), a.version, Escape(a.signatory), Utc(a.signed_utc),
          a.amends.empty() ? "" : Escape(a.amends + ": " + a.reason), files);
    }
    out += "</table>";
  } else {
    out += "<p>Not approved yet.</p>";
  }
  if (!latest) {
    out += fmt::format(
        "<p class=\"muted\">A later result of this session (result {}) is what its "
        "certificate is about: this one is not certified.</p>",
        v.latest_of_session);
    return out;
  }
  if (CanDraft(v.role))
    out += fmt::format(
        "<p><a href=\"/results/{}/draft\">The certificate as a draft</a> "
        "(built now, as <code>dtgcal report</code> builds it).</p>",
        r.id);
  if (CanApprove(v.role)) {
    const bool amend = !v.approvals.empty();
    out += fmt::format(
        "<form class=\"box\" method=\"post\" action=\"/results/{}/approve\" id=\"approve-form\">"
        "<input type=\"hidden\" name=\"csrf\" value=\"{}\">",
        r.id, Escape(v.csrf));
    if (amend)
      out +=
          "<p>An approved certificate is not approved again: an amendment substitutes it, and "
          "says why.</p><label for=\"reason\">Reason for the amendment</label>"
          "<input type=\"text\" id=\"reason\" name=\"amendment_reason\" required>";
    else
      out +=
          "<p>Approving signs this result's certificate (HTML, JSON, DCC) with your key and "
          "stores it in the archive, append-only.</p>";
    out += std::string("<p><button type=\"submit\" id=\"approve\">") +
           (amend ? "Approve the amendment" : "Approve and sign") + "</button></p></form>";
  } else {
    out += "<p class=\"muted\">Only a signatory approves certificates.</p>";
  }
  return out;
}

std::string HistoryBody(const std::string& gyro, const std::string& error) {
  std::string out = "<h1>History of gyro " + Escape(gyro) + "</h1>";
  if (!error.empty()) return out + "<div class=\"box error\">" + Escape(error) + "</div>";
  return out + "<p class=\"muted\">Each result's values with bars of &plusmn;U (k = 2); " +
         "<a href=\"/gyros/" + UrlEncode(gyro) + "/history.svg\">the figure alone (SVG)</a>.</p>" +
         "<img class=\"figure\" alt=\"history of " + Escape(gyro) + "\" src=\"/gyros/" +
         UrlEncode(gyro) + "/history.svg\">";
}

std::string PassportsBody(const std::vector<hw::PassportRecord>& passports) {
  std::string out = "<h1>Stand passports</h1>";
  if (passports.empty())
    return out + "<p>No passport stored yet (<code>dtgcal passport estimate --store</code>).</p>";
  out +=
      "<table><tr><th>Stand</th><th class=\"num\">Version</th><th>Stored (UTC)</th>"
      "<th>Model</th><th>From</th></tr>";
  for (auto it = passports.rbegin(); it != passports.rend(); ++it)
    out += fmt::format(
        "<tr><td>{0}</td><td class=\"num\"><a href=\"/passports/{1}/{2}\">v{2}</a>"
        "</td><td>{3}</td><td>{4}</td><td>{5}</td></tr>",
        Escape(it->stand_serial), UrlEncode(it->stand_serial), it->version, Utc(it->created_utc),
        Escape(it->model), Sources(it->sources_json));
  return out + "</table>";
}

std::string PassportBody(const hw::PassportRecord& p) {
  const nlohmann::json j = nlohmann::json::parse(p.json, nullptr, false);
  std::string out = fmt::format(
      "<h1>Passport of stand {} v{}</h1><p>Stored {} (model {}), from "
      "{}.</p>",
      Escape(p.stand_serial), p.version, Utc(p.created_utc), Escape(p.model),
      Sources(p.sources_json));
  // The orientation errors per position, in arcsec as the lab reads them (the file's are deg).
  if (j.is_object() && j.contains("positions") && j["positions"].is_object()) {
    out +=
        "<h2>Orientation errors per position (arcsec, &plusmn; u)</h2><table><tr>"
        "<th>Position</th><th class=\"num\">alpha</th><th class=\"num\">beta</th>"
        "<th class=\"num\">gamma</th></tr>";
    auto cell = [](const nlohmann::json& pos, const std::string& angle) {
      const std::string key = angle + "_deg", sigma = "sigma_" + angle + "_deg";
      if (!pos.contains(key) || !pos[key].is_number()) return std::string("-");
      std::string c = fmt::format("{:.1f}", 3600 * pos[key].get<double>());
      if (pos.contains(sigma) && pos[sigma].is_number())
        c += fmt::format(" &plusmn; {:.1f}", 3600 * pos[sigma].get<double>());
      return c;
    };
    for (const auto& [label, pos] : j["positions"].items())
      out += "<tr><td>" + Escape(label) + "</td><td class=\"num\">" + cell(pos, "alpha") +
             "</td><td class=\"num\">" + cell(pos, "beta") + "</td><td class=\"num\">" +
             cell(pos, "gamma") + "</td></tr>";
    out += "</table>";
  }
  // The whole document, one member per line (the covariance is long: folded away).
  std::string text;
  if (j.is_object())
    for (const auto& [key, value] : j.items()) text += "\"" + key + "\": " + value.dump() + "\n";
  else
    text = p.json;
  return out +
         "<details><summary>The passport's JSON (dtg-stand-passport/1)</summary><pre "
         "style=\"white-space: pre-wrap; word-break: break-all\">" +
         Escape(text) + "</pre></details>";
}

std::string AuditBody(const std::vector<AuditEntry>& entries) {
  std::string out =
      "<h1>Audit trail</h1><p class=\"muted\">Who did what when, newest first, from "
      "what the archive records with a time.</p>";
  out += "<table><tr><th>Time (UTC)</th><th>What</th><th>Who</th><th>About</th></tr>";
  for (const AuditEntry& e : entries)
    out += "<tr><td>" + Utc(e.time_utc) + "</td><td>" + Escape(e.what) + "</td><td>" +
           Escape(e.who) + "</td><td>" +
           (e.link.empty() ? Escape(e.detail)
                           : "<a href=\"" + Escape(e.link) + "\">" + Escape(e.detail) + "</a>") +
           "</td></tr>";
  return out + "</table>";
}

std::string MessageBody(const std::string& title, const std::string& message) {
  return "<h1>" + Escape(title) + "</h1><div class=\"box error\">" + Escape(message) + "</div>";
}

std::string ProgressScript(const std::string& url, int period_ms) {
  nlohmann::json classes = nlohmann::json::object();
  for (const auto& [name, cls] : kStateClasses) classes[name] = cls;
  return fmt::format(R"js(<script>
(function () {{
  var classes = {};
  // A session page's positions table: each row's state (its label's colour too), samples and
  // attempts.
  function positions(p) {{
    document.querySelectorAll('[data-positions]').forEach(function (t) {{
      if (t.getAttribute('data-positions') !== p.session) return;
      p.positions.forEach(function (q) {{
        var row = t.querySelector('tr[data-seq="' + q.seq + '"]');
        if (!row) return;
        row.querySelectorAll('[data-pos]').forEach(function (x) {{
          var f = x.getAttribute('data-pos');
          if (f === 'state') {{
            x.textContent = q.state;
            x.className = 'tag ' + (classes[q.state] || 'muted');
          }} else if (f in q) x.textContent = q[f];
        }});
      }});
    }});
  }}
  function update(list) {{
    var reload = false;
    list.forEach(function (p) {{
      if (p.positions) positions(p);
      document.querySelectorAll('[data-progress]').forEach(function (el) {{
        if (el.getAttribute('data-progress') !== p.session) return;
        function set(f, v) {{ el.querySelectorAll('[data-field="' + f + '"]').forEach(
          function (x) {{ x.textContent = v; }}); }}
        set('complete_positions', p.complete_positions);
        set('measured_samples', p.measured_samples);
        set('percent', Math.round(100 * p.fraction) + '\u00a0%');
        el.querySelectorAll('[data-field="bar"]').forEach(function (x) {{
          x.style.width = (100 * p.fraction).toFixed(1) + '%'; }});
        var st = el.querySelector('[data-field="state"]');
        if (st && st.textContent !== p.state) reload = true;
      }});
    }});
    if (reload) location.reload();
  }}
  function poll() {{
    fetch('{}', {{credentials: 'same-origin'}}).then(function (r) {{ return r.json(); }})
      .then(function (j) {{ update(Array.isArray(j) ? j : [j]); }})
      .catch(function () {{}}).then(function () {{ setTimeout(poll, {}); }});
  }}
  setTimeout(poll, {});
}})();
</script>)js",
                     classes.dump(), url, period_ms, period_ms);
}

}  // namespace dtg::web
