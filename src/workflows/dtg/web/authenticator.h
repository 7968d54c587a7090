// Sign-in for the web view: a user name and a password checked by an Authenticator, which answers
// with who signed in and in which role. The users file (users_file.h) is the SQLite archive's;
// the PostgreSQL archive's is the database's own login (pg_authenticator.h: the role is the
// login's membership in dtg_viewer, dtg_signatory, ...).
#pragma once

#include <optional>
#include <string>

#include "dtg/web/roles.h"

namespace dtg::web {

struct Identity {
  std::string user;
  Role role = Role::kViewer;
  // A signatory's: the name the lab file lists (approve's signatory) and the key file the server
  // signs with on the signatory's behalf (docs/web.md, "Approval"). Empty for other roles.
  std::string signatory;
  std::string key_file;
  // The archive as this user writes it: on PostgreSQL the URI with the user's own login
  // (pg_authenticator.h), so that the database's grants decide what a draft or an approval may
  // store; empty: the server's archive (a SQLite file: its file permissions decide).
  std::string archive;
};

class Authenticator {
 public:
  virtual ~Authenticator() = default;
  // The identity when the password is the user's; nullopt otherwise (an unknown user costs the
  // same time as a wrong password, so that the answer's delay does not tell which). Safe to call
  // from several threads at once.
  virtual std::optional<Identity> SignIn(const std::string& user, const std::string& password) = 0;
};

}  // namespace dtg::web
