// soty-record: game logs for training. `sim` plays the paper's training-data games in the
// simulator (docs/simulator.md); flags -> game::RecordOptions -> game::RecordTrainingGames.
// `udp` records a FIRASim-protocol vision feed without playing (docs/host.md).
// `video`, `render`, `calibrate`, `compare`: the overhead camera (docs/vision.md); flags ->
// vision:: options -> vision::RecordVideo, RenderVideo, RunCalibration, CompareToTruth.
// `repair` makes a log whose recorder was killed readable by h5py and h5dump
// (io::RepairGameLog; docs/formats.md).
//
// Built twice. soty-record-full runs every subcommand. soty-record (SOTY_RECORD_EXEC_FULL)
// runs `sim` and `repair` itself and hands `udp`, `video`, `render`, `calibrate` and
// `compare` to soty-record-full beside it (execv, the same arguments): those five link
// OpenCV (lib vision, and lib host through it), and loading its ~220 shared libraries cost
// every run of `soty-record sim` about 0.15 s of CPU (docs/speed.md, "Speed").
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "common/app_main.hpp"
#include "common/conditions.hpp"
#include "common/live.hpp"
#include "soty/core/error.hpp"
#include "soty/game/match.hpp"
#include "soty/host/host.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/vision/calibrate.hpp"
#include "soty/vision/record.hpp"
#include "soty/vision/render.hpp"

