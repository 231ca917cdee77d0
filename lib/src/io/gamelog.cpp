#include "soty/io/gamelog.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <numbers>
#include <set>
#include <thread>
#include <utility>

#include "io/chunk_encoder.hpp"
#include "io/common.hpp"
#include "io/hdf5.hpp"
#include "soty/core/check.hpp"
#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/log.hpp"
#include "soty/io/files.hpp"
#include "soty/io/schema.hpp"

namespace soty::io {
namespace {

constexpr std::int64_t kEventChunk = 256;
// The largest known /events kind (features/play.hpp EventKind).
constexpr std::int32_t kMaxEventKind = static_cast<std::int32_t>(EventKind::kGoalKick);
constexpr const char* kEventKindNames =
    "0 kickoff, 1 goal, 2 free_ball, 3 end, 4 penalty_kick, 5 free_kick, 6 goal_kick";

// One row of /events, in memory.
struct EventRow {
  std::int64_t frame;
  std::int32_t kind;
  std::int32_t team;
};

h5::DatatypeHandle EventFileType(const std::string& file) {
  const char* what = "cannot make the event type";
  h5::DatatypeHandle t(h5::Check(H5Tcreate(H5T_COMPOUND, 16), file, "/events", what));
  h5::CheckStatus(H5Tinsert(t.get(), "frame", 0, H5T_STD_I64LE), file, "/events", what);
  h5::CheckStatus(H5Tinsert(t.get(), "kind", 8, H5T_STD_I32LE), file, "/events", what);
  h5::CheckStatus(H5Tinsert(t.get(), "team", 12, H5T_STD_I32LE), file, "/events", what);
  return t;
}

h5::DatatypeHandle EventMemoryType(const std::string& file) {
  const char* what = "cannot make the event type";
  h5::DatatypeHandle t(h5::Check(H5Tcreate(H5T_COMPOUND, sizeof(EventRow)), file, "/events", what));
  h5::CheckStatus(H5Tinsert(t.get(), "frame", offsetof(EventRow, frame), H5T_NATIVE_INT64), file,
                  "/events", what);
  h5::CheckStatus(H5Tinsert(t.get(), "kind", offsetof(EventRow, kind), H5T_NATIVE_INT32), file,
                  "/events", what);
  h5::CheckStatus(H5Tinsert(t.get(), "team", offsetof(EventRow, team), H5T_NATIVE_INT32), file,
                  "/events", what);
  return t;
}

// -1 or an agent::ActionId: 1-6 the paper's actions, 7-9 the defence moves (agent::kMaxActionId).
bool ValidAction(std::int8_t a) {
  return a == -1 || (a >= 1 && a <= 9);
}

int SideValue(Side s) {
  return static_cast<int>(s);
}

// Checks every header field; `file` names the file in messages.
void ValidateHeader(const GameLogHeader& h, const std::string& file) {
  if (h.uuid.empty()) throw DataError(file, "/@uuid", "is empty");
  std::string why;
  if (!h.field.IsValid(&why)) throw DataError(file, "/@field_*", "invalid field geometry: " + why);
  if (!std::isfinite(h.frame_period) || h.frame_period <= 0.0) {
    throw DataError(file, "/@frame_period",
                    "must be a positive number of seconds, not " + std::to_string(h.frame_period));
  }
  if (h.source != "sim" && h.source != "video" && h.source != "udp") {
    throw DataError(file, "/@source", "is '" + h.source + "', expected sim, video or udp");
  }
  for (Side s : h.team_sides) {
    if (s != Side::kNegX && s != Side::kPosX) {
      throw DataError(file, "/@team_sides", "each side must be -1 or +1");
    }
  }
  if (h.team_sides[0] == h.team_sides[1]) {
    throw DataError(file, "/@team_sides", "both teams defend the same goal");
  }
  if (h.robot_team.size() != h.robot_id.size()) {
    throw DataError(file, "/robot_id",
                    "has " + std::to_string(h.robot_id.size()) + " entries but /robot_team has " +
                        std::to_string(h.robot_team.size()));
  }
  if (h.robot_team.empty()) throw DataError(file, "/robot_team", "a log needs at least one robot");
  std::set<std::pair<int, int>> seen;
  for (std::size_t k = 0; k < h.robot_team.size(); ++k) {
    if (h.robot_team[k] != 0 && h.robot_team[k] != 1) {
      throw DataError(file, "/robot_team",
                      "robot " + std::to_string(k) + ": team " + std::to_string(h.robot_team[k]) +
                          " is not 0 or 1");
    }
    if (h.robot_id[k] < 0) {
      throw DataError(file, "/robot_id", "robot " + std::to_string(k) + ": negative id");
    }
    if (!seen.insert({h.robot_team[k], h.robot_id[k]}).second) {
      throw DataError(file, "/robot_id",
                      "robot " + std::to_string(k) + ": team " + std::to_string(h.robot_team[k]) +
                          " id " + std::to_string(h.robot_id[k]) + " appears twice");
    }
  }
}

// Splits "x, y, heading" into its names.
std::vector<std::string> SplitColumns(std::string_view s) {
  std::vector<std::string> out;
  while (!s.empty()) {
    const std::size_t comma = s.find(", ");
    out.emplace_back(s.substr(0, comma));
    if (comma == std::string_view::npos) break;
    s.remove_prefix(comma + 2);
  }
  return out;
}

// A dataset's metadata attributes from its entry: units, columns, description, in that order.
void WriteEntryAttributes(const h5::Object& d, const SchemaEntry& e, bool description = true) {
  if (!e.unit.empty()) d.WriteAttribute("units", e.unit);
  if (!e.columns.empty()) d.WriteStringsAttribute("columns", SplitColumns(e.columns));
  if (description && !e.description.empty()) d.WriteAttribute("description", e.description);
}

// The header: the table's root attributes and its two robot datasets, each with how it is
// written from a GameLogHeader and read (and checked) into one. WriteHeader and ReadHeader go
// through the table in its order.
struct HeaderCodec {
  std::string_view path;
  void (*write)(const h5::Object& root, const char* name, const GameLogHeader& h);
  void (*read)(const h5::Object& root, const char* name, GameLogHeader& h);
  // For an optional entry the file lacks: what the header takes instead.
  void (*absent)(GameLogHeader& h) = nullptr;
};

double ReadFinite(const h5::Object& root, const char* name) {
  const double v = root.ReadAttribute<double>(name);
  detail::RequireFinite(root.file(), root.AttributeField(name), v);
  return v;
}

template <double FieldGeometry::*M>
constexpr HeaderCodec FieldLength(std::string_view path) {
  return {path,
          [](const h5::Object& root, const char* name, const GameLogHeader& h) {
            root.WriteAttribute(name, h.field.*M);
          },
          [](const h5::Object& root, const char* name, GameLogHeader& h) {
            h.field.*M = ReadFinite(root, name);
          },
          // An area written before the areas were: the preset's (FieldGeometry::AreasOfPreset).
          [](GameLogHeader& h) {
            FieldGeometry preset;
            preset.name = h.field.name;
            preset.AreasOfPreset();
            h.field.*M = preset.*M;
          }};
}

template <std::string GameLogHeader::*M>
constexpr HeaderCodec Text(std::string_view path) {
  return {path,
          [](const h5::Object& root, const char* name, const GameLogHeader& h) {
            root.WriteAttribute(name, h.*M);
          },
          [](const h5::Object& root, const char* name, GameLogHeader& h) {
            h.*M = root.ReadStringAttribute(name);
          }};
}

template <std::vector<std::int32_t> GameLogHeader::*M>
constexpr HeaderCodec RobotTable(std::string_view path) {
  return {path,
          [](const h5::Object& root, const char* name, const GameLogHeader& h) {
            const hsize_t k = (h.*M).size();
            WriteEntryAttributes(root.WriteDataset<std::int32_t>(name, h.*M, {k}),
                                 *FindEntry(GameLogSchema(), name));
          },
          [](const h5::Object& root, const char* name, GameLogHeader& h) {
            h.*M = root.ReadDataset<std::int32_t>(name, {-1});
          }};
}

const HeaderCodec kHeaderCodecs[] = {
    {"format",
     [](const h5::Object& root, const char* name, const GameLogHeader&) {
       root.WriteAttribute(name, kGameLogFormat);
     },
     [](const h5::Object&, const char*, GameLogHeader&) {}},  // checked first, with the version
    {"version",
     [](const h5::Object& root, const char* name, const GameLogHeader&) {
       root.WriteAttribute<std::int32_t>(name, kGameLogVersion);
     },
     [](const h5::Object&, const char*, GameLogHeader&) {}},
    Text<&GameLogHeader::uuid>("uuid"),
    {"field_name",
     [](const h5::Object& root, const char* name, const GameLogHeader& h) {
       root.WriteAttribute(name, h.field.name);
     },
     [](const h5::Object& root, const char* name, GameLogHeader& h) {
       h.field.name = root.ReadStringAttribute(name);
     }},
    FieldLength<&FieldGeometry::length>("field_length"),
    FieldLength<&FieldGeometry::width>("field_width"),
    FieldLength<&FieldGeometry::goal_width>("field_goal_width"),
    FieldLength<&FieldGeometry::goal_depth>("field_goal_depth"),
    FieldLength<&FieldGeometry::corner>("field_corner"),
    FieldLength<&FieldGeometry::wall_thickness>("field_wall_thickness"),
    FieldLength<&FieldGeometry::centre_circle_radius>("field_centre_circle_radius"),
    FieldLength<&FieldGeometry::goal_area_depth>("field_goal_area_depth"),
    FieldLength<&FieldGeometry::goal_area_width>("field_goal_area_width"),
    FieldLength<&FieldGeometry::penalty_area_depth>("field_penalty_area_depth"),
    FieldLength<&FieldGeometry::penalty_area_width>("field_penalty_area_width"),
    FieldLength<&FieldGeometry::penalty_mark>("field_penalty_mark"),
    {"frame_period",
     [](const h5::Object& root, const char* name, const GameLogHeader& h) {
       root.WriteAttribute(name, h.frame_period);
     },
     [](const h5::Object& root, const char* name, GameLogHeader& h) {
       h.frame_period = ReadFinite(root, name);
     }},
    Text<&GameLogHeader::source>("source"),
    {"seed",
     [](const h5::Object& root, const char* name, const GameLogHeader& h) {
       root.WriteAttribute<std::uint64_t>(name, h.seed);
     },
     [](const h5::Object& root, const char* name, GameLogHeader& h) {
       h.seed = root.ReadAttribute<std::uint64_t>(name);
     }},
    {"team_names",
     [](const h5::Object& root, const char* name, const GameLogHeader& h) {
       root.WriteStringsAttribute(name, {h.team_names[0], h.team_names[1]});
     },
     [](const h5::Object& root, const char* name, GameLogHeader& h) {
       const std::vector<std::string> names = root.ReadStringsAttribute(name);
       if (names.size() != 2) {
         throw DataError(root.file(), root.AttributeField(name),
                         "has " + std::to_string(names.size()) + " names, expected 2");
       }
       h.team_names = {names[0], names[1]};
     }},
    {"team_sides",
     [](const h5::Object& root, const char* name, const GameLogHeader& h) {
       const std::int32_t sides[2] = {SideValue(h.team_sides[0]), SideValue(h.team_sides[1])};
       root.WriteArrayAttribute<std::int32_t>(name, sides);
     },
     [](const h5::Object& root, const char* name, GameLogHeader& h) {
       const std::vector<std::int32_t> sides = root.ReadArrayAttribute<std::int32_t>(name);
       if (sides.size() != 2) {
         throw DataError(root.file(), root.AttributeField(name),
                         "has " + std::to_string(sides.size()) + " values, expected 2");
       }
       for (int t = 0; t < 2; ++t) {
         if (sides[t] != -1 && sides[t] != 1) {
           throw DataError(
               root.file(), root.AttributeField(name),
               "team " + std::to_string(t) + ": " + std::to_string(sides[t]) + " is not -1 or +1");
         }
         h.team_sides[t] = static_cast<Side>(sides[t]);
       }
     }},
    Text<&GameLogHeader::created_at>("created_at"),
    Text<&GameLogHeader::notes>("notes"),
    RobotTable<&GameLogHeader::robot_team>("robot_team"),
    RobotTable<&GameLogHeader::robot_id>("robot_id"),
};

// The table's header entries (every root attribute, and the datasets before the frames), in
// file order, each with its codec.
const std::vector<std::pair<const SchemaEntry*, const HeaderCodec*>>& HeaderEntries() {
  static const auto entries = [] {
    std::vector<std::pair<const SchemaEntry*, const HeaderCodec*>> v;
    for (const SchemaEntry& e : GameLogSchema().entries) {
      if (e.path.find('@') != std::string_view::npos) continue;  // an object's attribute
      if (e.kind == SchemaKind::kDataset && e.path != "robot_team" && e.path != "robot_id")
        continue;  // the frames and events
      const HeaderCodec* codec = nullptr;
      for (const HeaderCodec& c : kHeaderCodecs)
        if (c.path == e.path) codec = &c;
      SOTY_CHECK(codec != nullptr, "game log header entry without a codec: " + std::string(e.path));
      SOTY_CHECK((!e.optional && e.since == 1) || codec->absent,
                 "optional or newer header entry without a default: " + std::string(e.path));
      v.emplace_back(&e, codec);
    }
    SOTY_CHECK(v.size() == std::size(kHeaderCodecs), "a header codec without a schema entry");
    return v;
  }();
  return entries;
}

void WriteHeader(const h5::File& f, const GameLogHeader& h) {
  for (const auto& [entry, codec] : HeaderEntries())
    codec->write(f.root(), std::string(entry->path).c_str(), h);
}

GameLogHeader ReadHeader(const h5::File& f) {
  const h5::Object& root = f.root();
  const int version = detail::CheckFormatVersions(root, kGameLogFormat, 1, kGameLogVersion);
  GameLogHeader h;
  for (const auto& [entry, codec] : HeaderEntries()) {
    const std::string name(entry->path);
    // An entry newer than the file, or optional, may be absent: the header takes its default.
    if ((entry->optional || entry->since > version) &&
        !(entry->kind == SchemaKind::kDataset ? root.Has(name) : root.HasAttribute(name))) {
      codec->absent(h);
      continue;
    }
    codec->read(root, name.c_str(), h);
  }
  h.has_wheels = root.Has("wheels");  // optional (soty-play serve's logs)
  ValidateHeader(h, f.path());
  return h;
}

std::string FrameText(std::int64_t i) {
  return "frame " + std::to_string(i);
}

// Refuses a position more than kMaxOffField outside the field (goal depth included); `where`
// gives the frame (and robot) for the message, made only on failure.
template <class Where>
void CheckOnField(const FieldGeometry& field, Vec2 p, const std::string& file, const char* what,
                  Where&& where) {
  if (!NearField(field, p)) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "(%.3f, %.3f) m is more than %.1f m outside the %.2f x %.2f m field", p.x, p.y,
                  kMaxOffField, field.length, field.width);
    throw DataError(file, what, where() + ": " + buf);
  }
}

