// Helpers shared by the tests: data paths and image comparison.
#pragma once

#include <string>

#include "aura/Image.h"

namespace aura::test {

// data/<name> as prepared by scripts/setup.sh; empty if it does not exist.
std::string DataFile(const std::string& name);

struct ImageDiff {
  double max = 0.0;   // largest channel difference, in [0, 1]
  double mean = 0.0;  // mean channel difference
};
ImageDiff Compare(const Image& a, const Image& b);  // sizes must match

// A fresh empty directory under the build tree for a test's outputs.
std::string TempDir(const std::string& name);

}  // namespace aura::test

// Skips the current test when a data file from scripts/setup.sh is missing.
#define AURA_REQUIRE_DATA(var, name)                                            \
  const std::string var = ::aura::test::DataFile(name);                          \
  if (var.empty()) GTEST_SKIP() << "data/" << name << " missing: run scripts/setup.sh"
