// Substring checks for error-message tests.
#pragma once

#include <string>

namespace drillsim::test {

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace drillsim::test