// ---------------------------------------------------------------------------------------------
// The frame datasets: the entries of GameLogSchema() whose first dimension is "frames". Their
// storage (type, shape, chunks, attributes), the order they are written in, reading them back
// and checking their sizes all come from the table; a codec below says only how one column's
// values get from a FrameRecord into file rows and from file rows into a GameLog.

using Bytes = std::vector<unsigned char>;

template <class V>
void Put(Bytes& out, V v) {
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), p, p + sizeof(V));
}

template <class V>
std::vector<V> Take(const Bytes& in) {
  std::vector<V> v(in.size() / sizeof(V));
  if (!v.empty()) std::memcpy(v.data(), in.data(), v.size() * sizeof(V));
  return v;
}

struct FrameCodec {
  std::string_view path;
  bool per_robot;     // GameLog holds one element per frame and robot (else one per frame)
  bool may_be_empty;  // an empty GameLog vector stands for a default (no actions; all observed)
  // Whether a log with this header has the dataset (its format version having it). nullptr:
  // every log has it.
  bool (*in_log)(const GameLogHeader& h);
  const char* absent_why;  // the message when in_log is false but GameLog holds values
  // Appends frame `f`'s values (one row of the dataset) to `out`; k robots.
  void (*put)(const FrameRecord& f, std::size_t k, Bytes& out);
  // Stores the n rows read from the file into `log`.
  void (*take)(const Bytes& rows, GameLog& log);
  // Elements `log` holds.
  std::size_t (*held)(const GameLog& log);
};

