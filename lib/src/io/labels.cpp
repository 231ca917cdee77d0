#include "soty/io/labels.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "io/common.hpp"
#include "io/hdf5.hpp"
#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/io/files.hpp"

namespace soty::io {
namespace {

bool ValidClass(std::int8_t c, const ClassSet& classes) {
  return c >= 0 && c <= classes.size();
}

std::string UnknownClassId(int c, const ClassSet& classes) {
  return "unknown class id " + std::to_string(c) +
         " (the file's classes: " + classes.Description() + ")";
}

// Checks the invariants of a label set; `file` names the file in messages.
void ValidateLabels(const LabelSet& l, const std::string& file) {
  if (l.uuid.empty()) throw DataError(file, "/@uuid", "is empty");
  if (l.log_uuid.empty()) throw DataError(file, "/@log_uuid", "is empty");
  if (l.log_num_frames < 0) {
    throw DataError(file, "/@log_num_frames",
                    "is negative (" + std::to_string(l.log_num_frames) + ")");
  }
  for (std::size_t i = 0; i < l.intervals.size(); ++i) {
    const LabelInterval& v = l.intervals[i];
    const std::string what = "interval " + std::to_string(i) + " [" +
                             std::to_string(v.start_frame) + ", " + std::to_string(v.end_frame) +
                             "]: ";
    if (v.start_frame < 0 || v.end_frame < v.start_frame) {
      throw DataError(file, "/end_frame", what + "needs 0 <= start_frame <= end_frame");
    }
    if (v.end_frame >= l.log_num_frames) {
      throw DataError(file, "/end_frame",
                      what + "ends outside the log (" + std::to_string(l.log_num_frames) +
                          " frames)");
    }
    if (!ValidClass(static_cast<std::int8_t>(v.cls), l.classes)) {
      throw DataError(file, "/class", what + UnknownClassId(static_cast<int>(v.cls), l.classes));
    }
    if (!std::isfinite(v.edited_at)) throw DataError(file, "/edited_at", what + "not finite");
    if (i > 0) {
      const LabelInterval& prev = l.intervals[i - 1];
      if (v.start_frame < prev.start_frame) {
        throw DataError(file, "/start_frame", what + "intervals are not sorted by start_frame");
      }
      if (v.start_frame <= prev.end_frame) {
        throw DataError(file, "/start_frame",
                        what + "overlaps the previous interval [" +
                            std::to_string(prev.start_frame) + ", " +
                            std::to_string(prev.end_frame) + "]");
      }
    }
  }
}

void WriteLabelsFile(const std::string& path, const LabelSet& l) {
  h5::File f = h5::File::Create(path, {.overwrite = true});
  const h5::Object& root = f.root();
  detail::WriteFormat(root, kLabelsFormat, kLabelsVersion);
  root.WriteAttribute("uuid", l.uuid);
  root.WriteAttribute("log_uuid", l.log_uuid);
  root.WriteAttribute<std::int64_t>("log_num_frames", l.log_num_frames);
  detail::WriteClassSet(root, l.classes);
  const std::size_t m = l.intervals.size();
  std::vector<std::int64_t> start(m), end(m);
  std::vector<std::int8_t> cls(m);
  std::vector<std::string> annotator(m);
  std::vector<double> edited(m);
  for (std::size_t i = 0; i < m; ++i) {
    start[i] = l.intervals[i].start_frame;
    end[i] = l.intervals[i].end_frame;
    cls[i] = static_cast<std::int8_t>(l.intervals[i].cls);
    annotator[i] = l.intervals[i].annotator;
    edited[i] = l.intervals[i].edited_at;
  }
  const hsize_t n = m;
  root.WriteDataset<std::int64_t>("start_frame", start, {n})
      .WriteAttribute("description", "first frame of each interval, inclusive");
  root.WriteDataset<std::int64_t>("end_frame", end, {n})
      .WriteAttribute("description", "last frame of each interval, inclusive");
  root.WriteDataset<std::int8_t>("class", cls, {n})
      .WriteAttribute("description", l.classes.Description());
  root.WriteStrings("annotator", annotator);
  h5::Object e = root.WriteDataset<double>("edited_at", edited, {n});
  e.WriteAttribute("units", "s");
  e.WriteAttribute("description", "time of the last edit, seconds since the Unix epoch (UTC)");
  e.Close();
  f.Close();
}

}  // namespace

std::string LabelsPathFor(const std::string& log_path) {
  std::filesystem::path p(log_path);
  if (p.extension() == ".h5") p.replace_extension();
  return p.string() + ".labels.h5";
}

void WriteLabels(const std::string& path, const LabelSet& labels) {
  LabelSet l = labels;
  if (l.uuid.empty()) l.uuid = RandomUuid();
  ValidateLabels(l, path);
  WriteFileAtomically(path, [&](const std::string& tmp) { WriteLabelsFile(tmp, l); },
                      {.keep_backup = true});
}

namespace {

LabelSet ReadLabelsFrom(const h5::File& f, const std::string& expected_log_uuid) {
  const std::string& path = f.path();
  const h5::Object& root = f.root();
  detail::CheckFormat(root, kLabelsFormat, kLabelsVersion);
  LabelSet l;
  l.uuid = root.ReadStringAttribute("uuid");
  l.log_uuid = root.ReadStringAttribute("log_uuid");
  l.log_num_frames = root.ReadAttribute<std::int64_t>("log_num_frames");
  l.classes = detail::ReadClassSet(root, path);
  if (!expected_log_uuid.empty() && l.log_uuid != expected_log_uuid) {
    throw DataError(path, "/@log_uuid",
                    "labels were made for log " + l.log_uuid + ", not " + expected_log_uuid);
  }
  const std::vector<std::int64_t> start = root.ReadDataset<std::int64_t>("start_frame", {-1});
  const long long m = static_cast<long long>(start.size());
  const std::vector<std::int64_t> end = root.ReadDataset<std::int64_t>("end_frame", {m});
  const std::vector<std::int8_t> cls = root.ReadDataset<std::int8_t>("class", {m});
  const std::vector<std::string> annotator = root.ReadStrings("annotator", m);
  const std::vector<double> edited = root.ReadDataset<double>("edited_at", {m});
  detail::RequireFinite(path, "/edited_at", edited);
  l.intervals.resize(start.size());
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (!ValidClass(cls[i], l.classes)) {
      throw DataError(path, "/class",
                      "interval " + std::to_string(i) + ": " + UnknownClassId(cls[i], l.classes));
    }
    l.intervals[i] = {start[i], end[i], static_cast<LabelClass>(cls[i]), annotator[i], edited[i]};
  }
  ValidateLabels(l, path);
  return l;
}

}  // namespace

