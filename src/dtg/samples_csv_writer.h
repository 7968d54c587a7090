// The raw-samples text (dtg/samples_csv.h, docs/formats.md "Raw samples") handed out in pieces of
// about 1 MiB, so that a session's samples (hundreds of MB of text) are written to their file as
// they are formatted and never held whole (dtg/output_set.h OutputWriter is the usual sink).
#pragma once

#include <functional>
#include <string>
#include <string_view>

#include "dtg/samples_csv.h"

namespace dtg {

class SamplesCsvWriter {
 public:
  using Sink = std::function<void(std::string_view)>;

  // Formats `comment` (may be several lines; each as a `# ` line) and the header row.
  explicit SamplesCsvWriter(Sink sink, const std::string& comment = "");
  ~SamplesCsvWriter() = default;
  SamplesCsvWriter(const SamplesCsvWriter&) = delete;
  SamplesCsvWriter& operator=(const SamplesCsvWriter&) = delete;

  // One sample; numbers written to round-trip exactly.
  void Row(const std::string& start, const std::string& position, double t_s, double Jx_mA,
           double Jy_mA);
  void Block(const SampleBlock& block);
  // Hands out what is left; call once, after the last row.
  void Finish();

 private:
  void Drain();

  Sink sink_;
  std::string pending_;
};

}  // namespace dtg