constexpr FrameCodec kCodecs[] = {
    {"time", false, false, nullptr, "",
     [](const FrameRecord& f, std::size_t, Bytes& out) { Put(out, f.time); },
     [](const Bytes& rows, GameLog& log) { log.time = Take<double>(rows); },
     [](const GameLog& log) { return log.time.size(); }},
    {"ball", false, false, nullptr, "",
     [](const FrameRecord& f, std::size_t, Bytes& out) {
       Put(out, f.ball.x);
       Put(out, f.ball.y);
     },
     [](const Bytes& rows, GameLog& log) {
       const std::vector<double> v = Take<double>(rows);
       log.ball.resize(v.size() / 2);
       for (std::size_t i = 0; i < log.ball.size(); ++i) log.ball[i] = {v[2 * i], v[2 * i + 1]};
     },
     [](const GameLog& log) { return log.ball.size(); }},
    {"robots", true, false, nullptr, "",
     [](const FrameRecord& f, std::size_t, Bytes& out) {
       for (const Pose& p : f.robots) {
         Put(out, p.position.x);
         Put(out, p.position.y);
         Put(out, p.heading);
       }
     },
     [](const Bytes& rows, GameLog& log) {
       const std::vector<double> v = Take<double>(rows);
       log.robots.resize(v.size() / 3);
       for (std::size_t i = 0; i < log.robots.size(); ++i)
         log.robots[i] = {{v[3 * i], v[3 * i + 1]}, v[3 * i + 2]};
     },
     [](const GameLog& log) { return log.robots.size(); }},
    {"action", true, true, nullptr, "",
     [](const FrameRecord& f, std::size_t, Bytes& out) {
       for (std::int8_t a : f.action) Put(out, a);
     },
     [](const Bytes& rows, GameLog& log) { log.action = Take<std::int8_t>(rows); },
     [](const GameLog& log) { return log.action.size(); }},
    {"wheels", true, false, [](const GameLogHeader& h) { return h.has_wheels; },
     "the header has no wheels",
     [](const FrameRecord& f, std::size_t, Bytes& out) {
       for (const std::array<double, 2>& w : f.wheels) {
         Put(out, w[0]);
         Put(out, w[1]);
       }
     },
     [](const Bytes& rows, GameLog& log) {
       const std::vector<double> v = Take<double>(rows);
       log.wheels.resize(v.size() / 2);
       for (std::size_t i = 0; i < log.wheels.size(); ++i) log.wheels[i] = {v[2 * i], v[2 * i + 1]};
     },
     [](const GameLog& log) { return log.wheels.size(); }},
    {"ball_observed", false, true, nullptr, "",
     [](const FrameRecord& f, std::size_t, Bytes& out) {
       Put<std::uint8_t>(out, f.ball_observed ? 1 : 0);
     },
     [](const Bytes& rows, GameLog& log) { log.ball_observed = Take<std::uint8_t>(rows); },
     [](const GameLog& log) { return log.ball_observed.size(); }},
    {"robots_observed", true, true, nullptr, "",
     [](const FrameRecord& f, std::size_t k, Bytes& out) {
       for (std::size_t r = 0; r < k; ++r)
         Put<std::uint8_t>(out, f.robots_observed.empty() || f.robots_observed[r] ? 1 : 0);
     },
     [](const Bytes& rows, GameLog& log) { log.robots_observed = Take<std::uint8_t>(rows); },
     [](const GameLog& log) { return log.robots_observed.size(); }},
};

h5::TypeInfo NumericType(SchemaType t) {
  switch (t) {
    case SchemaType::kFloat64:
      return h5::TypeOf<double>();
    case SchemaType::kInt8:
      return h5::TypeOf<std::int8_t>();
    case SchemaType::kUint8:
      return h5::TypeOf<std::uint8_t>();
    case SchemaType::kInt32:
      return h5::TypeOf<std::int32_t>();
    case SchemaType::kInt64:
      return h5::TypeOf<std::int64_t>();
    case SchemaType::kUint64:
      return h5::TypeOf<std::uint64_t>();
    case SchemaType::kString:
    case SchemaType::kEvents:
      break;
  }
  SOTY_CHECK(false, "not a numeric schema type");
  return {};
}

