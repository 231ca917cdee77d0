#include "soty/vision/calibration.hpp"

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <span>

#include <opencv2/core.hpp>

#include "soty/core/error.hpp"
#include "soty/io/files.hpp"

namespace soty::vision {
namespace {

// Reading: every accessor names the YAML path of what it reads in its errors.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  cv::FileNode Child(const cv::FileNode& node, const std::string& path, const std::string& key,
                     bool required = true) const {
    cv::FileNode c = node[key];
    if (c.empty() && required) throw DataError(file_, Join(path, key), "missing");
    return c;
  }
  double Number(const cv::FileNode& node, const std::string& path, const std::string& key) const {
    const cv::FileNode c = Child(node, path, key);
    return AsNumber(c, Join(path, key));
  }
  double AsNumber(const cv::FileNode& c, const std::string& field) const {
    if (!c.isInt() && !c.isReal()) throw DataError(file_, field, "is not a number");
    const double v = static_cast<double>(c);
    if (!std::isfinite(v)) throw DataError(file_, field, "is not finite");
    return v;
  }
  int Int(const cv::FileNode& node, const std::string& path, const std::string& key) const {
    const cv::FileNode c = Child(node, path, key);
    if (!c.isInt()) throw DataError(file_, Join(path, key), "is not an integer");
    return static_cast<int>(c);
  }
  std::string String(const cv::FileNode& node, const std::string& path,
                     const std::string& key) const {
    const cv::FileNode c = Child(node, path, key);
    return AsString(c, Join(path, key));
  }
  std::string AsString(const cv::FileNode& c, const std::string& field) const {
    if (!c.isString()) throw DataError(file_, field, "is not a string");
    return static_cast<std::string>(c);
  }
  std::vector<double> Numbers(const cv::FileNode& node, const std::string& path,
                              const std::string& key, std::size_t n) const {
    const cv::FileNode c = Child(node, path, key);
    const std::string field = Join(path, key);
    if (!c.isSeq() || c.size() != n)
      throw DataError(file_, field, "must be a list of " + std::to_string(n) + " numbers");
    std::vector<double> v;
    for (std::size_t i = 0; i < n; ++i)
      v.push_back(AsNumber(c[static_cast<int>(i)], field + "[" + std::to_string(i) + "]"));
    return v;
  }
  std::vector<std::string> Strings(const cv::FileNode& node, const std::string& path,
                                   const std::string& key) const {
    const cv::FileNode c = Child(node, path, key);
    const std::string field = Join(path, key);
    if (!c.isSeq()) throw DataError(file_, field, "must be a list of strings");
    std::vector<std::string> v;
    for (std::size_t i = 0; i < c.size(); ++i)
      v.push_back(AsString(c[static_cast<int>(i)], field + "[" + std::to_string(i) + "]"));
    return v;
  }
  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

void WriteNumbers(cv::FileStorage& fs, const std::string& key, std::span<const double> v) {
  fs << key << "[:";
  for (double x : v) fs << x;
  fs << "]";
}

void WriteStrings(cv::FileStorage& fs, const std::string& key, std::span<const std::string> v) {
  fs << key << "[:";
  for (const std::string& s : v) fs << s;
  fs << "]";
}

bool LayoutIsValid(const PatchLayout& l, std::string* why) {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  for (double v : {l.patch_size, l.robot_size, l.robot_height, l.ball_radius})
    if (!(v > 0.0 && v < 1.0)) return fail("layout: sizes must be in (0, 1) metres");
  if (Distance(l.team_offset, l.id_offset) < 0.5 * l.patch_size)
    return fail("layout: team_offset and id_offset are too close to give a heading");
  if (l.id_colours.empty()) return fail("layout.id_colours: names no colour");
  return true;
}

}  // namespace

int Calibration::ClassIndex(const std::string& name) const {
  for (std::size_t i = 0; i < classes.size(); ++i)
    if (classes[i].name == name) return static_cast<int>(i);
  return -1;
}

