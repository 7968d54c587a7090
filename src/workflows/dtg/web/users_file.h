// The users file of the web view (`dtgcal serve --users FILE`, docs/web.md#users-file): who may
// sign in, with which role, and for a signatory the lab file's name and the key file the server
// signs with. Passwords are stored only as libsodium's crypto_pwhash_str hashes (Argon2id, its
// "interactive" limits: 64 MiB and 2 passes per check, what slows a guesser who copied the file).
//
//   format: dtg-web-users/1
//   users:
//     - name: alice
//       role: signatory            # viewer, operator, signatory, administrator
//       password_hash: "$argon2id$v=19$m=65536,t=2,p=1$..."
//       signatory: A. N. Example   # signatory only: as the lab file lists the signatory
//       key_file: keys/alice.key   # signatory only: relative to the users file's folder
//
// `dtgcal serve --users FILE --add-user NAME --role ROLE` hashes a password read from standard
// input and adds the entry (AddUser); the file is created readable by its owner only.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dtg/web/authenticator.h"

namespace dtg::web {

struct UserEntry {
  std::string name;
  Role role = Role::kViewer;
  std::string password_hash;  // crypto_pwhash_str's, "$argon2id$..."
  std::string signatory;      // signatory only
  std::string key_file;       // signatory only; as written in the file
};

// Throws dtg::Error (bad input): `web.users.*` as the input-file reader and LoadConfigYaml do,
// `web.users.format` (missing or another format), `web.users.schema` (an unknown key, a name that
// is not 1-64 of A-Z a-z 0-9 . _ -, a name given twice, an unknown role, a hash that is not
// Argon2id's, a signatory without signatory name or key file, another role with them).
std::vector<UserEntry> ParseUsersFile(const std::string& text, const std::string& source);
std::vector<UserEntry> ReadUsersFile(const std::string& path);
// The file's text for `users` (what ParseUsersFile reads back).
std::string UsersFileText(const std::vector<UserEntry>& users);

// crypto_pwhash_str (Argon2id, interactive limits). Throws dtg::Error (bad input,
// `web.password`) for an empty password, `web.hash` when libsodium cannot allocate the memory.
std::string HashPassword(const std::string& password);

// Adds `user` (its password_hash set) to the users file at `path`, creating it (mode 0600) when
// missing. Throws as ReadUsersFile, `web.users.exists` when the name is there already, and
// `web.users.write` when the file cannot be written. The file is replaced by a rename, so a
// failure leaves the old one.
void AddUser(const std::string& path, const UserEntry& user);

// Signs in against a users file read once, at construction (a changed file needs a restart).
class UsersFileAuthenticator : public Authenticator {
 public:
  // Throws as ReadUsersFile. Key files are resolved against the users file's folder.
  explicit UsersFileAuthenticator(const std::string& path);
  std::optional<Identity> SignIn(const std::string& user, const std::string& password) override;
  std::size_t size() const { return users_.size(); }

 private:
  std::map<std::string, UserEntry> users_;
  std::string dummy_hash_;  // verified against for an unknown user: the same cost as a known one
};

}  // namespace dtg::web