// One frame dataset: its table entry, its codec and its element type.
struct FrameColumn {
  const SchemaEntry* entry;
  const FrameCodec* codec;
  h5::TypeInfo type;
  std::string name;   // "time"
  std::string field;  // "/time", for messages
  bool is_time;       // the frame count: written last, read first
  bool InLog(const GameLogHeader& h) const { return !codec->in_log || codec->in_log(h); }
  // The dataset's shape: -1 (any) for frames, K for robots, the extent of a fixed dimension.
  std::vector<long long> Shape(std::size_t k) const {
    std::vector<long long> s;
    for (int d = 0; d < entry->rank; ++d) {
      const SchemaDim& dim = entry->shape[d];
      s.push_back(dim.name == "frames"   ? -1
                  : dim.name == "robots" ? static_cast<long long>(k)
                                         : dim.extent);
    }
    return s;
  }
  std::size_t ValuesPerFrame(std::size_t k) const {
    std::size_t v = 1;
    for (long long e : Shape(k))
      if (e >= 0) v *= static_cast<std::size_t>(e);
    return v;
  }
};

// The table's frame datasets, in file order, each with its codec.
const std::vector<FrameColumn>& FrameColumns() {
  static const std::vector<FrameColumn> columns = [] {
    std::vector<FrameColumn> c;
    for (const SchemaEntry& e : GameLogSchema().entries) {
      if (e.kind != SchemaKind::kDataset || e.rank == 0 || e.shape[0].name != "frames") continue;
      const FrameCodec* codec = nullptr;
      for (const FrameCodec& x : kCodecs)
        if (x.path == e.path) codec = &x;
      SOTY_CHECK(codec != nullptr, "game log column without a codec: " + std::string(e.path));
      c.push_back({&e, codec, NumericType(e.type), std::string(e.path), "/" + std::string(e.path),
                   e.path == "time"});
    }
    SOTY_CHECK(c.size() == std::size(kCodecs) && c.front().is_time,
               "every game log codec needs a frame column of the schema, /time first");
    return c;
  }();
  return columns;
}

h5::DatasetOptions Extendible(std::span<const hsize_t> chunk, int deflate) {
  h5::DatasetOptions d;
  d.chunk.assign(chunk.begin(), chunk.end());
  d.max_dims = d.chunk;
  d.max_dims[0] = H5S_UNLIMITED;
  d.deflate = deflate;
  d.shuffle = deflate > 0;
  return d;
}

// Reads frame dataset `c` (of a log with k robots and n frames, n from /time); rows beyond n,
// which a writer killed between flushes can leave, are dropped with a warning.
Bytes ReadFrameRows(const h5::Object& root, const FrameColumn& c, std::int64_t n, std::size_t k) {
  const std::vector<long long> shape = c.Shape(k);
  std::vector<hsize_t> dims;
  Bytes rows;
  auto read = [&]<class V>(V) {
    const std::vector<V> v = root.ReadDataset<V>(c.name, shape, &dims);
    rows.resize(v.size() * sizeof(V));
    if (!v.empty()) std::memcpy(rows.data(), v.data(), rows.size());
  };
  switch (c.entry->type) {
    case SchemaType::kFloat64:
      read(double{});
      break;
    case SchemaType::kInt8:
      read(std::int8_t{});
      break;
    case SchemaType::kUint8:
      read(std::uint8_t{});
      break;
    default:
      SOTY_CHECK(false, "unsupported frame column type");
  }
  if (c.is_time) return rows;
  if (static_cast<std::int64_t>(dims[0]) < n) {
    throw DataError(
        root.file(), c.field,
        "wrong shape: " + std::to_string(dims[0]) + " frames, but /time has " + std::to_string(n));
  }
  if (static_cast<std::int64_t>(dims[0]) > n) {
    LogWarn(root.file() + ": " + c.field + ": " + std::to_string(dims[0] - n) +
            " frame(s) beyond /time ignored (the writer stopped between flushes)");
    rows.resize(static_cast<std::size_t>(n) * c.ValuesPerFrame(k) * c.type.size);
  }
  return rows;
}

// The checks of one frame's values, the same for the writer (a FrameRecord) and every reader
// (CheckGameLog): finite times increasing strictly, finite positions near the field, finite
// headings and wheel speeds, action ids -1 or 1-9.
struct FrameView {
  std::int64_t index;
  double time;
  const double* previous_time;  // nullptr for frame 0
  Vec2 ball;
  std::span<const Pose> robots;
  std::span<const std::int8_t> action;            // empty: none given
  std::span<const std::array<double, 2>> wheels;  // empty: none
};

void CheckFrame(const FieldGeometry& field, const FrameView& f, const std::string& path) {
  auto at = [&] { return FrameText(f.index); };
  if (!std::isfinite(f.time))
    throw DataError(path, "/time", at() + ": time " + std::to_string(f.time) + " s is not finite");
  if (f.previous_time && !(f.time > *f.previous_time))
    throw DataError(path, "/time",
                    at() + ": time " + std::to_string(f.time) +
                        " s does not increase (not after the previous frame's " +
                        std::to_string(*f.previous_time) + " s)");
  if (!std::isfinite(f.ball.x) || !std::isfinite(f.ball.y))
    throw DataError(path, "/ball", at() + ": ball position is not finite");
  CheckOnField(field, f.ball, path, "/ball", at);
  for (std::size_t r = 0; r < f.robots.size(); ++r) {
    const Pose& p = f.robots[r];
    auto who = [&] { return at() + ", robot " + std::to_string(r); };
    if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(p.heading))
      throw DataError(path, "/robots", who() + ": pose is not finite");
    CheckOnField(field, p.position, path, "/robots", who);
  }
  for (std::size_t r = 0; r < f.action.size(); ++r)
    if (!ValidAction(f.action[r]))
      throw DataError(path, "/action",
                      at() + ", robot " + std::to_string(r) + ": action " +
                          std::to_string(f.action[r]) + " is not -1 or 1-9");
  for (std::size_t r = 0; r < f.wheels.size(); ++r)
    if (!std::isfinite(f.wheels[r][0]) || !std::isfinite(f.wheels[r][1]))
      throw DataError(path, "/wheels",
                      at() + ", robot " + std::to_string(r) + ": wheel speeds are not finite");
}

// The checks of one event, `index` in the log's order, against the frames there are.
void CheckEvent(const Event& e, std::size_t index, std::int64_t frames, const Event* previous,
                const std::string& path) {
  const std::string what =
      "event " + std::to_string(index) + " at frame " + std::to_string(e.frame) + ": ";
  if (e.frame < 0 || e.frame >= frames)
    throw DataError(path, "/events", what + "frame must be in [0, " + std::to_string(frames) + ")");
  if (previous && e.frame < previous->frame)
    throw DataError(path, "/events", what + "events must be in frame order");
  const auto kind = static_cast<std::int32_t>(e.kind);
  if (kind < 0 || kind > kMaxEventKind)
    throw DataError(path, "/events", what + "unknown kind " + std::to_string(kind));
  if (e.team < -1 || e.team > 1)
    throw DataError(path, "/events",
                    what + "team " + std::to_string(e.team) + " is not -1, 0 or 1");
}

}  // namespace

