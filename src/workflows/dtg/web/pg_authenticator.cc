#include "dtg/web/pg_authenticator.h"

#include <filesystem>
#include <memory>

#include "dtg/error.h"
#include "dtg/hw/archive/sql_db.h"

namespace dtg::web {

namespace {

// RFC 3986 userinfo: everything but the unreserved characters percent-encoded.
std::string PercentEncoded(const std::string& text) {
  static const char* const kHex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : text) {
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       c == '-' || c == '.' || c == '_' || c == '~';
    if (plain) {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

// The strongest of the lab's roles the login is a member of; nullopt: none of them.
std::optional<Role> RoleOfLogin(hw::SqlDb& db) {
  hw::Statement q(db,
                  "SELECT rolname FROM pg_catalog.pg_roles WHERE rolname IN ('dtg_viewer', "
                  "'dtg_operator', 'dtg_signatory', 'dtg_admin') AND "
                  "pg_catalog.pg_has_role(session_user, oid, 'MEMBER')");
  bool viewer = false, op = false, signatory = false, admin = false;
  while (q.Step()) {
    const std::string r = q.Text(0);
    viewer = viewer || r == "dtg_viewer";
    op = op || r == "dtg_operator";
    signatory = signatory || r == "dtg_signatory";
    admin = admin || r == "dtg_admin";
  }
  // A signatory signs even when also an administrator: approval is the rarer right, and the
  // database's grants still bound what either may write.
  if (signatory) return Role::kSignatory;
  if (admin) return Role::kAdministrator;
  if (op) return Role::kOperator;
  if (viewer) return Role::kViewer;
  return std::nullopt;
}

}  // namespace

std::string UriWithLogin(const std::string& uri, const std::string& user,
                         const std::string& password) {
  const std::size_t scheme = uri.find("://");
  if (scheme == std::string::npos) return uri;
  const std::size_t start = scheme + 3;
  const std::size_t end = uri.find_first_of("/?", start);
  const std::size_t at = uri.rfind('@', end == std::string::npos ? uri.size() : end);
  const std::size_t host = at != std::string::npos && at >= start ? at + 1 : start;
  return uri.substr(0, start) + PercentEncoded(user) + ":" + PercentEncoded(password) + "@" +
         uri.substr(host);
}

PgLoginAuthenticator::PgLoginAuthenticator(std::string archive, const std::string& users_file)
    : archive_(std::move(archive)) {
  if (users_file.empty()) return;
  const std::filesystem::path folder = std::filesystem::absolute(users_file).parent_path();
  for (UserEntry& u : ReadUsersFile(users_file)) {
    if (u.role != Role::kSignatory) continue;
    if (std::filesystem::path(u.key_file).is_relative())
      u.key_file = (folder / u.key_file).lexically_normal().string();
    signatories_[u.name] = u;
  }
}

std::optional<Identity> PgLoginAuthenticator::SignIn(const std::string& user,
                                                     const std::string& password) {
  // An empty password would let libpq fall back to ~/.pgpass or a trust rule of the server's
  // own user: never a sign-in.
  if (user.empty() || password.empty()) return std::nullopt;
  const std::string location = UriWithLogin(archive_, user, password);
  std::optional<Role> role;
  try {
    std::unique_ptr<hw::SqlDb> db = hw::OpenSqlDb(location, hw::OpenMode::kReadOnly);
    role = RoleOfLogin(*db);
  } catch (const dtg::Error&) {
    return std::nullopt;  // a refused login (or no server): not signed in
  }
  if (!role) return std::nullopt;  // a login of the cluster, but none of the lab's roles
  Identity id{user, *role, "", "", location};
  if (*role == Role::kSignatory) {
    const auto it = signatories_.find(user);
    if (it != signatories_.end()) {
      id.signatory = it->second.signatory;
      id.key_file = it->second.key_file;
    }
  }
  return id;
}

}  // namespace dtg::web