bool Calibration::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  std::string w;
  if (!camera.IsValid(&w)) return fail("camera: " + w);
  if (!field.IsValid(&w)) return fail("field: " + w);
  if (classes.empty()) return fail("classes: no colour class");
  if (classes.size() > 250) return fail("classes: more than 250 classes");
  std::set<std::string> names;
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const ColourClass& c = classes[i];
    const std::string at = "classes[" + std::to_string(i) + "]";
    if (c.name.empty()) return fail(at + ".name: is empty");
    if (!names.insert(c.name).second) return fail(at + ".name: '" + c.name + "' appears twice");
    for (double v : c.rgb)
      if (!(v >= 0.0 && v <= 255.0)) return fail(at + ".rgb: each value must be in [0, 255]");
    if (c.rgb[0] + c.rgb[1] + c.rgb[2] <= 0.0) return fail(at + ".rgb: black has no chromaticity");
    if (!(c.chroma_radius > 0.0 && c.chroma_radius < 1.0))
      return fail(at + ".chroma_radius: must be in (0, 1)");
    if (!(c.min_brightness >= 0.0 && c.min_brightness < c.max_brightness &&
          c.max_brightness <= 255.0))
      return fail(at + ".min_brightness, max_brightness: need 0 <= min < max <= 255");
  }
  const PatchLayout& l = layout;
  if (!LayoutIsValid(l, why)) return false;
  auto need = [&](const std::string& colour, const std::string& field_name) {
    if (ClassIndex(colour) < 0) {
      if (why) *why = field_name + ": no colour class named '" + colour + "' in classes";
      return false;
    }
    return true;
  };
  if (!need(l.ball_colour, "layout.ball_colour")) return false;
  for (int t = 0; t < 2; ++t)
    if (!need(l.team_colours[t], "layout.team_colours[" + std::to_string(t) + "]")) return false;
  if (robot_team.empty()) return fail("robots: no robot to look for");
  if (robot_team.size() != robot_id.size()) return fail("robots: team and id counts differ");
  std::set<std::pair<int, int>> seen;
  for (std::size_t k = 0; k < robot_team.size(); ++k) {
    const std::string at = "robots[" + std::to_string(k) + "]";
    if (robot_team[k] != 0 && robot_team[k] != 1) return fail(at + ".team: must be 0 or 1");
    if (robot_id[k] < 0 || robot_id[k] >= static_cast<int>(l.id_colours.size()))
      return fail(at + ".id: no entry for it in layout.id_colours");
    if (!need(l.id_colours[robot_id[k]], "layout.id_colours[" + std::to_string(robot_id[k]) + "]"))
      return false;
    if (!seen.insert({robot_team[k], robot_id[k]}).second) return fail(at + ": appears twice");
  }
  if (team_sides[0] == team_sides[1]) return fail("team_sides: both teams defend one goal");
  return true;
}

std::vector<ColourClass> DefaultColourClasses() {
  return {{"orange", {255, 120, 20}}, {"blue", {40, 90, 235}},  {"yellow", {235, 215, 30}},
          {"green", {40, 200, 60}},   {"pink", {240, 60, 180}}, {"cyan", {30, 200, 210}}};
}

namespace {

// OpenCV's parse errors carry "FILE(LINE): what" (in cv::Exception::func, as OpenCV 4.6
// passes it): the field named is that line. Otherwise the file only.
DataError YamlError(const std::string& path, const cv::Exception& e) {
  const std::string& where = e.func;
  const std::size_t open = where.rfind("): ");
  if (open != std::string::npos) {
    const std::size_t paren = where.rfind('(', open);
    if (paren != std::string::npos && paren + 1 < open &&
        where.find_first_not_of("0123456789", paren + 1) == open)
      return DataError(path, "line " + where.substr(paren + 1, open - paren - 1),
                       "not valid YAML: " + where.substr(open + 3));
  }
  return DataError(path, "", std::string("not valid YAML: ") + e.err);
}

}  // namespace