bool GameLog::FrameObserved(std::int64_t frame) const {
  if (!BallObserved(frame)) return false;
  for (int k = 0; k < header.num_robots(); ++k)
    if (!RobotObserved(frame, k)) return false;
  return true;
}

bool NearField(const FieldGeometry& field, Vec2 p) {
  return std::abs(p.x) <= field.HalfLength() + field.goal_depth + kMaxOffField &&
         std::abs(p.y) <= field.HalfWidth() + kMaxOffField;
}

int GameLog::RobotIndex(int team, int id) const {
  for (std::size_t k = 0; k < header.robot_team.size(); ++k) {
    if (header.robot_team[k] == team && header.robot_id[k] == id) return static_cast<int>(k);
  }
  return -1;
}

bool GameLogWriterOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(flush_interval) || flush_interval < 0.0 || flush_interval > 1.0) {
    return fail("flush_interval must be in [0, 1] seconds");
  }
  if (chunk_frames < 1 || chunk_frames > (1 << 20)) {
    return fail("chunk_frames must be in [1, 1048576]");
  }
  if (deflate < 0 || deflate > 9) return fail("deflate must be in [0, 9]");
  if (queue_frames < chunk_frames || queue_frames > (1 << 24)) {
    return fail("queue_frames must be in [chunk_frames, 16777216]");
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// GameLogWriter
//
// Two sides. The caller's (Append, AddEvent, Flush under `mu`) checks each frame and puts its
// rows into the open batch; every chunk_frames frames it hands the batch to the writer thread
// (the `ready` queue) and takes an empty one. The writer thread owns the file: it writes each
// batch (one HDF5 write per dataset), flushes on its timer or on Flush(), and never holds `mu`
// during an HDF5 call. So Append waits only for the queue's lock, held for a swap, or when the
// queue is full (GameLogWriterStats). The HDF5 calls are those of one thread writing a chunk
// at a time, so the bytes are those of a writer without a thread.

namespace {

// Rows of consecutive frames, column by column (FrameColumns() order), and the events added
// while they were the open batch.
struct Batch {
  std::vector<Bytes> columns;
  std::int64_t frames = 0;
  std::vector<Event> events;
  void Clear() {
    for (Bytes& c : columns) c.clear();
    frames = 0;
    events.clear();
  }
};

}  // namespace

struct GameLogWriter::Impl {
  // Fixed at Open.
  std::string path;
  GameLogHeader header;
  GameLogWriterOptions options;
  std::size_t k = 0;                        // robots
  std::vector<const FrameColumn*> columns;  // the frame datasets this log has
  std::vector<std::size_t> values_per_frame;

  // The caller's side, under mu.
  mutable std::mutex mu;
  std::condition_variable to_writer;  // a batch is ready, a flush is asked for, stop
  std::condition_variable to_caller;  // room in the queue, a flush done, an error
  Batch open;
  std::deque<Batch> ready;
  std::vector<Batch> spare;
  std::int64_t ready_frames = 0;
  std::int64_t appended = 0;  // frames passed to Append
  std::int64_t events_added = 0;
  double last_time = 0.0;
  Event last_event{};
  std::uint64_t flush_asked = 0, flush_done = 0;
  bool stop = false;
  bool closed = false;
  std::exception_ptr error;  // the writer thread's failure; every later call throws it
  GameLogWriterStats stats;

  // The writer's side: its thread only (the caller's once it has been joined).
  h5::File file;
  std::vector<h5::Object> datasets;  // parallel to columns
  h5::Object events_ds;
  h5::DatatypeHandle event_memory_type;
  std::int64_t written = 0;  // frames in the datasets
  // The frame datasets' chunks go to the file whole, through ChunkEncoder (HDF5's shuffle and
  // deflate done here) and a direct chunk write; `stage` holds the rows of the chunk being
  // filled, frames [chunk_start, chunk_start + staged). A flush writes the partial chunk too
  // (its rows past the extent are zeros, as HDF5 pads an edge chunk), and the chunk is
  // written again when full. When a column's memory and file types differ (not so on a
  // little-endian machine) every column goes through HDF5's own filter pipeline instead.
  bool direct_chunks = true;
  std::unique_ptr<ChunkEncoder> encoder;
  std::vector<Bytes> stage;  // parallel to columns
  std::int64_t chunk_start = 0, staged = 0;
  std::vector<Event> events;  // every event taken from a batch; [0, events_written) in the file
  std::size_t events_written = 0;
  bool unflushed = false;  // data given to HDF5 since the last flush
  bool irregular = false;  // a flush happened: the layout depends on its moment
  std::thread writer;

  void Open(const std::string& p, const GameLogHeader& h, const GameLogWriterOptions& o);
  Batch NewBatch();
  void ThrowIfFailed() const {
    if (error) std::rethrow_exception(error);
  }
  void HandOff(std::unique_lock<std::mutex>& lock);
  void WriteBatch(const Batch& b);
  void WriteStaged();
  void WriteEvents(bool all);
  bool FlushFile();
  void WriterLoop();
  void CloseDatasets();
  static void RewriteCanonical(const std::string& from, const std::string& to,
                               const GameLogWriterOptions& options);
};

Batch GameLogWriter::Impl::NewBatch() {
  if (!spare.empty()) {
    Batch b = std::move(spare.back());
    spare.pop_back();
    return b;
  }
  Batch b;
  b.columns.resize(columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c)
    b.columns[c].reserve(static_cast<std::size_t>(options.chunk_frames) * values_per_frame[c] *
                         columns[c]->type.size);
  return b;
}

void GameLogWriter::Impl::Open(const std::string& p, const GameLogHeader& h,
                               const GameLogWriterOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw UsageError("game log writer options: " + why);
  path = p;
  header = h;
  options = o;
  if (header.uuid.empty()) header.uuid = RandomUuid();
  ValidateHeader(header, path);
  k = header.robot_team.size();
  for (const FrameColumn& c : FrameColumns()) {
    if (!c.InLog(header)) continue;
    columns.push_back(&c);
    values_per_frame.push_back(c.ValuesPerFrame(k));
  }

  file = h5::File::Create(path, {.overwrite = options.overwrite});
  try {
    WriteHeader(file, header);
    const h5::Object& root = file.root();
    for (const FrameColumn* c : columns) {
      // Empty, growing along frames, one chunk = chunk_frames frames.
      std::vector<hsize_t> dims, chunk;
      for (long long e : c->Shape(k)) {
        dims.push_back(e < 0 ? 0 : static_cast<hsize_t>(e));
        chunk.push_back(e < 0 ? static_cast<hsize_t>(options.chunk_frames)
                              : static_cast<hsize_t>(e));
      }
      datasets.push_back(
          root.CreateDataset(c->name, c->type.file, dims, Extendible(chunk, options.deflate)));
      WriteEntryAttributes(datasets.back(), *c->entry);
    }
    const SchemaEntry& ev = *FindEntry(GameLogSchema(), "events");
    h5::DatatypeHandle event_file_type = EventFileType(path);
    const hsize_t ev_dims[] = {0}, ev_chunk[] = {static_cast<hsize_t>(kEventChunk)};
    events_ds = root.CreateDataset("events", event_file_type.get(), ev_dims,
                                   Extendible(ev_chunk, options.deflate));
    events_ds.WriteAttribute("kinds", kEventKindNames);
    WriteEntryAttributes(events_ds, ev);
    event_memory_type = EventMemoryType(path);
    for (const FrameColumn* c : columns)
      direct_chunks = direct_chunks && H5Tequal(c->type.file, c->type.memory) > 0;
    if (direct_chunks) {
      encoder = std::make_unique<ChunkEncoder>(options.deflate);
      stage.resize(columns.size());
      for (std::size_t c = 0; c < columns.size(); ++c)
        stage[c].reserve(static_cast<std::size_t>(options.chunk_frames) * values_per_frame[c] *
                         columns[c]->type.size);
    }
    // From here on, readers may open the file while it grows (SWMR).
    file.StartSwmrWrite();
  } catch (...) {
    datasets.clear();
    events_ds.Close();
    file.CloseQuietly();
    std::error_code ec;
    std::filesystem::remove(path, ec);
    throw;
  }
  open = NewBatch();
  writer = std::thread([this] { WriterLoop(); });
}

// Caller side, under the lock: the open batch goes to the writer (waiting while the queue is
// full), an empty one takes its place.
void GameLogWriter::Impl::HandOff(std::unique_lock<std::mutex>& lock) {
  if (ready_frames + open.frames > options.queue_frames) {
    ++stats.queue_waits;
    const auto start = std::chrono::steady_clock::now();
    to_caller.wait(lock,
                   [&] { return error || ready_frames + open.frames <= options.queue_frames; });
    stats.queue_wait_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ThrowIfFailed();
  }
  ready_frames += open.frames;
  stats.max_queued_frames = std::max(stats.max_queued_frames, ready_frames);
  ready.push_back(std::move(open));
  open = NewBatch();
  to_writer.notify_one();
}

void GameLogWriter::Impl::WriteBatch(const Batch& b) {
  if (b.frames > 0 && direct_chunks) {
    const auto chunk = static_cast<std::int64_t>(options.chunk_frames);
    for (std::int64_t done = 0; done < b.frames;) {
      const std::int64_t take = std::min(chunk - staged, b.frames - done);
      for (std::size_t c = 0; c < columns.size(); ++c) {
        const std::size_t row = values_per_frame[c] * columns[c]->type.size;
        const auto* from = b.columns[c].data() + static_cast<std::size_t>(done) * row;
        stage[c].insert(stage[c].end(), from, from + static_cast<std::size_t>(take) * row);
      }
      staged += take;
      done += take;
      if (staged == chunk) WriteStaged();
    }
  } else if (b.frames > 0) {
    const auto old = static_cast<hsize_t>(written);
    const auto n = static_cast<hsize_t>(b.frames);
    // Every dataset but /time, then /time: the authority on the frame count, written last.
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (!columns[c]->is_time)
        datasets[c].AppendRows(columns[c]->type.memory, b.columns[c].data(), old, n);
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c]->is_time)
        datasets[c].AppendRows(columns[c]->type.memory, b.columns[c].data(), old, n);
    written += b.frames;
    unflushed = true;
  }
  events.insert(events.end(), b.events.begin(), b.events.end());
}

