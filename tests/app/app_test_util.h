#pragma once
// What the in-process tests of the jobs (tests/app) share.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "src/core/error.h"

namespace terrainfo::test {

// run() must throw a FieldError of `field` whose message holds `needle` and names no flag, and
// leave nothing at `out`.
template <typename Run>
void ExpectFieldError(Run run, const std::string& out, const std::string& field,
                      const std::string& needle) {
  try {
    run();
    ADD_FAILURE() << "no error for " << field;
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out)) << out;
}

}  // namespace terrainfo::test
