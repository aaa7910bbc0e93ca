// The message of the hvs::Exception a call throws, for the tests of "bad input gets a clear error that names the
// bad value": exceptionMessage([&] { call; }) is that message, or "(no hvs::Exception)" when the call returns;
// EXPECT_MESSAGE(call, text) expects the message to contain text.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include <halleyvs/exception.h>

namespace hvs_test {

template <class F> std::string exceptionMessage(F &&f)
{
  try {
    f();
  } catch (const hvs::Exception &e) {
    return e.getStringMessage();
  }
  return "(no hvs::Exception)";
}

} // namespace hvs_test

#define EXPECT_MESSAGE(call, text)                                                                                     \
  EXPECT_NE(hvs_test::exceptionMessage([&] { call; }).find(text), std::string::npos)                                   \
      << hvs_test::exceptionMessage([&] { call; })
