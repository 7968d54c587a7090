// Helpers of the request tests (Validate() of options and workflow requests): the neutral error a
// check throws, and what such an error must carry.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "dtg/error.h"

namespace dtg::test {

// The error `check` throws; a test failure when it throws none.
inline Error ErrorOf(const std::function<void()>& check) {
  try {
    check();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return Error(ErrorKind::kBadInput, "", "");
}

// Bad input with `id` about `field`, whose neutral message names the field and no flag.
inline void ExpectField(const Error& e, const std::string& id, const std::string& field) {
  EXPECT_EQ(e.kind(), ErrorKind::kBadInput) << e.what();
  EXPECT_EQ(e.id(), id) << e.what();
  EXPECT_EQ(e.facts().field, field) << e.what();
  EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
}

}  // namespace dtg::test
