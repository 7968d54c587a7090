// Small pieces of the web view's HTML: escaping of text and attributes, path segments of links,
// and the page frame (navigation, the signed-in user, the style sheet: readable on screen and on
// paper, no script or font from elsewhere).
#pragma once

#include <string>

namespace dtg::web {

// & < > " ' as entities: safe in text and in a quoted attribute.
std::string Escape(const std::string& text);
// Percent-encoding of everything but A-Z a-z 0-9 - . _ ~ (one path segment or query value).
std::string UrlEncode(const std::string& text);

// A time as a table shows it: on one line.
std::string Utc(const std::string& time);

struct PageFrame {
  std::string title;
  std::string user, role;  // empty user: not signed in
  std::string csrf;        // for the sign-out form
  std::string head_extra;  // e.g. a refresh or a script
};

// <!doctype html> ... with the navigation and `body` (HTML) inside <main>.
std::string Page(const PageFrame& frame, const std::string& body);

}  // namespace dtg::web
