// Test helpers of tests/config: parse a configuration text, or parse it expecting an error.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "noisevsl/common/env.h"
#include "noisevsl/config/scenario.h"

namespace noisevsl::config::test_parse {

inline Result<Scenario> Parse(const std::string& text) {
  return ParseScenario(text, "t.toml", "/tmp", Env::Default());
}

// Parses and expects failure; returns the message ("" if it parsed).
inline std::string Errors(const std::string& text) {
  auto r = Parse(text);
  EXPECT_FALSE(r.ok()) << "expected an error for:\n" << text;
  return r.ok() ? std::string() : r.status().message();
}

}  // namespace noisevsl::config::test_parse
