#include "scenario_text.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "zmpc/walking/scenario.hpp"

namespace zmpc::test {

const char* const kBase = R"(name: base
robot:
  com_height: 0.8
  mass: 40
  foot: {length: 0.2, width: 0.1}
  safety_margin: 0.01
footsteps:
  steps: 4
  step_length: 0.2
  step_width: 0.2
timing:
  single_support: 0.7
  double_support: 0.1
  initial_double_support: 1.0
  final_double_support: 2.0
control_period: 0.02
preview:
  samples: 75
  period: 0.02
)";

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kBase;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    walking::parse_scenario(text, "walk.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace zmpc::test
