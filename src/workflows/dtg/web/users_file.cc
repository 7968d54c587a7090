#include "dtg/web/users_file.h"

#include <sodium.h>
#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "dtg/error.h"
#include "dtg/input_file.h"
#include "dtg/yaml_util.h"

namespace dtg::web {

namespace {

constexpr InputKind kUsersInput{"web.users", "users file", 1 * kMiB};
constexpr const char* kFormat = "dtg-web-users/1";

void EnsureSodium() {
  if (sodium_init() < 0) ThrowBadInput("web.hash", "libsodium could not be initialised");
}

bool GoodName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-'))
      return false;
  return true;
}

[[noreturn]] void Schema(const std::string& source, const YAML::Node& at, const std::string& what) {
  ThrowBadInput("web.users.schema", YamlAt(source, at) + ": " + what);
}

std::string Text(const std::string& source, const YAML::Node& map, const char* key) {
  const YAML::Node n = map[key];
  if (!n) return "";
  if (!n.IsScalar()) Schema(source, n, std::string(key) + " must be a text");
  return n.as<std::string>();
}

}  // namespace

std::vector<UserEntry> ParseUsersFile(const std::string& text, const std::string& source) {
  const YAML::Node root = LoadConfigYaml(text, source, "web.users");
  if (!root.IsMap() || !root["format"] || !root["format"].IsScalar() ||
      root["format"].as<std::string>() != kFormat)
    ThrowBadInput("web.users.format",
                  source + ": not a users file (expected format: " + kFormat + ")");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "format" && key != "users") Schema(source, kv.first, "unknown key '" + key + "'");
  }
  std::vector<UserEntry> users;
  const YAML::Node list = root["users"];
  if (!list) return users;
  if (!list.IsSequence()) Schema(source, list, "users must be a list");
  std::set<std::string> seen;
  for (const YAML::Node& u : list) {
    if (!u.IsMap()) Schema(source, u, "a user must be a mapping");
    for (const auto& kv : u) {
      const std::string key = kv.first.as<std::string>();
      if (key != "name" && key != "role" && key != "password_hash" && key != "signatory" &&
          key != "key_file")
        Schema(source, kv.first, "unknown key '" + key + "'");
    }
    UserEntry e;
    e.name = Text(source, u, "name");
    if (!GoodName(e.name))
      Schema(source, u, "name '" + Excerpt(e.name) + "' is not 1-64 of A-Z a-z 0-9 . _ -");
    if (!seen.insert(e.name).second) Schema(source, u, "user " + e.name + " is listed twice");
    const std::optional<Role> role = RoleOf(Text(source, u, "role"));
    if (!role)
      Schema(source, u,
             "user " + e.name + ": role must be viewer, operator, signatory or administrator");
    e.role = *role;
    e.password_hash = Text(source, u, "password_hash");
    if (e.password_hash.rfind("$argon2id$", 0) != 0 ||
        e.password_hash.size() >= crypto_pwhash_STRBYTES)
      Schema(
          source, u,
          "user " + e.name + ": password_hash is not an Argon2id hash (dtgcal serve --add-user)");
    e.signatory = Text(source, u, "signatory");
    e.key_file = Text(source, u, "key_file");
    const bool is_signatory = e.role == Role::kSignatory;
    if (is_signatory && (e.signatory.empty() || e.key_file.empty()))
      Schema(source, u,
             "signatory " + e.name + " needs signatory (the lab file's name) and key_file");
    if (!is_signatory && (!e.signatory.empty() || !e.key_file.empty()))
      Schema(source, u, "user " + e.name + ": only a signatory has signatory and key_file");
    users.push_back(std::move(e));
  }
  return users;
}

std::vector<UserEntry> ReadUsersFile(const std::string& path) {
  return ParseUsersFile(ReadInputFile(path, kUsersInput), path);
}

std::string UsersFileText(const std::vector<UserEntry>& users) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "users" << YAML::Value << YAML::BeginSeq;
  for (const UserEntry& u : users) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << u.name;
    out << YAML::Key << "role" << YAML::Value << RoleName(u.role);
    out << YAML::Key << "password_hash" << YAML::Value << YAML::DoubleQuoted << u.password_hash;
    if (!u.signatory.empty()) out << YAML::Key << "signatory" << YAML::Value << u.signatory;
    if (!u.key_file.empty()) out << YAML::Key << "key_file" << YAML::Value << u.key_file;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(
             "# dtgcal serve's users (docs/web.md#users-file); edit with dtgcal serve "
             "--add-user\n") +
         out.c_str() + "\n";
}

std::string HashPassword(const std::string& password) {
  if (password.empty()) ThrowBadInput("web.password", "the password is empty");
  EnsureSodium();
  char hash[crypto_pwhash_STRBYTES];
  if (crypto_pwhash_str(hash, password.data(), password.size(), crypto_pwhash_OPSLIMIT_INTERACTIVE,
                        crypto_pwhash_MEMLIMIT_INTERACTIVE) != 0)
    ThrowBadInput("web.hash", "the password could not be hashed (out of memory)");
  return hash;
}

void AddUser(const std::string& path, const UserEntry& user) {
  std::vector<UserEntry> users;
  if (std::filesystem::exists(path)) users = ReadUsersFile(path);
  for (const UserEntry& u : users)
    if (u.name == user.name)
      ThrowBadInput("web.users.exists", path + ": user " + user.name + " is there already");
  users.push_back(user);
  // Checked as a reader will read it, before anything is written.
  const std::string text = UsersFileText(users);
  ParseUsersFile(text, path);
  const std::string temp = path + ".tmp";
  {
    const mode_t old_mask = ::umask(077);  // the hashes are for the server's eyes only
    std::ofstream f(temp, std::ios::binary | std::ios::trunc);
    ::umask(old_mask);
    f << text;
    f.flush();
    if (!f) {
      std::remove(temp.c_str());
      ThrowBadInput("web.users.write", path + ": cannot write the users file");
    }
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    std::remove(temp.c_str());
    ThrowBadInput("web.users.write", path + ": cannot replace the users file");
  }
}

UsersFileAuthenticator::UsersFileAuthenticator(const std::string& path) {
  EnsureSodium();
  const std::filesystem::path folder = std::filesystem::absolute(path).parent_path();
  for (UserEntry& u : ReadUsersFile(path)) {
    if (!u.key_file.empty() && std::filesystem::path(u.key_file).is_relative())
      u.key_file = (folder / u.key_file).lexically_normal().string();
    users_.emplace(u.name, std::move(u));
  }
  dummy_hash_ = HashPassword("not any user's password");
}

std::optional<Identity> UsersFileAuthenticator::SignIn(const std::string& user,
                                                       const std::string& password) {
  const auto it = users_.find(user);
  const std::string& hash = it == users_.end() ? dummy_hash_ : it->second.password_hash;
  const bool ok = crypto_pwhash_str_verify(hash.c_str(), password.data(), password.size()) == 0;
  if (!ok || it == users_.end()) return std::nullopt;
  const UserEntry& u = it->second;
  return Identity{u.name, u.role, u.signatory, u.key_file};
}

}  // namespace dtg::web
