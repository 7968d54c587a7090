#include "dtg/app/shipped_data.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

namespace dtg::app {

namespace {

bool IsReadable(const std::string& path) { return static_cast<bool>(std::ifstream(path)); }

bool IsDirectory(const std::string& path) {
  struct stat s;
  return stat(path.c_str(), &s) == 0 && S_ISDIR(s.st_mode);
}

}  // namespace

std::string FindShippedData(const std::string& relative) {
  if (const char* dir = std::getenv("DTGCAL_DATA_DIR"); dir != nullptr && *dir != '\0') {
    const std::string path = std::string(dir) + "/" + relative;
    if (IsReadable(path)) return path;
  }
#ifdef DTG_INSTALL_DATA_DIR
  if (IsDirectory(DTG_INSTALL_DATA_DIR)) {
    const std::string path = std::string(DTG_INSTALL_DATA_DIR) + "/" + relative;
    if (IsReadable(path)) return path;
  }
#endif
  // A moved installed tree, then the build tree: data/ relative to the running executable.
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return "";
  std::string dir(exe, static_cast<std::size_t>(n));
  dir = dir.substr(0, dir.rfind('/'));
  for (const char* up : {"/../share/dtgcal/", "/../", "/", "/../../"}) {
    const std::string path = dir + up + "data/" + relative;
    if (IsReadable(path)) return path;
  }
  return "";
}

}  // namespace dtg::app
