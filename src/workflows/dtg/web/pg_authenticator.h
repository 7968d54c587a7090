// Sign-in on a PostgreSQL archive (docs/web.md, "Sign-in on PostgreSQL"): the user name and
// password are the user's database login, checked by connecting with them; the role is the
// login's membership in dtg_viewer, dtg_operator, dtg_signatory or dtg_admin (pg_roles.h), read
// from the server (pg_has_role over pg_auth_members). The identity carries the archive's URI with
// that login (Identity::archive): what the user writes (drafts, approvals) goes through the
// user's own connection, so the database's grants decide, whatever the page was asked. A
// signatory's lab-file name and key file come from the users file's entry of the same name, when
// a users file is given (its password hash is not used on PostgreSQL).
#pragma once

#include <map>
#include <string>

#include "dtg/web/authenticator.h"
#include "dtg/web/users_file.h"

namespace dtg::web {

class PgLoginAuthenticator : public Authenticator {
 public:
  // `archive`: the server's postgresql:// URI; `users_file`: empty, or the file whose entries
  // give signatories their name and key file (read once; key files resolved as the users file's
  // own authenticator does).
  PgLoginAuthenticator(std::string archive, const std::string& users_file);
  std::optional<Identity> SignIn(const std::string& user, const std::string& password) override;

 private:
  std::string archive_;
  std::map<std::string, UserEntry> signatories_;
};

// `uri` (postgresql://[userinfo@]host...) with its user and password replaced, both
// percent-encoded.
std::string UriWithLogin(const std::string& uri, const std::string& user,
                         const std::string& password);

}  // namespace dtg::web
