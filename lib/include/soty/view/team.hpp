#pragma once
// Pictures of the team ASM (docs/team.md): the areas of each robot of a strategy on the field,
// for the team that defends -x (it attacks to the right), drawn with OpenCV (no window).
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "soty/geometry/field.hpp"
#include "soty/team/roles.hpp"

namespace soty::view {

/// Colour (BGR) of robot `index`'s area in the areas figure.
cv::Scalar AreaColour(int index);

/// The areas figure: each robot's area tinted in its colour (overlaps mix), outlined, its
/// home spot marked with the robot's number, a legend (number, role) and a title. To scale at
/// `pixels_per_metre` (> 0).
cv::Mat DrawAreasFigure(const FieldGeometry& field, const team::Strategy& strategy,
                        double pixels_per_metre = 600.0);

/// Writes DrawAreasFigure of every strategy to OUT_DIR/areas-NAME.png (OUT_DIR created if
/// missing) and returns the paths. Throws DataError when a file cannot be written.
std::vector<std::string> WriteAreasFigures(const FieldGeometry& field,
                                           const team::StrategyBook& book,
                                           const std::string& out_dir,
                                           double pixels_per_metre = 600.0);

}  // namespace soty::view
