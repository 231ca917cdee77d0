#pragma once
// R's intervention module, chosen the same way by `soty-play match` and `soty-play host`:
// --model MODEL.h5, or --teacher (the rule-based teacher's rules played live), or neither (the
// ASM without intervention).
#include <string>

#include <CLI/CLI.hpp>

#include "soty/agent/agent.hpp"
#include "soty/rules/teacher.hpp"

namespace soty::app {

struct ModelChoice {
  std::string model;     ///< MODEL.h5, or ""
  bool teacher = false;  ///< the teacher's rules in place of a model
};

/// --model MODEL.h5 and --teacher (they exclude each other).
inline void AddModelFlags(CLI::App* cmd, ModelChoice* c, const std::string& model_help,
                          const std::string& teacher_help) {
  cmd->add_option("--model", c->model, model_help)->type_name("MODEL.h5");
  cmd->add_flag("--teacher", c->teacher, teacher_help)->excludes("--model");
}

/// The teacher's rules as R's intervention module on `field`, R defending `home_side`,
/// allowing for the camera's `position_noise` (metres) as R's agent does (rules::NoiseMargin).
inline agent::InterventionPolicy TeacherPolicy(const FieldGeometry& field, Side home_side,
                                               double position_noise = 0.0) {
  rules::TeacherOptions t;
  t.readiness.position_noise = position_noise;
  return agent::InterventionPolicy(rules::LivePolicy(field, home_side, t));
}

/// The name the log header and UUID give the teacher's policy.
inline constexpr const char* kTeacherPolicyName = "teacher";

}  // namespace soty::app
