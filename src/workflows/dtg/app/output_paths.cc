#include "dtg/app/output_paths.h"

#include <algorithm>

#include "dtg/error.h"
#include "dtg/hw/archive/sql_db.h"
#include "dtg/output_target.h"

namespace dtg::app {

namespace {

std::string DescriptorName(int descriptor) {
  return descriptor == 1 ? "standard output" : "descriptor " + std::to_string(descriptor);
}

// Refused before anything runs: an output that cannot be a file, or whose directory is missing or
// not writable (a certification would otherwise spend the stand time and fail at the end).
void CheckWritable(const NamedPath& out, const OutputTarget& t) {
  if (t.kind == OutputKind::kOther)
    ThrowBadField("request.output-kind",
                  RequestField(out.option) + " " + out.path + " is a " + t.kind_text +
                      ": an output is a regular file, a character device or a FIFO",
                  {out.option, out.path, "", "", {}});
  if (t.descriptor >= 0 && !t.inode)
    ThrowBadInput("output.open", RequestField(out.option) + " " + out.path + ": " +
                                     DescriptorName(t.descriptor) + " is closed");
  if (t.kind == OutputKind::kStream) return;
  if (!t.directory) ThrowBadInput("output.open", out.path + ": cannot write: no such directory");
  if (!t.directory_writable)
    ThrowBadInput("output.open", out.path + ": cannot write: its directory is not writable");
}

}  // namespace

void CheckOutputPaths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  // Inputs, then the outputs so far, each as the file the kernel would open.
  std::vector<std::pair<const NamedPath*, OutputTarget>> seen;
  // An input spelled `-` is a file of that name; only an output `-` is standard output.
  // An archive on a server (a postgresql:// URI) is no file: its connection is checked instead.
  for (const NamedPath& in : inputs)
    if (!in.path.empty() && !hw::IsServerLocation(in.path))
      seen.emplace_back(&in, ResolveOutput(in.path == kStandardOutputPath ? "./-" : in.path));
  const std::size_t n_inputs = seen.size();
  for (const NamedPath& out : outputs) {
    if (out.path.empty() || hw::IsServerLocation(out.path)) continue;
    const OutputTarget id = ResolveOutput(out.path);
    for (std::size_t k = 0; k < seen.size(); ++k) {
      const OutputTarget& other_id = seen[k].second;
      // A stream destroys no input, and many outputs may go to one (/dev/null); but a descriptor
      // (`-`) carries one output's bytes.
      const int descriptor = std::max(id.descriptor, other_id.descriptor);
      const bool may_share = k < n_inputs || descriptor < 0;
      if (!id.SameFileAs(other_id) || (id.kind == OutputKind::kStream && may_share)) continue;
      const NamedPath& other = *seen[k].first;
      ThrowBadInput(
          "request.output-clash",
          RequestField(out.option) + " " + out.path + " is the same file as " +
              RequestField(other.option) + " " + other.path +
              (k < n_inputs      ? ": writing it would destroy the input"
               : descriptor >= 0 ? ": " + DescriptorName(descriptor) + " carries one output only"
                                 : std::string(": two outputs cannot share one file")));
    }
    seen.emplace_back(&out, id);
  }
  // Then each output's own writability: a clash is the better message where both apply (a file
  // meant for a directory that another output creates).
  for (std::size_t k = n_inputs; k < seen.size(); ++k)
    if (!seen[k].first->in_made_directory) CheckWritable(*seen[k].first, seen[k].second);
}

void RefuseStandardOutput(const std::string& field, const std::string& path,
                          const std::string& what) {
  if (path != kStandardOutputPath) return;
  ThrowBadField("request." + field,
                RequestField(field) + " -: standard output cannot be " + what +
                    "; give a path (`-` is standard output only for an output that is one file)",
                {field, path, "", "", {}});
}

void RequireField(const std::string& field, bool given) {
  if (!given)
    ThrowBadField("request." + field, RequestField(field) + " is required",
                  {field, "", "", "", {}});
}

}  // namespace dtg::app
