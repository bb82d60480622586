#pragma once
// EXPECT_REJECTED(message, layout, "text"): validate() must refuse `message` with a reason that
// contains `text` (the field, value and rule it names).

#include <string>

#include <gtest/gtest.h>

#define EXPECT_REJECTED(message_, layout_, text_)                                           \
  do {                                                                                      \
    const ::mtrf::msg::Verdict verdict_ = ::mtrf::msg::validate((message_), (layout_));     \
    const std::string expected_ = (text_);                                                  \
    EXPECT_FALSE(verdict_.ok()) << "accepted, expected a reason containing: " << expected_; \
    EXPECT_NE(verdict_.reason().find(expected_), std::string::npos)                         \
        << "reason: '" << verdict_.reason() << "' lacks '" << expected_ << "'";             \
  } while (0)
