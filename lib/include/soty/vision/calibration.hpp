#pragma once
// The calibration file (CAL.yaml, OpenCV FileStorage YAML; docs/formats.md): the camera model,
// the colour classes, the robots' patch layout and which robots and field to expect.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "soty/geometry/field.hpp"
#include "soty/vision/camera.hpp"

namespace soty::vision {

inline constexpr const char* kCalibrationFormat = "soty.calibration";
inline constexpr int kCalibrationVersion = 1;

/// A colour class: pixels whose normalised chromaticity (r, g) = (R, G) / (R + G + B) lies
/// within chroma_radius of the reference colour's, and whose brightness (R + G + B) / 3 is in
/// [min_brightness, max_brightness]. Chromaticity does not change with the light's intensity,
/// so vignetting and flicker leave the class alone (the paper's normalised RGB), and the
/// lookup table (ColourLut) makes it one memory read per pixel (ssl-vision's way).
struct ColourClass {
  std::string name;               ///< e.g. "orange"; referred to by the layout
  std::array<double, 3> rgb{};    ///< reference colour R, G, B in [0, 255]
  double chroma_radius = 0.07;    ///< max distance in (r, g) chromaticity, dimensionless
  double min_brightness = 30.0;   ///< grey levels [0, 255]
  double max_brightness = 255.0;  ///< grey levels [0, 255]
  bool operator==(const ColourClass&) const = default;
};

/// Where the patches sit on a robot's top, in the robot's frame (x forward, y left, metres)
/// and what colours mean. Default: square patches of 30 mm, the team patch (blue or yellow) at
/// the rear left (-18, +18) mm, the id patch at the front right (+18, -18) mm, so the heading
/// is the direction from the team patch to the id patch turned by +45 degrees.
struct PatchLayout {
  Vec2 team_offset{-0.018, 0.018};  ///< metres, centre of the team patch in the robot frame
  Vec2 id_offset{0.018, -0.018};    ///< metres, centre of the id patch in the robot frame
  double patch_size = 0.030;        ///< metres, side of each square patch
  double robot_size = 0.075;        ///< metres, side of the square robot top
  double robot_height = 0.075;      ///< metres, height of the top above the carpet
  double ball_radius = 0.02135;     ///< metres
  std::array<std::string, 2> team_colours{"blue", "yellow"};     ///< class of team 0, team 1
  std::vector<std::string> id_colours{"green", "pink", "cyan"};  ///< class of id 0, 1, 2, ...
  std::string ball_colour = "orange";
  bool operator==(const PatchLayout&) const = default;
};

struct Calibration {
  CameraModel camera;
  std::vector<ColourClass> classes;  ///< the colour classes; names unique
  PatchLayout layout;
  FieldGeometry field;
  std::vector<std::int32_t> robot_team;  ///< shape = [K], team of each robot to look for
  std::vector<std::int32_t> robot_id;    ///< shape = [K], its id within its team
  std::array<std::string, 2> team_names{"R", "O"};
  std::array<Side, 2> team_sides{Side::kNegX, Side::kPosX};  ///< goal each team defends

  /// Index of the class named `name`, or -1.
  int ClassIndex(const std::string& name) const;
  /// Checks everything, including that every colour the layout names for the robots and the
  /// ball is a class. On failure *why names the field.
  bool IsValid(std::string* why) const;
};

/// The default colour classes the renderer paints with (and a hand-written file may start
/// from): orange, blue, yellow, green, pink, cyan.
std::vector<ColourClass> DefaultColourClasses();

/// Reads and validates CAL.yaml. Throws DataError naming the file and the field (a YAML path
/// such as `camera.fx` or `classes[2].rgb`).
Calibration ReadCalibration(const std::string& path);
/// The same from the file's text held in memory (`name` stands for the file in messages).
Calibration ReadCalibrationText(std::string_view text, const std::string& name);
/// The `layout` map of a YAML file (the keys of CAL.yaml's; a CAL.yaml will do), checked
/// (sizes in (0, 1) m, offsets apart). Throws DataError naming the file and the field.
PatchLayout ReadPatchLayout(const std::string& path);
/// Writes it (atomically: PATH.tmp then rename). Throws DataError; refuses an existing file
/// unless overwrite.
void WriteCalibration(const std::string& path, const Calibration& calibration,
                      bool overwrite = false);

}  // namespace soty::vision
