#include "dtg/web/sign_in_sessions.h"

#include <sodium.h>

namespace dtg::web {

std::string RandomToken() {
  unsigned char bytes[32];
  randombytes_buf(bytes, sizeof bytes);
  char hex[2 * sizeof bytes + 1];
  sodium_bin2hex(hex, sizeof hex, bytes, sizeof bytes);
  return hex;
}

bool SameSecret(const std::string& a, const std::string& b) {
  return a.size() == b.size() && !a.empty() && sodium_memcmp(a.data(), b.data(), a.size()) == 0;
}

std::string SignInSessions::Key(const std::string& token) {
  unsigned char hash[crypto_generichash_BYTES];
  crypto_generichash(hash, sizeof hash, reinterpret_cast<const unsigned char*>(token.data()),
                     token.size(), nullptr, 0);
  return std::string(reinterpret_cast<const char*>(hash), sizeof hash);
}

std::string SignInSessions::Open(const Identity& who) {
  const std::string token = RandomToken();
  std::lock_guard<std::mutex> lock(mutex_);
  by_key_[Key(token)] = Entry{SignedIn{who, RandomToken()}, Clock::now()};
  return token;
}

std::optional<SignedIn> SignInSessions::Find(const std::string& token) {
  if (token.size() != 64) return std::nullopt;
  const std::string key = Key(token);
  const Clock::time_point now = Clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  // Expired sessions are dropped as they are met, and all of them now and then.
  for (auto it = by_key_.begin(); by_key_.size() > 1024 && it != by_key_.end();)
    it = now - it->second.last_use > idle_ ? by_key_.erase(it) : std::next(it);
  const auto it = by_key_.find(key);
  if (it == by_key_.end()) return std::nullopt;
  if (now - it->second.last_use > idle_) {
    by_key_.erase(it);
    return std::nullopt;
  }
  it->second.last_use = now;
  return it->second.in;
}

void SignInSessions::Close(const std::string& token) {
  const std::string key = Key(token);
  std::lock_guard<std::mutex> lock(mutex_);
  by_key_.erase(key);
}

bool SignInThrottle::Under(const std::string& key, Clock::time_point now) {
  const auto it = counts_.find(key);
  if (it == counts_.end()) return true;
  if (now - it->second.first > window_) {
    counts_.erase(it);
    return true;
  }
  return it->second.failures < max_failures_;
}

bool SignInThrottle::Allowed(const std::string& user, const std::string& address) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Clock::time_point now = Clock::now();
  return Under("u:" + user, now) && Under("a:" + address, now);
}

void SignInThrottle::Failed(const std::string& user, const std::string& address) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Clock::time_point now = Clock::now();
  for (const std::string& key : {"u:" + user, "a:" + address}) {
    Count& c = counts_[key];
    if (c.failures == 0 || now - c.first > window_) c = Count{0, now};
    ++c.failures;
  }
}

void SignInThrottle::Succeeded(const std::string& user) {
  std::lock_guard<std::mutex> lock(mutex_);
  counts_.erase("u:" + user);
}

}  // namespace dtg::web
