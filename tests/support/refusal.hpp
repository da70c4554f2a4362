#pragma once
// The message a reader refuses a text with: read(text) must throw omni::FileError; the test fails
// (and this returns "") if it accepts the text instead.

#include <string>

#include <gtest/gtest.h>

#include "omni/core/checks.hpp"

namespace omni::testing {

template <typename Read>
std::string refusal_of(const Read& read, const std::string& text) {
  try {
    read(text);
  } catch (const FileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return {};
}

}  // namespace omni::testing
