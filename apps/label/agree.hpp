#pragma once
// soty-label agree: kappa and F1 of two annotators (included by apps/label/main.cpp only).
#include <cstdio>
#include <string>

#include "common/app_main.hpp"
#include "soty/core/error.hpp"
#include "soty/io/labels.hpp"
#include "soty/label/agreement.hpp"

namespace soty::labelapp {

struct AgreeArgs {
  std::string a, b;
  soty::label::AgreementOptions agreement;
};

inline CLI::App* AddAgree(CLI::App* app, AgreeArgs& g) {
  CLI::App* agree_cmd = app->add_subcommand(
      "agree", "Agreement of two annotators: frame-level Cohen's kappa and interval F1");
  agree_cmd->add_option("a", g.a, "Reference labels A.labels.h5")->required();
  agree_cmd->add_option("b", g.b, "Labels B.labels.h5 of the same log")->required();
  agree_cmd
      ->add_option("--min-iou", g.agreement.min_iou,
                   "Intersection over union an interval match needs")
      ->check(soty::app::InRange(0.0, 1.0, /*open_lo=*/true));
  agree_cmd->add_flag("--include-none", g.agreement.include_none_intervals,
                      "Also match explicit none intervals");
  return agree_cmd;
}

inline int RunAgree(const AgreeArgs& g) {
  const soty::io::LabelSet a = soty::io::ReadLabels(g.a);
  const soty::io::LabelSet b = soty::io::ReadLabels(g.b);
  std::string why;
  if (!g.agreement.IsValid(&why)) throw soty::UsageError(why);
  const auto result = soty::label::CompareLabels(a, b, g.agreement, g.a, g.b);
  std::fputs(soty::label::FormatAgreement(result, g.a, g.b).c_str(), stdout);
  return soty::app::kExitOk;
}

}  // namespace soty::labelapp