// Writer side: the staged rows as one chunk of each frame dataset (every dataset but /time,
// then /time, the authority on the frame count); a full chunk starts the next one.
void GameLogWriter::Impl::WriteStaged() {
  if (staged == 0 || chunk_start + staged == written) return;  // nothing new since the last
  const auto chunk = static_cast<std::size_t>(options.chunk_frames);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c]->is_time != (pass == 1)) continue;
      const std::size_t row = values_per_frame[c] * columns[c]->type.size;
      Bytes& rows = stage[c];
      const std::size_t used = rows.size();
      rows.resize(chunk * row, 0);  // an edge chunk is stored whole, zeros past the extent
      const ChunkEncoder::Encoded e = encoder->Encode(rows, columns[c]->type.size);
      std::vector<hsize_t> offset(columns[c]->Shape(k).size(), 0);
      offset[0] = static_cast<hsize_t>(chunk_start);
      datasets[c].SetRows(static_cast<hsize_t>(chunk_start + staged));
      datasets[c].WriteChunk(offset, e.filter_mask, e.bytes.data(), e.bytes.size());
      rows.resize(used);
    }
  }
  written = chunk_start + staged;
  unflushed = true;
  if (staged == static_cast<std::int64_t>(chunk)) {
    chunk_start += staged;
    staged = 0;
    for (Bytes& rows : stage) rows.clear();
  }
}

void GameLogWriter::Impl::WriteEvents(bool all) {
  std::size_t end = events_written;
  while (end < events.size() && (all || events[end].frame < written)) ++end;
  if (end == events_written) return;
  std::vector<EventRow> rows;
  rows.reserve(end - events_written);
  for (std::size_t i = events_written; i < end; ++i) {
    rows.push_back({events[i].frame, static_cast<std::int32_t>(events[i].kind), events[i].team});
  }
  events_ds.AppendRows(event_memory_type.get(), rows.data(), events_written, rows.size());
  events_written = end;
  unflushed = true;
}

// Writer side, after every batch there is has been written: the events whose frames are in
// the file, then H5Fflush; nothing if nothing is new.
bool GameLogWriter::Impl::FlushFile() {
  if (direct_chunks) WriteStaged();
  if (!unflushed && events_written == events.size()) return false;
  WriteEvents(false);
  file.Flush();
  unflushed = false;
  irregular = true;
  return true;
}

void GameLogWriter::Impl::WriterLoop() {
  h5::SilenceErrors();
  const bool timed = options.flush_interval > 0.0;
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options.flush_interval));
  auto next_flush = std::chrono::steady_clock::now() + period;
  std::deque<Batch> work;
  std::unique_lock<std::mutex> lock(mu);
  while (true) {
    auto due = [&] { return stop || !ready.empty() || flush_asked != flush_done; };
    if (timed) {
      to_writer.wait_until(lock, next_flush, due);
    } else {
      to_writer.wait(lock, due);
    }
    if (stop) {
      // Close writes what is left; a Flush() still waiting is answered by it.
      flush_done = flush_asked;
      to_caller.notify_all();
      return;
    }
    const std::uint64_t asked = flush_asked;
    const bool timer = timed && std::chrono::steady_clock::now() >= next_flush;
    const bool flush = asked != flush_done || timer;
    std::swap(work, ready);
    ready_frames = 0;
    if (flush && (open.frames > 0 || !open.events.empty())) {
      work.push_back(std::move(open));
      open = NewBatch();
    }
    to_caller.notify_all();  // room in the queue
    lock.unlock();
    std::exception_ptr failed;
    bool flushed = false;
    try {
      for (const Batch& b : work) WriteBatch(b);
      if (flush) flushed = FlushFile();
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    for (Batch& b : work) {
      b.Clear();
      spare.push_back(std::move(b));
    }
    work.clear();
    if (flushed) ++stats.flushes;
    flush_done = asked;
    if (timer) next_flush = std::chrono::steady_clock::now() + period;
    if (failed) {
      error = failed;
      to_caller.notify_all();
      return;
    }
    to_caller.notify_all();
  }
}

