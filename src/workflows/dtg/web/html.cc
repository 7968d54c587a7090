#include "dtg/web/html.h"

#include <cctype>

#include "dtg/report/certificate_tables.h"

namespace dtg::web {

// The certificate's escaping: the pages and the certificate's HTML quote text alike.
std::string Escape(const std::string& text) { return report::HtmlEscape(text); }

std::string UrlEncode(const std::string& text) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : text) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

namespace {

// One style sheet for every page: system fonts, tables that print, the navigation hidden on
// paper, states as coloured labels that still read in black and white (the word is there).
constexpr const char* kStyle = R"css(
:root { --ink: #1d2330; --muted: #5b6475; --line: #d5d9e0; --band: #f4f6f9; --accent: #1f5fa8; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.45 "DejaVu Sans", system-ui, sans-serif; color: var(--ink); }
header { display: flex; align-items: center; gap: 1.5em; padding: .6em 1.5em;
  background: #16324f; color: #fff; flex-wrap: wrap; }
header .brand { font-weight: bold; letter-spacing: .02em; }
header nav a { color: #dbe7f5; text-decoration: none; margin-right: 1.1em; }
header nav a:hover { color: #fff; text-decoration: underline; }
header .who { margin-left: auto; font-size: .9em; color: #dbe7f5; }
header .who form { display: inline; }
header .who button { margin-left: .6em; }
main { padding: 1.2em 1.5em 3em; max-width: 1200px; }
h1 { font-size: 1.45em; margin: .2em 0 .6em; }
h2 { font-size: 1.15em; margin: 1.6em 0 .5em; border-bottom: 1px solid var(--line); }
table { border-collapse: collapse; margin: .4em 0 1em; }
th, td { text-align: left; padding: .3em .7em; border-bottom: 1px solid var(--line);
  vertical-align: top; }
th { background: var(--band); font-weight: 600; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
a { color: var(--accent); }
.muted { color: var(--muted); }
.tag { display: inline-block; padding: 0 .45em; border-radius: 3px; font-size: .85em;
  border: 1px solid currentColor; }
.ok { color: #1d7a38; } .warn { color: #9a5b00; } .bad { color: #b3261e; } .run { color: #1f5fa8; }
.bar { width: 12em; height: .8em; background: var(--band); border: 1px solid var(--line);
  display: inline-block; vertical-align: middle; }
.bar > span { display: block; height: 100%; background: var(--accent); }
.box { border: 1px solid var(--line); padding: .8em 1em; margin: 1em 0; background: #fbfcfd;
  max-width: 44em; }
.box.signin { max-width: 22em; }
.t { white-space: nowrap; font-variant-numeric: tabular-nums; }
.box.error { border-color: #b3261e; color: #b3261e; background: #fdf3f2; }
form.inline { display: inline; }
label { display: block; margin: .4em 0 .15em; }
input[type=text], input[type=password] { width: 18em; padding: .3em; font: inherit; }
button { font: inherit; padding: .25em .9em; cursor: pointer; }
pre { background: var(--band); padding: .6em; overflow-x: auto; font-size: .85em; }
.figure { max-width: 100%; border: 1px solid var(--line); background: #fff; }
@media print {
  header nav, header .who form, form, .noprint { display: none !important; }
  header { background: none; color: var(--ink); border-bottom: 1px solid #000; }
  header .who { color: var(--ink); }
  a { color: inherit; text-decoration: none; }
  main { max-width: none; }
}
)css";

}  // namespace

std::string Utc(const std::string& time) { return "<span class=\"t\">" + Escape(time) + "</span>"; }

std::string Page(const PageFrame& f, const std::string& body) {
  std::string who;
  if (!f.user.empty())
    who = "<span class=\"who\">" + Escape(f.user) + " (" + Escape(f.role) +
          ")<form method=\"post\" action=\"/signout\"><input type=\"hidden\" name=\"csrf\" "
          "value=\"" +
          Escape(f.csrf) + "\"><button type=\"submit\">Sign out</button></form></span>";
  // Signed out, the navigation would only lead back to the sign-in.
  const std::string nav = f.user.empty() ? ""
                                         : "<nav><a href=\"/gyros\">Gyros</a><a "
                                           "href=\"/sessions\">Sessions</a><a "
                                           "href=\"/results\">Results</a><a "
                                           "href=\"/passports\">Passports</a><a "
                                           "href=\"/audit\">Audit</a></nav>";
  return "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
         "<title>" +
         Escape(f.title) + " - dtgcal</title><style>" + kStyle + "</style>" + f.head_extra +
         "</head><body><header><span class=\"brand\">dtgcal</span>" + nav + who +
         "</header><main>" + body + "</main></body></html>\n";
}

}  // namespace dtg::web
