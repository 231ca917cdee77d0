#include "soty/team/controller.hpp"

namespace soty::team {

TeamController::~TeamController() = default;

}  // namespace soty::team
