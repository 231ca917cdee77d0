#pragma once
// The paper's Figs. 22 and 23 from a game log, drawn with OpenCV (no window):
//  - Fig. 22: the tracks of the ball and of every robot over a time interval, on a drawing of
//    the field, with a time mark (dot and label in seconds of game time) along each track
//    every `mark_period` seconds, start poses hollow, end poses filled;
//  - Fig. 23: the action each robot's ASM selected over the interval, as a step plot with the
//    six action names (agent::ActionId 1..6) on the y axis, one panel per robot.
// Also the replay of a whole game for soty-play --render (PNG frames) and --view (a window).
// See docs/play.md.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "soty/io/gamelog.hpp"
#include "soty/view/render.hpp"

namespace soty::view {

struct FigureOptions {
  double from = 0.0;            ///< seconds of game time, start of the interval (inclusive)
  std::optional<double> to;     ///< seconds, end of the interval (inclusive); nullopt = log end
  double mark_period = 1.0;     ///< seconds between time marks along the tracks (Fig. 22)
  double pixels_per_metre = 600.0;  ///< px/m for Fig. 22
  int plot_width = 1000;        ///< px, width of Fig. 23
  int panel_height = 240;       ///< px, height of each robot's panel in Fig. 23
  bool IsValid(std::string* why) const;
};

/// The frames [first, last] of `log` whose time lies in [from, to]. Throws UsageError when
/// the options are invalid or the interval holds fewer than two frames (the message gives the
/// log's length).
struct FrameRange {
  std::int64_t first = 0;  ///< frame index, inclusive
  std::int64_t last = 0;   ///< frame index, inclusive
};
FrameRange SelectFrames(const io::GameLog& log, const FigureOptions& options);

/// Colour (BGR) used for the ball and for the robots of team 0 (R) and team 1 (O).
cv::Scalar BallColour();
cv::Scalar TeamColour(int team);

/// The field-to-pixel transform of Fig. 22 for this field and options.
FieldTransform TracksTransform(const FieldGeometry& field, const FigureOptions& options);
/// Fig. 22. Throws UsageError as SelectFrames.
cv::Mat DrawTracksFigure(const io::GameLog& log, const FigureOptions& options);

/// Fig. 23. Frames whose action is unknown (-1) leave a gap. Throws UsageError as SelectFrames.
cv::Mat DrawActionFigure(const io::GameLog& log, const FigureOptions& options);

/// Paths written by WriteFigures.
struct FigurePaths {
  std::string tracks;   ///< Fig. 22 PNG
  std::string actions;  ///< Fig. 23 PNG
};
/// The two files WriteFigures writes (to check them before drawing).
FigurePaths FigurePathsFor(const std::string& out_dir, const std::string& prefix = "");
/// Writes both figures as PNG into `out_dir` (created if missing) as PREFIX_fig22_tracks.png and
/// PREFIX_fig23_actions.png ("fig22_tracks.png" etc. when prefix is empty). Throws DataError
/// when a file cannot be written, UsageError as SelectFrames.
FigurePaths WriteFigures(const io::GameLog& log, const FigureOptions& options,
                         const std::string& out_dir, const std::string& prefix = "");

// ---------------------------------------------------------------------------------------------
// Replaying a game: frames drawn by RenderFrame with a status band above them (game time and
// the score so far).

/// The score (goals of team 0, team 1) after the goal events up to and including `frame`.
std::array<int, 2> ScoreAt(const io::GameLog& log, std::int64_t frame);

/// RenderFrame of `frame` with a 32 px band above it showing "t = 12.34 s   R 1 : 0 O".
cv::Mat RenderStatusFrame(const io::GameLog& log, std::int64_t frame, const ViewOptions& options);

/// Writes every `every`-th frame (frames 0, every, 2*every, ...) of `log` to `dir` (created if
/// missing) as frame_NNNNNN.png (NNNNNN = frame index), with progress. Returns the number
/// written. Throws DataError if a file cannot be written, UsageError if every < 1.
std::int64_t WriteFramePngs(const io::GameLog& log, const std::string& dir, int every,
                            const ViewOptions& options);

/// True when an X display is available to OpenCV's highgui ($DISPLAY or $WAYLAND_DISPLAY set).
bool HaveDisplay();

/// Shows `log` in an OpenCV window at `speed` times real time (1 = real time, paced by the
/// wall clock; frames are skipped if drawing falls behind). Space pauses, q or Esc closes.
/// Throws UsageError when there is no display (HaveDisplay() false) or speed is not positive.
void ShowGame(const io::GameLog& log, const ViewOptions& options, double speed = 1.0,
              const std::string& title = "soty-play");

}  // namespace soty::view
