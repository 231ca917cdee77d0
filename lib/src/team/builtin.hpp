#pragma once
// The shipped data files, compiled in: CMake reads models/strategies/*.json into
// team_builtin.inc at configure time (lib/CMakeLists.txt), so the files stay the one place.
#include <string_view>

namespace soty::team::detail {
#include "team_builtin.inc"
}  // namespace soty::team::detail