LabelSet ReadLabels(const std::string& path, const std::string& expected_log_uuid) {
  return ReadLabelsFrom(h5::File::OpenRead(path, false, "labels file"), expected_log_uuid);
}

LabelSet ReadLabelsImage(std::span<const std::uint8_t> image, const std::string& name, const std::string& expected_log_uuid) {
  return ReadLabelsFrom(h5::File::OpenImage(image, name), expected_log_uuid);
}

void LabelsPerFrame(const LabelSet& labels, std::int64_t num_frames,
                    std::vector<LabelClass>* cls, std::vector<bool>* labelled) {
  const auto n = static_cast<std::size_t>(std::max<std::int64_t>(num_frames, 0));
  if (cls) cls->assign(n, LabelClass::kNone);
  if (labelled) labelled->assign(n, false);
  for (const LabelInterval& v : labels.intervals) {
    const std::int64_t a = std::max<std::int64_t>(v.start_frame, 0);
    const std::int64_t b = std::min<std::int64_t>(v.end_frame, num_frames - 1);
    for (std::int64_t i = a; i <= b; ++i) {
      const auto u = static_cast<std::size_t>(i);
      if (cls) (*cls)[u] = v.cls;
      if (labelled) (*labelled)[u] = true;
    }
  }
}

}  // namespace soty::io
