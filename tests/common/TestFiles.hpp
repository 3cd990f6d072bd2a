#pragma once
// Helpers for tests that write their own input files.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "ridgeline/grid/Expected.hpp"

namespace ridgeline::test {

//! A fresh path in the test's temporary directory, unique per test and name.
inline std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "ridgeline_" + info->test_suite_name() + "_" + info->name() + "_" + name;
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

//! Expects an Error whose code is `code` and whose message contains every fragment.
template <class T>
void expect_error(const Expected<T>& e, ErrorCode code, std::initializer_list<std::string> fragments,
                  int line = __builtin_LINE()) {
  SCOPED_TRACE("expect_error called from line " + std::to_string(line));
  ASSERT_FALSE(e.has_value());
  EXPECT_EQ(static_cast<int>(e.error().code), static_cast<int>(code)) << e.error().message;
  for (const auto& f : fragments) {
    EXPECT_NE(e.error().message.find(f), std::string::npos) << "'" << f << "' not in: " << e.error().message;
  }
}

}  // namespace ridgeline::test
