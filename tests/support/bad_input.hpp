#pragma once
// Test support for bad-input tests: a good input text with one part replaced, and the message
// of the setik::Error that reading it throws.
#include <gtest/gtest.h>

#include <exception>
#include <string>

#include "setik/error.hpp"

namespace setik::test_support {

// The message of the setik::Error thrown by f(); fails the test when nothing (or something
// else) is thrown.
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a setik::Error: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no setik::Error thrown";
  return {};
}

// `text` with the first occurrence of `from` replaced by `to`; fails the test when `from` is
// not in `text` (the bad input would not be the one the test means).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto i = text.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  if (i == std::string::npos) return text;
  return text.replace(i, from.size(), to);
}

}  // namespace setik::test_support