namespace {

Calibration ReadCalibrationFrom(const cv::FileStorage& fs, const std::string& path);
PatchLayout ReadLayoutNode(const Reader& r, const cv::FileNode& lay);

// A calibration file is one YAML document whose top level is a block map. OpenCV 4.6's parser
// loops for ever on some texts that are not (tests/vision/data/fuzz-opencv-hang.yaml:
// after the first top-level collection ends before the end of the text, its stream loop
// stops advancing on a line that starts with '-'), so the text's outline is checked here
// first, by lines, and anything else is refused before OpenCV sees it:
//  - before the first key only blank lines, comments, `%` directives and one `---`;
//  - the first content line is a key (`name: ...`), not a sequence, flow collection or scalar;
//  - no later content line is indented less than that first key (a second document), and
//    no line that starts with `---` or `...` follows it (only blank lines and comments may
//    follow a `...` line).
// Files OpenCV writes (WriteCalibration) and hand-written maps pass unchanged.
void CheckOneYamlMap(std::string_view text, const std::string& name) {
  std::size_t first_indent = std::string_view::npos;
  bool ended = false;   // a `...` line was seen
  bool opened = false;  // a `---` line was seen before the first key
  std::size_t line_no = 0;
  for (std::size_t pos = 0; pos <= text.size();) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::size_t indent = line.find_first_not_of(' ');
    if (indent == std::string_view::npos || line[indent] == '#') continue;  // blank, comment
    const std::string_view content = line.substr(indent);
    const std::string where = "line " + std::to_string(line_no);
    auto marker = [&](std::string_view m) {
      if (content.substr(0, 3) != m) return false;
      const std::size_t rest = content.find_first_not_of(' ', 3);
      return rest == std::string_view::npos || content[rest] == '#';
    };
    if (ended)
      throw DataError(name, where, "not valid YAML: text after the end of the document ('...')");
    if (first_indent == std::string_view::npos) {
      if (indent == 0 && content[0] == '%') continue;  // a directive such as %YAML:1.0
      if (indent == 0 && marker("---")) {
        if (opened) throw DataError(name, where, "not valid YAML: an empty document");
        opened = true;
        continue;
      }
      const char c = content[0];
      if (c == '-' || c == '[' || c == '{' || c == '%' ||
          content.find(':') == std::string_view::npos)
        throw DataError(name, where,
                        "not valid YAML for a calibration file: the top level must be a map of "
                        "keys (name: value)");
      first_indent = indent;
      continue;
    }
    // OpenCV takes any line that starts with these three characters for the marker.
    if (content.substr(0, 3) == "---")
      throw DataError(name, where, "not valid YAML: a second document ('---') is not read");
    if (content.substr(0, 3) == "...") {
      if (!marker("..."))
        throw DataError(name, where, "not valid YAML: text after the end of the document ('...')");
      ended = true;
      continue;
    }
    if (indent < first_indent)
      throw DataError(name, where,
                      "not valid YAML: indented less than the first key (a second top-level "
                      "collection)");
  }
  if (first_indent == std::string_view::npos)
    throw DataError(name, "", "not valid YAML: no key in the file");
}

}  // namespace

namespace {

std::string ReadYamlFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw DataError(path, "", "no such file");
  if (std::filesystem::is_directory(path, ec)) throw DataError(path, "", "is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path, "", "cannot open: " + io::OsReason(errno));
  // A calibration file is a few kilobytes; a huge one is not a calibration file.
  constexpr std::streamsize kMaxBytes = std::streamsize{16} << 20;
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (static_cast<std::streamsize>(text.size()) > kMaxBytes)
      throw DataError(path, "", "larger than 16 MiB: not a calibration file");
  }
  if (in.bad()) throw DataError(path, "", "cannot read: " + io::OsReason(errno));
  return text;
}

// The checked text as an OpenCV FileStorage (READ | MEMORY).
void OpenYaml(std::string_view text, const std::string& name, cv::FileStorage& fs) {
  if (text.empty()) throw DataError(name, "", "is empty");
  // OpenCV's in-memory YAML parser reads up to a NUL; text with a NUL is not a YAML file.
  if (text.find('\0') != std::string_view::npos)
    throw DataError(name, "", "not valid YAML: contains a NUL byte");
  CheckOneYamlMap(text, name);
  try {
    if (!fs.open(std::string(text),
                 cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML))
      throw DataError(name, "", "cannot read as YAML");
  } catch (const cv::Exception& e) {
    throw YamlError(name, e);
  } catch (const std::exception& e) {
    // OpenCV's parser also lets std::length_error and the like out on some broken files
    // (found by fuzz/calibration_fuzz.cpp).
    throw DataError(name, "", std::string("not valid YAML: ") + e.what());
  }
}

}  // namespace

Calibration ReadCalibration(const std::string& path) {
  return ReadCalibrationText(ReadYamlFile(path), path);
}

Calibration ReadCalibrationText(std::string_view text, const std::string& name) {
  cv::FileStorage fs;
  OpenYaml(text, name, fs);
  return ReadCalibrationFrom(fs, name);
}

PatchLayout ReadPatchLayout(const std::string& path) {
  cv::FileStorage fs;
  OpenYaml(ReadYamlFile(path), path, fs);
  const Reader r(path);
  PatchLayout l;
  try {
    l = ReadLayoutNode(r, r.Child(fs.root(), "", "layout"));
  } catch (const cv::Exception& e) {
    throw DataError(path, "layout", std::string("cannot read: ") + e.err);
  }
  std::string why;
  if (!LayoutIsValid(l, &why)) {
    const std::size_t colon = why.find(": ");
    throw DataError(path, why.substr(0, colon), why.substr(colon + 2));
  }
  return l;
}

