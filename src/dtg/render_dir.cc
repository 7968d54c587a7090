#include "dtg/render_dir.h"

#include <stdlib.h>

#include <fstream>
#include <sstream>

#include "dtg/error.h"

namespace dtg {

RenderDir::RenderDir(const std::string& prefix, const std::string& id) {
  std::string tmpl = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (!mkdtemp(tmpl.data()))
    ThrowBadInput(id, "cannot create a temporary directory in " +
                          std::filesystem::temp_directory_path().string());
  path_ = tmpl;
}

RenderDir::~RenderDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string RenderDir::Read(const std::string& name) const {
  std::ifstream in(path_ / name, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace dtg
