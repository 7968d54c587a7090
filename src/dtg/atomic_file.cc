#include "dtg/atomic_file.h"

#include "dtg/output_set.h"

namespace dtg {

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  // A set of one: the same temporary name, sweep, signal clean-up and `-` as every other output.
  OutputSet set;
  set.Add(path, contents);
  set.Commit();
}

}  // namespace dtg