void GameLogWriter::Impl::CloseDatasets() {
  // /events before the observed flags: the order of the writer before the table (the partial
  // last chunks reach the file as each dataset closes, so the order sets the bytes).
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c]->entry->since > 1) events_ds.Close();
    datasets[c].Close();
  }
  events_ds.Close();
}

GameLogWriter::GameLogWriter(const std::string& path, const GameLogHeader& header, bool overwrite)
    : GameLogWriter(path, header, GameLogWriterOptions{.overwrite = overwrite}) {}

GameLogWriter::GameLogWriter(const std::string& path, const GameLogHeader& header,
                             const GameLogWriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->Open(path, header, options);
}

GameLogWriter::~GameLogWriter() {
  try {
    Close();
  } catch (const std::exception& e) {
    LogWarn(std::string("game log not closed cleanly: ") + e.what());
  }
}

void GameLogWriter::Append(const FrameRecord& frame) {
  Impl& m = *impl_;
  std::unique_lock<std::mutex> lock(m.mu);
  SOTY_CHECK(!m.closed, "Append after Close");
  SOTY_CHECK(frame.robots.size() == m.k && frame.action.size() == m.k,
             "a frame needs " + std::to_string(m.k) + " robots and actions");
  SOTY_CHECK(!m.header.has_wheels || frame.wheels.size() == m.k,
             "a log with /wheels needs " + std::to_string(m.k) + " wheel pairs a frame");
  SOTY_CHECK(frame.robots_observed.empty() || frame.robots_observed.size() == m.k,
             "a frame's robots_observed needs 0 or " + std::to_string(m.k) + " flags");
  m.ThrowIfFailed();
  const std::int64_t i = m.appended;
  CheckFrame(m.header.field,
             {i, frame.time, i > 0 ? &m.last_time : nullptr, frame.ball, frame.robots, frame.action,
              m.header.has_wheels ? std::span<const std::array<double, 2>>(frame.wheels)
                                  : std::span<const std::array<double, 2>>()},
             m.path);
  for (std::size_t c = 0; c < m.columns.size(); ++c)
    m.columns[c]->codec->put(frame, m.k, m.open.columns[c]);
  ++m.open.frames;
  m.last_time = frame.time;
  ++m.appended;
  if (m.appended % m.options.chunk_frames == 0) m.HandOff(lock);
}

void GameLogWriter::AddEvent(const Event& event) {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mu);
  SOTY_CHECK(!m.closed, "AddEvent after Close");
  m.ThrowIfFailed();
  // Inside the frames appended so far or the one about to be.
  CheckEvent(event, static_cast<std::size_t>(m.events_added), m.appended + 1,
             m.events_added > 0 ? &m.last_event : nullptr, m.path);
  m.open.events.push_back(event);
  m.last_event = event;
  ++m.events_added;
}

void GameLogWriter::Flush() {
  Impl& m = *impl_;
  std::unique_lock<std::mutex> lock(m.mu);
  SOTY_CHECK(!m.closed, "Flush after Close");
  m.ThrowIfFailed();
  const std::uint64_t ticket = ++m.flush_asked;
  m.to_writer.notify_one();
  m.to_caller.wait(lock, [&] { return m.error || m.flush_done >= ticket; });
  m.ThrowIfFailed();
}

GameLogWriterStats GameLogWriter::stats() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->stats;
}

namespace {
GameLog ReadGameLogFrom(const h5::File& f, std::vector<Bytes>* rows);
}  // namespace

// Rewrites the finished log `from` into `to` in the layout of a writer that never flushed
// before Close: the rows as read, handed to a new writer a chunk at a time as Append does,
// then the events.
void GameLogWriter::Impl::RewriteCanonical(const std::string& from, const std::string& to,
                                           const GameLogWriterOptions& options) {
  std::vector<Bytes> rows;
  const GameLog log = ReadGameLogFrom(h5::File::OpenRead(from, /*swmr=*/true, "game log"), &rows);
  GameLogWriterOptions o = options;
  o.overwrite = true;
  o.flush_interval = 0.0;
  o.canonical_on_close = false;
  GameLogWriter w(to, log.header, o);
  Impl& n = *w.impl_;
  const std::int64_t frames = log.num_frames();
  for (std::int64_t start = 0; start < frames; start += o.chunk_frames) {
    const std::int64_t count = std::min<std::int64_t>(o.chunk_frames, frames - start);
    std::unique_lock<std::mutex> lock(n.mu);
    for (std::size_t c = 0; c < n.columns.size(); ++c) {
      const Bytes& src = rows[static_cast<std::size_t>(n.columns[c] - FrameColumns().data())];
      const std::size_t row = n.values_per_frame[c] * n.columns[c]->type.size;
      const auto from_byte = static_cast<std::ptrdiff_t>(static_cast<std::size_t>(start) * row);
      const auto to_byte =
          static_cast<std::ptrdiff_t>(static_cast<std::size_t>(start + count) * row);
      n.open.columns[c].insert(n.open.columns[c].end(), src.begin() + from_byte,
                               src.begin() + to_byte);
    }
    n.open.frames += count;
    n.appended += count;
    n.last_time = log.time[static_cast<std::size_t>(start + count - 1)];
    if (n.appended % o.chunk_frames == 0) n.HandOff(lock);
  }
  for (const Event& e : log.events) w.AddEvent(e);
  w.Close();
}

void GameLogWriter::Close() {
  Impl& m = *impl_;
  {
    std::unique_lock<std::mutex> lock(m.mu);
    if (m.closed) return;
    m.closed = true;
    m.stop = true;
    m.to_writer.notify_all();
  }
  if (m.writer.joinable()) m.writer.join();
  // The writer thread has stopped: this thread owns the file now.
  try {
    m.ThrowIfFailed();
    for (const Batch& b : m.ready) m.WriteBatch(b);
    m.WriteBatch(m.open);
    if (m.direct_chunks) m.WriteStaged();
    m.ready.clear();
    if (!m.events.empty() && m.events.back().frame >= m.written) {
      throw DataError(m.path, "/events",
                      "event at frame " + std::to_string(m.events.back().frame) +
                          " lies beyond the last frame " + std::to_string(m.written - 1));
    }
    m.WriteEvents(true);
    m.CloseDatasets();
    m.file.Close();
  } catch (...) {
    m.CloseDatasets();
    m.file.CloseQuietly();
    throw;
  }
  if (m.irregular && m.options.canonical_on_close) {
    // Flushes happened at moments set by the wall clock, and HDF5's layout depends on them.
    // Rewrite the finished log without them, so that its bytes depend only on its content.
    WriteFileAtomically(
        m.path, [&](const std::string& tmp) { Impl::RewriteCanonical(m.path, tmp, m.options); });
  }
}

