// ros2_stages_testing.hpp — what the ros2 stage tests share: the parameter a stage's rejected
// configuration names. Validation reports a contract check's ParamError at the parameter's place
// as a PipelineError "parameter '<name>' = <value>: ...", before any DDS entity exists.
#pragma once

#include <string>

#include "plexus/error.hpp"
#include "plexus/testing/stage_harness.hpp"

namespace plexus::ros2 {

// The parameter named by the error of configuring stage `type` with `yaml`; the whole text when
// the error names none, "<no error>" when the stage configured.
inline std::string param_error_of(const std::string& type, const std::string& yaml) {
  try {
    plexus::testing::StageHarness harness(type, yaml);
  } catch (const plexus::PipelineError& e) {
    const std::string text = e.what();
    const auto at = text.find("parameter '");
    if (at == std::string::npos) return text;
    const auto begin = at + 11;
    return text.substr(begin, text.find('\'', begin) - begin);
  }
  return "<no error>";
}

}  // namespace plexus::ros2
