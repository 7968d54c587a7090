// The web view's signed-in sessions: a random token (libsodium randombytes, 256 bits) in an
// HttpOnly, SameSite=Strict cookie names one; each has its own CSRF token that every form of the
// session carries back (docs/web.md#sign-in-sessions-csrf). Session tokens are kept by their hash,
// so the map is never searched with the secret itself; CSRF tokens are compared in constant time
// (sodium_memcmp).
// Sessions end after `idle` without a request, and at sign-out. Failed sign-ins are throttled per
// user name and per client address. Safe to use from the server's threads at once.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "dtg/web/authenticator.h"

namespace dtg::web {

struct SignedIn {
  Identity who;
  std::string csrf;  // the session's CSRF token, hex
};

// 32 random bytes as 64 hex digits.
std::string RandomToken();
// a == b in a time that depends only on their lengths.
bool SameSecret(const std::string& a, const std::string& b);

class SignInSessions {
 public:
  using Clock = std::chrono::steady_clock;
  explicit SignInSessions(Clock::duration idle = std::chrono::hours(8)) : idle_(idle) {}
  // A new session for `who`: its cookie token.
  std::string Open(const Identity& who);
  // The session of `token`, its idle time restarted; nullopt when unknown or expired.
  std::optional<SignedIn> Find(const std::string& token);
  void Close(const std::string& token);

 private:
  struct Entry {
    SignedIn in;
    Clock::time_point last_use;
  };
  static std::string Key(const std::string& token);
  Clock::duration idle_;
  std::mutex mutex_;
  std::map<std::string, Entry> by_key_;
};

// At most `max_failures` failed sign-ins per user name and per client address within `window`;
// beyond that, sign-in is refused (HTTP 429) until the window has passed.
class SignInThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  SignInThrottle(int max_failures = 5, Clock::duration window = std::chrono::minutes(5))
      : max_failures_(max_failures), window_(window) {}
  bool Allowed(const std::string& user, const std::string& address);
  void Failed(const std::string& user, const std::string& address);
  void Succeeded(const std::string& user);

 private:
  struct Count {
    int failures = 0;
    Clock::time_point first;
  };
  bool Under(const std::string& key, Clock::time_point now);
  int max_failures_;
  Clock::duration window_;
  std::mutex mutex_;
  std::map<std::string, Count> counts_;
};

}  // namespace dtg::web
