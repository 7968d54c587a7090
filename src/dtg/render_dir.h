// A private temporary directory for a subprocess that renders (gnuplot, Chromium), removed
// however the rendering ends, so that a report leaves nothing behind in /tmp.
#pragma once

#include <filesystem>
#include <string>

namespace dtg {

class RenderDir {
 public:
  // Throws dtg::Error (bad input, `id`) when the directory cannot be created.
  RenderDir(const std::string& prefix, const std::string& id);
  ~RenderDir();
  RenderDir(const RenderDir&) = delete;
  RenderDir& operator=(const RenderDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  // The whole file `name` in the directory ("" when missing).
  std::string Read(const std::string& name) const;

 private:
  std::filesystem::path path_;
};

}  // namespace dtg