namespace {

PatchLayout ReadLayoutNode(const Reader& r, const cv::FileNode& lay) {
  PatchLayout l;
  const std::vector<double> to = r.Numbers(lay, "layout", "team_offset", 2);
  const std::vector<double> io = r.Numbers(lay, "layout", "id_offset", 2);
  l.team_offset = {to[0], to[1]};
  l.id_offset = {io[0], io[1]};
  l.patch_size = r.Number(lay, "layout", "patch_size");
  l.robot_size = r.Number(lay, "layout", "robot_size");
  l.robot_height = r.Number(lay, "layout", "robot_height");
  l.ball_radius = r.Number(lay, "layout", "ball_radius");
  const std::vector<std::string> tc = r.Strings(lay, "layout", "team_colours");
  if (tc.size() != 2) throw DataError(r.file(), "layout.team_colours", "must name 2 classes");
  l.team_colours = {tc[0], tc[1]};
  l.id_colours = r.Strings(lay, "layout", "id_colours");
  l.ball_colour = r.String(lay, "layout", "ball_colour");
  return l;
}

Calibration ReadCalibrationFrom(const cv::FileStorage& fs, const std::string& path) {
  const Reader r(path);
  Calibration c;
  try {
    const cv::FileNode root = fs.root();
    if (r.String(root, "", "format") != kCalibrationFormat)
      throw DataError(path, "format", "is not '" + std::string(kCalibrationFormat) + "'");
    const int version = r.Int(root, "", "version");
    if (version != kCalibrationVersion)
      throw DataError(path, "version",
                      "version " + std::to_string(version) +
                          " is not supported (this build reads " +
                          std::to_string(kCalibrationVersion) + ")");
    const cv::FileNode cam = r.Child(root, "", "camera");
    CameraModel& m = c.camera;
    m.width = r.Int(cam, "camera", "image_width");
    m.height = r.Int(cam, "camera", "image_height");
    m.fx = r.Number(cam, "camera", "fx");
    m.fy = r.Number(cam, "camera", "fy");
    m.cx = r.Number(cam, "camera", "cx");
    m.cy = r.Number(cam, "camera", "cy");
    const std::vector<double> dist = r.Numbers(cam, "camera", "dist_coeffs", 5);
    std::copy(dist.begin(), dist.end(), m.dist.begin());
    const std::vector<double> rot = r.Numbers(cam, "camera", "rotation", 9);
    std::copy(rot.begin(), rot.end(), m.rotation.begin());
    const std::vector<double> t = r.Numbers(cam, "camera", "translation", 3);
    std::copy(t.begin(), t.end(), m.translation.begin());

    const cv::FileNode fld = r.Child(root, "", "field");
    c.field.name = r.String(fld, "field", "name");
    c.field.length = r.Number(fld, "field", "length");
    c.field.width = r.Number(fld, "field", "width");
    c.field.goal_width = r.Number(fld, "field", "goal_width");
    c.field.goal_depth = r.Number(fld, "field", "goal_depth");
    c.field.corner = r.Number(fld, "field", "corner");
    c.field.wall_thickness = r.Number(fld, "field", "wall_thickness");
    c.field.centre_circle_radius = r.Number(fld, "field", "centre_circle_radius");
    c.field.AreasOfPreset();  // the calibration file gives no areas: the preset's

    const cv::FileNode cls = r.Child(root, "", "classes");
    if (!cls.isSeq()) throw DataError(path, "classes", "must be a list");
    for (std::size_t i = 0; i < cls.size(); ++i) {
      const std::string at = "classes[" + std::to_string(i) + "]";
      const cv::FileNode n = cls[static_cast<int>(i)];
      if (!n.isMap()) throw DataError(path, at, "must be a map");
      ColourClass cc;
      cc.name = r.String(n, at, "name");
      const std::vector<double> rgb = r.Numbers(n, at, "rgb", 3);
      cc.rgb = {rgb[0], rgb[1], rgb[2]};
      cc.chroma_radius = r.Number(n, at, "chroma_radius");
      cc.min_brightness = r.Number(n, at, "min_brightness");
      cc.max_brightness = r.Number(n, at, "max_brightness");
      c.classes.push_back(cc);
    }

    c.layout = ReadLayoutNode(r, r.Child(root, "", "layout"));

    const cv::FileNode robots = r.Child(root, "", "robots");
    if (!robots.isSeq()) throw DataError(path, "robots", "must be a list");
    for (std::size_t k = 0; k < robots.size(); ++k) {
      const std::string at = "robots[" + std::to_string(k) + "]";
      c.robot_team.push_back(r.Int(robots[static_cast<int>(k)], at, "team"));
      c.robot_id.push_back(r.Int(robots[static_cast<int>(k)], at, "id"));
    }
    const std::vector<std::string> names = r.Strings(root, "", "team_names");
    if (names.size() != 2) throw DataError(path, "team_names", "must have 2 names");
    c.team_names = {names[0], names[1]};
    const std::vector<double> sides = r.Numbers(root, "", "team_sides", 2);
    for (int s = 0; s < 2; ++s) {
      if (sides[s] != -1.0 && sides[s] != 1.0)
        throw DataError(path, "team_sides[" + std::to_string(s) + "]", "must be -1 or +1");
      c.team_sides[s] = sides[s] < 0 ? Side::kNegX : Side::kPosX;
    }
  } catch (const cv::Exception& e) {
    throw DataError(path, "", std::string("cannot read: ") + e.err);
  } catch (const DataError&) {
    throw;
  } catch (const std::exception& e) {
    throw DataError(path, "", std::string("cannot read: ") + e.what());
  }
  std::string why;
  if (!c.IsValid(&why)) {
    const std::size_t colon = why.find(": ");
    throw DataError(path, why.substr(0, colon), why.substr(colon + 2));
  }
  return c;
}

}  // namespace

