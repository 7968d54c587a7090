// The libFuzzer entry of one target; DTG_FUZZ_TARGET names it (tests/fuzz/CMakeLists.txt).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dtg::fuzz::FuzzTarget* const target = [] {
    const dtg::fuzz::FuzzTarget* t = dtg::fuzz::FindFuzzTarget(DTG_FUZZ_TARGET);
    if (!t) std::abort();
    return t;
  }();
  dtg::fuzz::RunFuzzInput(*target, std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