std::int64_t GameLogWriter::frames_written() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->appended;
}

const std::string& GameLogWriter::uuid() const {
  return impl_->header.uuid;
}
const std::string& GameLogWriter::path() const {
  return impl_->path;
}

// ---------------------------------------------------------------------------------------------
// Readers

GameLogHeader ReadGameLogHeader(const std::string& path) {
  const h5::File f = h5::File::OpenRead(path, /*swmr=*/true, "game log");
  return ReadHeader(f);
}

namespace {

// Reads and checks a whole log; the frame datasets' rows as read go to *rows (one per
// FrameColumns() entry, empty for those the log has not) if given.
GameLog ReadGameLogFrom(const h5::File& f, std::vector<Bytes>* rows) {
  const std::string& path = f.path();
  const h5::Object& root = f.root();
  GameLog log;
  log.header = ReadHeader(f);
  const int version = root.ReadAttribute<std::int32_t>("version");
  const std::size_t k = log.header.robot_team.size();

  // /time first: it gives the frame count. A column newer than the file's version is absent
  // (version 1: no observed flags, so every object observed; the GameLog vectors stay empty).
  std::vector<Bytes> read(FrameColumns().size());
  std::int64_t n = 0;
  for (std::size_t c = 0; c < FrameColumns().size(); ++c) {
    const FrameColumn& col = FrameColumns()[c];
    if (col.entry->since > version || !col.InLog(log.header)) continue;
    read[c] = ReadFrameRows(root, col, n, k);
    col.codec->take(read[c], log);
    if (col.is_time) n = log.num_frames();
  }
  if (rows) *rows = std::move(read);

  // /events: a compound of frame, kind and team, matched by member name.
  const h5::Object ev = root.Open("events");
  {
    h5::DatatypeHandle t(h5::Check(H5Dget_type(ev.id()), path, "/events", "cannot read the type"));
    bool ok = H5Tget_class(t.get()) == H5T_COMPOUND;
    for (const char* member : {"frame", "kind", "team"}) {
      if (!ok) break;
      const int idx = H5Tget_member_index(t.get(), member);
      if (idx < 0) {
        h5::TakeErrorMessage();
        ok = false;
        break;
      }
      ok = H5Tget_member_class(t.get(), static_cast<unsigned>(idx)) == H5T_INTEGER;
    }
    if (!ok) {
      throw DataError(path, "/events",
                      "wrong type: expected a compound of integers frame, kind and team");
    }
  }
  const std::vector<hsize_t> ev_dims = ev.CheckShape({-1});
  std::vector<EventRow> event_rows(static_cast<std::size_t>(ev_dims[0]));
  if (!event_rows.empty()) {
    const h5::DatatypeHandle mem = EventMemoryType(path);
    ev.ReadAll(mem.get(), event_rows.data());
  }
  log.events.reserve(event_rows.size());
  for (const EventRow& r : event_rows) {
    log.events.push_back({r.frame, static_cast<EventKind>(r.kind), r.team});
  }
  CheckGameLog(log, path);
  log.cut = std::none_of(log.events.begin(), log.events.end(),
                         [](const Event& e) { return e.kind == EventKind::kEnd; });
  if (log.cut) {
    LogWarn(path +
            ": the recording was cut (no end event: its writer stopped before closing "
            "it); using its " +
            std::to_string(n) + " frames");
  }
  return log;
}

}  // namespace

GameLog ReadGameLog(const std::string& path) {
  return ReadGameLogFrom(h5::File::OpenRead(path, /*swmr=*/true, "game log"), nullptr);
}

GameLog ReadGameLogImage(std::span<const std::uint8_t> image, const std::string& name) {
  return ReadGameLogFrom(h5::File::OpenImage(image, name), nullptr);
}

void RequireFrames(const GameLog& log, const std::string& path) {
  if (log.num_frames() == 0) {
    throw DataError(path, "/time",
                    std::string("the log has no frames") +
                        (log.cut ? " (its recording was cut before the first flush)" : ""));
  }
}

GameLog RepairGameLog(const std::string& path) {
  GameLog before = ReadGameLog(path);
  h5::File::ClearWriterMarks(path);
  GameLog after = ReadGameLog(path);
  if (after.num_frames() != before.num_frames() || after.events != before.events) {
    throw DataError(path, "",
                    "reads differently after the repair (" + std::to_string(before.num_frames()) +
                        " frames before, " + std::to_string(after.num_frames()) + " after)");
  }
  return after;
}

void CheckGameLog(const GameLog& log, const std::string& path) {
  ValidateHeader(log.header, path);
  const std::size_t n = log.time.size();
  const std::size_t k = log.header.robot_team.size();
  // Every frame dataset's length, from the table: one element a frame, or one a frame and
  // robot; none where the log has not the dataset; an empty vector where that means a default.
  for (const FrameColumn& c : FrameColumns()) {
    if (c.is_time) continue;
    const std::size_t held = c.codec->held(log);
    const bool in_log = c.InLog(log.header);
    const std::size_t want = in_log ? (c.codec->per_robot ? n * k : n) : 0;
    if (held == want || (held == 0 && c.codec->may_be_empty)) continue;
    throw DataError(path, c.field,
                    "has " + std::to_string(held) + " entries, expected " +
                        (!in_log              ? std::string("none (") + c.codec->absent_why + ")"
                         : c.codec->per_robot ? "frames x robots = " + std::to_string(want)
                                              : "one a frame = " + std::to_string(want)));
  }
  for (const auto* flags : {&log.ball_observed, &log.robots_observed}) {
    for (std::size_t i = 0; i < flags->size(); ++i) {
      if ((*flags)[i] > 1) {
        throw DataError(path, flags == &log.ball_observed ? "/ball_observed" : "/robots_observed",
                        "element " + std::to_string(i) + " is " + std::to_string((*flags)[i]) +
                            ", expected 0 or 1");
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    CheckFrame(
        log.header.field,
        {static_cast<std::int64_t>(i), log.time[i], i > 0 ? &log.time[i - 1] : nullptr, log.ball[i],
         std::span<const Pose>(log.robots).subspan(i * k, k),
         log.action.empty() ? std::span<const std::int8_t>()
                            : std::span<const std::int8_t>(log.action).subspan(i * k, k),
         log.wheels.empty() ? std::span<const std::array<double, 2>>()
                            : std::span<const std::array<double, 2>>(log.wheels).subspan(i * k, k)},
        path);
  }
  for (std::size_t i = 0; i < log.events.size(); ++i) {
    CheckEvent(log.events[i], i, static_cast<std::int64_t>(n), i > 0 ? &log.events[i - 1] : nullptr,
               path);
  }
}

}  // namespace soty::io