void WriteCalibration(const std::string& path, const Calibration& c, bool overwrite) {
  std::string why;
  if (!c.IsValid(&why)) throw UsageError("calibration to write: " + why);
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(path, ec))
    throw DataError(path, "", "exists (pass `overwrite` to replace it)");
  const std::string tmp = path + ".tmp";
  try {
    cv::FileStorage fs(tmp, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw DataError(path, "", "cannot write");
    fs << "format" << kCalibrationFormat << "version" << kCalibrationVersion;
    const CameraModel& m = c.camera;
    fs << "camera"
       << "{";
    fs << "image_width" << m.width << "image_height" << m.height;
    fs << "fx" << m.fx << "fy" << m.fy << "cx" << m.cx << "cy" << m.cy;
    WriteNumbers(fs, "dist_coeffs", m.dist);
    WriteNumbers(fs, "rotation", m.rotation);
    WriteNumbers(fs, "translation", m.translation);
    const std::array<double, 9> h = m.GroundHomography();
    WriteNumbers(fs, "ground_homography", h);  // derived, for readers; ignored when read
    fs << "}";
    fs << "field"
       << "{";
    fs << "name" << c.field.name << "length" << c.field.length << "width" << c.field.width
       << "goal_width" << c.field.goal_width << "goal_depth" << c.field.goal_depth << "corner"
       << c.field.corner << "wall_thickness" << c.field.wall_thickness << "centre_circle_radius"
       << c.field.centre_circle_radius;
    fs << "}";
    fs << "classes"
       << "[";
    for (const ColourClass& cc : c.classes) {
      fs << "{"
         << "name" << cc.name;
      WriteNumbers(fs, "rgb", cc.rgb);
      fs << "chroma_radius" << cc.chroma_radius << "min_brightness" << cc.min_brightness
         << "max_brightness" << cc.max_brightness << "}";
    }
    fs << "]";
    const PatchLayout& l = c.layout;
    fs << "layout"
       << "{";
    const double to[2] = {l.team_offset.x, l.team_offset.y};
    const double io[2] = {l.id_offset.x, l.id_offset.y};
    WriteNumbers(fs, "team_offset", to);
    WriteNumbers(fs, "id_offset", io);
    fs << "patch_size" << l.patch_size << "robot_size" << l.robot_size << "robot_height"
       << l.robot_height << "ball_radius" << l.ball_radius;
    WriteStrings(fs, "team_colours", l.team_colours);
    WriteStrings(fs, "id_colours", l.id_colours);
    fs << "ball_colour" << l.ball_colour;
    fs << "}";
    fs << "robots"
       << "[";
    for (std::size_t k = 0; k < c.robot_team.size(); ++k)
      fs << "{:"
         << "team" << c.robot_team[k] << "id" << c.robot_id[k] << "}";
    fs << "]";
    WriteStrings(fs, "team_names", c.team_names);
    const double sides[2] = {Sign(c.team_sides[0]), Sign(c.team_sides[1])};
    WriteNumbers(fs, "team_sides", sides);
    fs.release();
  } catch (const cv::Exception& e) {
    throw DataError(path, "", std::string("cannot write: ") + e.err);
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw DataError(path, "", "cannot rename " + tmp + " over it: " + ec.message());
}

}  // namespace soty::vision
