#include "soty/agent/params.hpp"

#include <cmath>
#include <numbers>

namespace soty::agent {
namespace {

bool Fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

}  // namespace

bool ActionParams::IsValid(std::string* why) const {
  if (!opt::CheckAll(*this, why)) return false;
  if (!(shoot_keep_margin <= shoot_post_margin))
    return Fail(why, "`shoot_keep_margin` must be <= `shoot_post_margin`, not " +
                         opt::Num(shoot_keep_margin) + " > " + opt::Num(shoot_post_margin));
  return true;
}

bool SupervisorParams::IsValid(std::string* why) const { return opt::CheckAll(*this, why); }

bool InterventionParams::IsValid(std::string* why) const { return opt::CheckAll(*this, why); }

void ActionParams::Hash(Hasher& h) const { opt::HashAll(*this, h); }

void SupervisorParams::Hash(Hasher& h) const { opt::HashAll(*this, h); }

void InterventionParams::Hash(Hasher& h) const { opt::HashAll(*this, h); }

}  // namespace soty::agent
