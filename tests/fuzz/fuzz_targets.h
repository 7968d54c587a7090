// The fuzz targets (docs/developing.md, "Fuzzing"): one in-memory parse per input format. Each
// feeds the bytes to the parser the program uses on that input; dtg::Error is a normal outcome
// and is swallowed, anything else (another exception, a crash, a sanitizer report) is a finding.
// The libFuzzer executables (fuzz_main.cc, DTG_FUZZ=ON) and the regression replay test
// (regression_test.cc, every build) both run inputs through RunFuzzInput.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace dtg::fuzz {

struct FuzzTarget {
  const char* name;  // tests/fuzz/corpus/<name>/, tests/fuzz/regressions/<name>/, fuzz_<name>
  void (*parse)(const std::string& input);
};

// Every target, in a fixed order.
const std::vector<FuzzTarget>& FuzzTargets();
// The target called `name`, nullptr when there is none.
const FuzzTarget* FindFuzzTarget(const std::string& name);
// Runs one input through `target`; returns normally when it parsed or threw dtg::Error.
void RunFuzzInput(const FuzzTarget& target, const std::string& input);

}  // namespace dtg::fuzz
