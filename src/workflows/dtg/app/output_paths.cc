#include "dtg/app/output_paths.h"

#include <sys/stat.h>

#include <filesystem>
#include <optional>

#include "dtg/error.h"

namespace dtg::app {

namespace {

struct Identity {
  std::optional<std::pair<dev_t, ino_t>> inode;  // when the file exists
  std::string canonical;                         // symlinks of the existing prefix resolved
};

Identity IdentityOf(const std::string& path) {
  Identity id;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) id.inode = std::make_pair(st.st_dev, st.st_ino);
  std::error_code ec;
  const std::filesystem::path c = std::filesystem::weakly_canonical(path, ec);
  id.canonical = ec ? std::filesystem::absolute(path, ec).lexically_normal().string() : c.string();
  return id;
}

bool Same(const Identity& a, const Identity& b) {
  if (a.inode && b.inode) return *a.inode == *b.inode;
  return a.canonical == b.canonical;
}

}  // namespace

void CheckOutputPaths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  std::vector<std::pair<const NamedPath*, Identity>> seen;  // inputs, then the outputs so far
  for (const NamedPath& in : inputs)
    if (!in.path.empty()) seen.emplace_back(&in, IdentityOf(in.path));
  const std::size_t n_inputs = seen.size();
  for (const NamedPath& out : outputs) {
    if (out.path.empty()) continue;
    const Identity id = IdentityOf(out.path);
    for (std::size_t k = 0; k < seen.size(); ++k)
      if (Same(id, seen[k].second)) {
        const NamedPath& other = *seen[k].first;
        ThrowBadInput("request.output-clash",
                      RequestField(out.option) + " " + out.path + " is the same file as " +
                          RequestField(other.option) + " " + other.path +
                          (k < n_inputs ? ": writing it would destroy the input"
                                        : ": two outputs cannot share one file"));
      }
    seen.emplace_back(&out, id);
  }
}

void RequireField(const std::string& field, bool given) {
  if (!given)
    ThrowBadField("request." + field, RequestField(field) + " is required",
                  {field, "", "", "", {}});
}

}  // namespace dtg::app