namespace {

#ifdef SOTY_RECORD_EXEC_FULL
// Replaces this process by soty-record-full from this program's folder with the same argv.
[[noreturn]] void ExecFull(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path full =
      (ec ? std::filesystem::path(argv[0]) : self).parent_path() / "soty-record-full";
  std::fflush(nullptr);
  ::execv(full.c_str(), argv);
  throw soty::UnavailableError(full.string() + ": cannot run it (" + std::strerror(errno) +
                               "); soty-record runs udp, video, render, calibrate and compare "
                               "through it, installed beside soty-record");
}
#endif

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "soty-record: record game logs (GAME.h5) for labelling and training.\n"
      "Subcommand `sim` plays simulated one-on-one MiroSot games; `udp` records a live vision\n"
      "feed; `repair` makes a log whose recorder was killed readable by h5py and h5dump;\n"
      "`video` reads an overhead camera's video (or a live camera); `render` makes a\n"
      "synthetic video of a logged game; `calibrate` makes the camera's CAL.yaml; `compare`\n"
      "measures a log against its truth."};
  app.require_subcommand(1, 1);

  soty::game::RecordOptions o;
  std::string field = "mirosot96";
  CLI::App* sim = app.add_subcommand(
      "sim",
      "Play the paper's training-data games in the simulator: both robots run the ASM without\n"
      "the intervention module. R keeps its speed (0.6 m/s) and style; the opponent O\n"
      "alternates a fast (0.75-0.90 m/s) and a slow (0.35-0.45 m/s) team with a seeded\n"
      "aggression in [0.1, 0.9]. Game i's seed is derived from --seed and i, so the same\n"
      "--seed gives the same files byte for byte. Writes DIR/game-000.h5, game-001.h5, ...,\n"
      "prints a line per game and the total goals. Existing logs are never replaced without\n"
      "--overwrite (the run refuses before playing).");
  soty::app::AddNumber(sim, "--games", &o.games, soty::opt::Closed(1, 1000000), "",
                       "Number of games");
  soty::app::AddMinutesFlag(sim, &o.minutes, "Minutes of game time per game");
  sim->add_option("--seed", o.seed, "Base seed of the run")
      ->check(soty::app::NonNegativeInteger())
      ->capture_default_str();
  sim->add_option("--out", o.out_dir, "Folder for the logs (created if missing)")->required();
  soty::app::AddFieldFlag(sim, &field);
  sim->add_flag("--overwrite", o.overwrite, "Replace existing logs in --out");
  soty::app::AddTeamSizeFlag(sim, &o.team_size,
                             "Robots a team: 1 (the paper's one-on-one games) or 3 (three a "
                             "side, each robot its own ASM, with the goal-area fouls; "
                             "docs/simulator.md)");
  soty::app::AddCameraNoiseFlags(sim, &o.position_noise, &o.heading_noise,
                                 "Camera noise in the logs, std dev of observed");
  soty::app::AddConditionFlags(sim, &o.conditions);

  soty::host::RecordUdpOptions u;
  std::string u_vision = "224.0.0.1:10002", u_team = "blue", u_defend = "-x", u_field = "vss3v3";
  CLI::App* udp = app.add_subcommand(
      "udp",
      "Record a FIRASim-protocol vision feed (Environment datagrams) as a game log (source udp)\n"
      "without playing: another team's match, a human driving. R (team 0 of the log) is\n"
      "--team's robot --robot, O the other team's --opponent. Stops after --duration seconds\n"
      "or on SIGINT / SIGTERM, closing the log. See docs/host.md.");
  udp->add_option("--vision", u_vision, "Where the Environment datagrams arrive")
      ->type_name("ADDR:PORT")
      ->capture_default_str();
  udp->add_option("--out", u.out, "The game log to write")->required()->type_name("GAME.h5");
  udp->add_option("--duration", u.duration, "Seconds of wall time (0: until stopped)")
      ->capture_default_str();
  udp->add_option("--team", u_team, "R's colour")
      ->check(CLI::IsMember({"blue", "yellow"}))
      ->capture_default_str();
  udp->add_option("--defend", u_defend, "The goal R defends: -x or +x")->capture_default_str();
  udp->add_option("--robot", u.robot, "R's robot id")
      ->check(soty::app::NonNegativeInteger())
      ->capture_default_str();
  udp->add_option("--opponent", u.opponent, "O's robot id in the other team")
      ->check(soty::app::NonNegativeInteger())
      ->capture_default_str();
  soty::app::AddFieldFlag(udp, &u_field);
  udp->add_flag("--overwrite", u.overwrite, "Replace an existing --out file");

  // --- video -----------------------------------------------------------------------------
  soty::vision::VideoRecordOptions vo;
  CLI::App* video = app.add_subcommand(
      "video",
      "Read an overhead colour camera's video (or a live camera) frame by frame and write the\n"
      "ball's and robots' poses as a game log with source `video`, times from the video's own\n"
      "timestamps. An object not found in a frame is marked not observed (docs/formats.md).");
  video->add_option("VIDEO", vo.video, "Video file (any that OpenCV's FFmpeg reads)");
  video->add_option("--camera", vo.camera, "Camera index instead of a video file");
  video->add_option("--calibration", vo.calibration, "CAL.yaml (soty-record calibrate)")
      ->required();
  video->add_option("--out", vo.out, "GAME.h5 to write")->required();
  video->add_option("--max-frames", vo.max_frames, "Stop after N frames (0 = all)")
      ->capture_default_str();
  video->add_flag("--overwrite", vo.overwrite, "Replace an existing GAME.h5");

  // --- render ----------------------------------------------------------------------------
  soty::vision::RenderOptions ro;
  std::string render_log, render_out, render_cal, render_truth;
  CLI::App* render = app.add_subcommand(
      "render",
      "Render a synthetic overhead video of a logged game: camera height and tilt, lens\n"
      "distortion, resolution, uneven light, flicker, noise, motion blur and compression set by\n"
      "flags, seeded. The video's frame i shows log frame start + i.");
  render->add_option("GAME", render_log, "Game log to render")->required();
  render->add_option("--out", render_out, "Video to write (.avi; .mkv with --codec ffv1)")
      ->required();
  render->add_option("--calibration-out", render_cal, "Write the exact calibration (CAL.yaml)");
  render->add_option("--truth-out", render_truth,
                     "Write the rendered frames' truth as a game log (observed = visible)");
  render->add_option("--width", ro.width, "Pixels")->capture_default_str();
  render->add_option("--height", ro.height, "Pixels")->capture_default_str();
  render->add_option("--camera-height", ro.camera_height, "Metres above the carpet")
      ->capture_default_str();
  render->add_option("--tilt", ro.tilt_deg, "Degrees from straight down")->capture_default_str();
  render->add_option("--focal", ro.focal, "Pixels (0 = fit the field)")->capture_default_str();
  render->add_option("--k1", ro.k1, "Radial distortion k1")->capture_default_str();
  render->add_option("--k2", ro.k2, "Radial distortion k2")->capture_default_str();
  render->add_option("--vignetting", ro.vignetting, "Light lost in the corners, [0, 0.9]")
      ->capture_default_str();
  render->add_option("--gradient", ro.gradient, "Light falling left to right, [0, 0.9]")
      ->capture_default_str();
  render->add_option("--flicker", ro.flicker, "Flicker amplitude, [0, 0.5]")->capture_default_str();
  render->add_option("--flicker-hz", ro.flicker_hz, "Flicker frequency, Hz")->capture_default_str();
  render->add_option("--noise", ro.noise, "Sensor noise, grey levels (sd)")->capture_default_str();
  render->add_option("--exposure", ro.exposure, "Shutter time for motion blur, s (0 = none)")
      ->capture_default_str();
  render->add_option("--blur-samples", ro.blur_samples, "Sub-frames over the exposure")
      ->capture_default_str();
  render->add_option("--codec", ro.codec, "mjpg (lossy) or ffv1 (lossless)")
      ->check(CLI::IsMember({"mjpg", "ffv1"}))
      ->capture_default_str();
  render->add_option("--quality", ro.quality, "JPEG quality for mjpg, [1, 100]")
      ->capture_default_str();
  render->add_option("--seed", ro.seed, "Seed of the noise and flicker")->capture_default_str();
  render->add_option("--start", ro.start, "Seconds into the log")->capture_default_str();
  render->add_option("--duration", ro.duration, "Seconds of video (0 = to the end)")
      ->capture_default_str();
  render->add_flag("--overwrite", ro.overwrite, "Replace existing output files");

  // --- calibrate -------------------------------------------------------------------------
  soty::vision::CalibrateOptions co;
  CLI::App* calibrate = app.add_subcommand(
      "calibrate",
      "Make CAL.yaml in a window: click the eleven field marks it asks for (the four goal posts,\n"
      "the centre spot, both ends of the centre line, and the four points where the corner\n"
      "blocks meet the side walls), then a patch of each colour class; keys: u undo, s skip a\n"
      "mark, q quit without saving. Each clicked mark is refined on the image's edges before\n"
      "the camera is fitted; a fit off by more than --max-reprojection-error is refused (a\n"
      "wrong --field). --clicks FILE replays clicks from a file (docs/vision.md).");
  calibrate->add_option("VIDEO", co.video, "Video file (its first frame, or --frame N)");
  calibrate->add_option("--camera", co.camera, "Camera index instead of a video file");
  calibrate->add_option("--out", co.out, "CAL.yaml to write")->required();
  calibrate->add_option("--frame", co.frame, "Frame of the video to show")->capture_default_str();
  calibrate->add_option("--clicks", co.clicks, "Replay clicks from this file");
  calibrate->add_option("--screenshot", co.screenshot, "Save the final window image (PNG)");
  soty::app::AddFieldFlag(calibrate, &co.field_name);
  calibrate->add_option("--robots", co.robots, "Robots per team to look for")
      ->capture_default_str();
  calibrate
      ->add_option("--focal", co.focal,
                   "Focal length, pixels, held fixed in the fit (0 = estimate it)")
      ->capture_default_str();
  calibrate->add_option("--layout", co.layout,
                        "YAML file whose `layout` map sets the robots' patch layout (a CAL.yaml "
                        "will do; default: docs/vision.md's)");
  calibrate
      ->add_option("--max-reprojection-error", co.max_reprojection_error,
                   "Refuse a fit whose RMS reprojection error exceeds this, pixels")
      ->capture_default_str();
  calibrate->add_flag("--no-refine{false}", co.refine,
                      "Fit the marks as clicked, without refining them on the image");
  calibrate->add_flag("--distortion", co.distortion, "Estimate radial distortion k1 too");
  calibrate->add_flag("--overwrite", co.overwrite, "Replace an existing CAL.yaml");

  // --- compare ---------------------------------------------------------------------------
  std::string truth_path, measured_path;
  CLI::App* compare = app.add_subcommand(
      "compare",
      "Measure a game log from `video` against the truth `render --truth-out` wrote: position\n"
      "and heading errors, the share of visible objects found, id swaps.");
  compare->add_option("TRUTH", truth_path, "Truth log")->required();
  compare->add_option("MEASURED", measured_path, "Measured log")->required();

  std::vector<std::string> repair_logs;
  CLI::App* repair = app.add_subcommand(
      "repair",
      "Make game logs whose recorder died (kill -9, a crash, a power cut) readable by plain\n"
      "HDF5 tools: clears the superblock's 'open for writing' marks in place, as h5clear -s\n"
      "does. soty's own tools read such logs without it. The frames up to the writer's last\n"
      "flush (at most the last 0.5 s of wall time is lost) are kept; nothing else changes.");
  repair->add_option("logs", repair_logs, "Game logs GAME.h5")->required();

  return soty::app::Main(app, argc, argv, [&] {
#ifdef SOTY_RECORD_EXEC_FULL
    if (udp->parsed() || video->parsed() || render->parsed() || calibrate->parsed() ||
        compare->parsed()) {
      ExecFull(argv);
    }
#else
    if (udp->parsed()) {
      u.vision = soty::app::Endpoint("--vision", u_vision);
      u.yellow = u_team == "yellow";
      u.defend = soty::app::DefendSide(u_defend);
      u.field = soty::app::Field(u_field);
      soty::app::InstallStopSignals();
      const soty::host::RecordUdpResult r = soty::host::RecordUdp(u, &soty::app::g_stop);
      std::printf("recorded %lld frames of %lld datagrams to %s (%lld not logged)\n", r.frames,
                  r.datagrams, u.out.c_str(), r.dropped);
      return soty::app::kExitOk;
    }
    if (video->parsed()) {
      const soty::vision::VideoRecordSummary s = soty::vision::RecordVideo(vo);
      std::printf(
          "recorded %lld frames to %s: ball missed in %lld, nothing found in %lld; "
          "detection %.3f ms CPU per frame\n",
          static_cast<long long>(s.frames), vo.out.c_str(), static_cast<long long>(s.ball_missed),
          static_cast<long long>(s.empty_frames), 1e3 * s.cpu_seconds_per_frame);
      return soty::app::kExitOk;
    }
    if (render->parsed()) {
      const soty::io::GameLog log = soty::io::ReadGameLog(render_log);
      const soty::vision::RenderSummary s =
          soty::vision::RenderVideo(log, render_out, ro, render_truth, render_cal);
      std::printf("rendered %lld frames (log frames %lld-%lld) to %s in %.2f s\n",
                  static_cast<long long>(s.frames), static_cast<long long>(s.first_log_frame),
                  static_cast<long long>(s.first_log_frame + s.frames - 1), render_out.c_str(),
                  s.seconds);
      return soty::app::kExitOk;
    }
    if (calibrate->parsed()) {
      const soty::vision::CalibrateSummary s = soty::vision::RunCalibration(co);
      std::printf(
          "wrote %s: %d field marks (%d refined on the image), reprojection error "
          "%.2f px (as clicked: %.2f px), %d colour classes; positions at the robots' "
          "top uncertain by %.2f mm median, %.2f mm at worst over the field\n",
          co.out.c_str(), s.marks, s.refined, s.reprojection_error, s.clicks_error, s.classes,
          1e3 * s.uncertainty.median, 1e3 * s.uncertainty.max);
      return soty::app::kExitOk;
    }
    if (compare->parsed()) {
      const soty::vision::AccuracyReport r = soty::vision::CompareToTruth(
          soty::io::ReadGameLog(truth_path), soty::io::ReadGameLog(measured_path));
      std::printf(
          "frames %lld; position error median %.2f mm, p99 %.2f mm; heading error "
          "median %.3f deg, p99 %.3f deg; found %lld of %lld visible (%.3f%%), %lld "
          "false, %lld swaps\n",
          static_cast<long long>(r.frames), 1e3 * r.position_median, 1e3 * r.position_p99,
          r.heading_median * 180.0 / 3.141592653589793, r.heading_p99 * 180.0 / 3.141592653589793,
          static_cast<long long>(r.found), static_cast<long long>(r.visible),
          100.0 * r.found_ratio(), static_cast<long long>(r.false_found),
          static_cast<long long>(r.swaps));
      std::printf(
          "robots: median %.2f mm, p99 %.2f mm, found %lld of %lld (%.3f%%); ball: "
          "median %.2f mm, p99 %.2f mm, found %lld of %lld (%.3f%%)\n",
          1e3 * r.robot_median, 1e3 * r.robot_p99, static_cast<long long>(r.robots_found),
          static_cast<long long>(r.robots_visible), 100.0 * r.robots_found_ratio(),
          1e3 * r.ball_median, 1e3 * r.ball_p99, static_cast<long long>(r.ball_found),
          static_cast<long long>(r.ball_visible), 100.0 * r.ball_found_ratio());
      return soty::app::kExitOk;
    }
#endif
    if (repair->parsed()) {
      for (const std::string& path : repair_logs) {
        const soty::io::GameLog log = soty::io::RepairGameLog(path);
        std::printf("repaired %s: %lld frames%s\n", path.c_str(),
                    static_cast<long long>(log.num_frames()),
                    log.cut ? " (cut: no end event)" : "");
      }
      return soty::app::kExitOk;
    }
    o.field = *soty::FieldGeometry::FromName(field);
    const soty::game::RecordSummary s = soty::game::RecordTrainingGames(o);
    std::printf("recorded %zu games (%.1f min each) in %s: goals R %d, O %d (%.2f s)\n",
                s.games.size(), o.minutes, o.out_dir.c_str(), s.goals[0], s.goals[1],
                s.wall_seconds);
    return soty::app::kExitOk;
  });
}
