#include "soty/io/schema.hpp"

#include <array>

#include "soty/io/dataset.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"
#include "soty/io/model_file.hpp"

namespace soty::io {
namespace {

using K = SchemaKind;
using T = SchemaType;

constexpr SchemaDim kFrames{"frames"};
constexpr SchemaDim kRobots{"robots"};
constexpr SchemaDim N(std::int64_t extent) {
  return {"", extent};
}

constexpr SchemaEntry Attr(std::string_view path, T type, std::string_view unit, int since,
                           std::string_view meaning, bool optional = false) {
  return {path, K::kAttribute, type, 0, {}, unit, since, optional, meaning};
}
constexpr SchemaEntry ListAttr(std::string_view path, T type, SchemaDim dim, int since,
                               std::string_view meaning) {
  return {path, K::kAttribute, type, 1, {dim}, "", since, false, meaning};
}

// Every entry of a game log, in the order the writer creates them. The frame datasets (those
// with "frames" first) are written, read, checked and rewritten by gamelog.cpp from this table.
constexpr SchemaEntry kGameLog[] = {
    Attr("format", T::kString, "", 1, "`soty.gamelog`"),
    Attr("version", T::kInt32, "", 1, "`2` (version 1 logs still read: every object observed)"),
    Attr("uuid", T::kString, "", 1, "the log's UUID; labels and datasets refer to it"),
    Attr("field_name", T::kString, "", 1,
         "field preset, `mirosot96` or `vss3v3` (or a custom name)"),
    Attr("field_length", T::kFloat64, "m", 1, "playing area along x, goal line to goal line"),
    Attr("field_width", T::kFloat64, "m", 1, "playing area along y"),
    Attr("field_goal_width", T::kFloat64, "m", 1, "goal mouth along y"),
    Attr("field_goal_depth", T::kFloat64, "m", 1, "goal depth behind the goal line"),
    Attr("field_corner", T::kFloat64, "m", 1, "leg of each 45-degree corner block"),
    Attr("field_wall_thickness", T::kFloat64, "m", 1, "wall thickness"),
    Attr("field_centre_circle_radius", T::kFloat64, "m", 1, "centre circle radius"),
    Attr("field_goal_area_depth", T::kFloat64, "m", 2,
         "the goal area in front of each goal, depth from the goal line; absent in a log "
         "written before the areas: the preset's (`FieldGeometry::AreasOfPreset`)",
         true),
    Attr("field_goal_area_width", T::kFloat64, "m", 2, "the goal area's width, likewise", true),
    Attr("field_penalty_area_depth", T::kFloat64, "m", 2, "the penalty area's depth, likewise",
         true),
    Attr("field_penalty_area_width", T::kFloat64, "m", 2, "the penalty area's width, likewise",
         true),
    Attr("field_penalty_mark", T::kFloat64, "m", 2,
         "the penalty kick's spot, from the goal line, likewise", true),
    Attr("frame_period", T::kFloat64, "s", 1, "nominal time between frames, > 0"),
    Attr("source", T::kString, "", 1, "`sim`, `video` or `udp`"),
    Attr("seed", T::kUint64, "", 1, "simulator seed, 0 where it does not apply"),
    ListAttr("team_names", T::kString, N(2), 1, "name of team 0 and team 1"),
    ListAttr("team_sides", T::kInt32, N(2), 1,
             "goal each team defends: -1 = the goal at -x, +1 = at +x; they differ"),
    Attr("created_at", T::kString, "", 1,
         "ISO 8601 UTC, or empty (seeded logs leave it empty so their bytes repeat)"),
    Attr("notes", T::kString, "", 1, "free text: opponent style, simulator settings, ..."),
    {"robot_team",
     K::kDataset,
     T::kInt32,
     1,
     {kRobots},
     "",
     1,
     false,
     "team (0 or 1) of each robot",
     "",
     "team index (0, 1) of each robot"},
    {"robot_id",
     K::kDataset,
     T::kInt32,
     1,
     {kRobots},
     "",
     1,
     false,
     "id of each robot within its team, >= 0; (team, id) pairs unique",
     "",
     "id of each robot within its team"},
    {"time",
     K::kDataset,
     T::kFloat64,
     1,
     {kFrames},
     "s",
     1,
     false,
     "time of each frame since the log's start, strictly increasing; the frame count",
     "",
     "time of each frame since the start of the log"},
    {"ball",
     K::kDataset,
     T::kFloat64,
     2,
     {kFrames, N(2)},
     "m",
     1,
     false,
     "ball x, y (field frame: origin at the centre, x along the length)",
     "x, y"},
    {"robots",
     K::kDataset,
     T::kFloat64,
     3,
     {kFrames, kRobots, N(3)},
     "m, m, rad",
     1,
     false,
     "x, y, heading of robot k; heading 0 along +x",
     "x, y, heading"},
    {"action",
     K::kDataset,
     T::kInt8,
     2,
     {kFrames, kRobots},
     "",
     1,
     false,
     "the ASM action each robot selected: -1 unknown, 1 shoot, 2 intercept_ball, "
     "3 position_to_shoot, 4 sweep_ball, 5 stop, 6 block, and the defence moves an "
     "intervention class may run: 7 guard, 8 keeper_out, 9 clear_wing (the `description` "
     "attribute lists 1-6, as every log before them did)",
     "",
     "-1 unknown, 1 shoot, 2 intercept_ball, 3 position_to_shoot, 4 sweep_ball, 5 stop, 6 block"},
    {"wheels",
     K::kDataset,
     T::kFloat64,
     3,
     {kFrames, kRobots, N(2)},
     "rad/s",
     1,
     true,
     "left, right wheel speeds each robot was commanded (the ones its team last sent; "
     "latched); written by `soty-play serve --record` ([serve.md](serve.md#series-and-logs)), "
     "whose clients send wheel speeds, not actions. Absent from other logs; "
     "`GameLogHeader::has_wheels` says whether a log has it",
     "left, right",
     "each robot's commanded wheel speeds (latched, as sent by its team's client)"},
    {"ball_observed",
     K::kDataset,
     T::kUint8,
     1,
     {kFrames},
     "",
     2,
     false,
     "1 = the ball was observed in the frame, 0 = not (its `/ball` row is then a placeholder)",
     "",
     "1 = the ball was observed in the frame, 0 = not (its /ball row is then a placeholder)"},
    {"robots_observed",
     K::kDataset,
     T::kUint8,
     2,
     {kFrames, kRobots},
     "",
     2,
     false,
     "1 = robot k was observed in the frame, 0 = not (its `/robots` row is then a placeholder)",
     "",
     "1 = robot k was observed in the frame, 0 = not (its /robots row is then a placeholder)"},
    {"events",
     K::kDataset,
     T::kEvents,
     1,
     {{"events"}},
     "",
     1,
     false,
     "`frame` int64, `kind` int32, `team` int32 (below)",
     "",
     "frame index, kind, team (the scorer of a goal, the kicker of a kickoff, -1 where no team "
     "applies)"},
};

constexpr SchemaEntry kLabels[] = {
    Attr("format", T::kString, "", 1, "`soty.labels`"),
    Attr("version", T::kInt32, "", 1, "`1`"),
    Attr("uuid", T::kString, "", 1, "this file's UUID"),
    Attr("log_uuid", T::kString, "", 1, "UUID of the game log these labels belong to"),
    Attr("log_num_frames", T::kInt64, "", 1, "frames in that log"),
    {"classes",
     K::kAttribute,
     T::kString,
     1,
     {{"classes"}},
     "",
     1,
     true,
     "the class set, in value order (value i + 1 is the i-th name): known names only "
     "(`sweep_ball`, `block`, `guard`, `keeper_out`, `clear_wing`); written only when the set "
     "is not the paper's, so absent = `sweep_ball`, `block`"},
    {"start_frame",
     K::kDataset,
     T::kInt64,
     1,
     {{"intervals"}},
     "",
     1,
     false,
     "first frame of each interval, inclusive",
     "",
     "first frame of each interval, inclusive"},
    {"end_frame",
     K::kDataset,
     T::kInt64,
     1,
     {{"intervals"}},
     "",
     1,
     false,
     "last frame, inclusive",
     "",
     "last frame of each interval, inclusive"},
    {"class",
     K::kDataset,
     T::kInt8,
     1,
     {{"intervals"}},
     "",
     1,
     false,
     "0 none (an explicit \"no intervention\"), 1 sweep_ball, 2 block (value i + 1 the i-th "
     "name of `classes` when the file has it; the description then lists that set)",
     "",
     "0 none, 1 sweep_ball, 2 block"},
    {"annotator",
     K::kDataset,
     T::kString,
     1,
     {{"intervals"}},
     "",
     1,
     false,
     "who made it: a person's name, or `teacher`"},
    {"edited_at",
     K::kDataset,
     T::kFloat64,
     1,
     {{"intervals"}},
     "s",
     1,
     false,
     "time of the last edit, seconds since the Unix epoch (UTC)",
     "",
     "time of the last edit, seconds since the Unix epoch (UTC)"},
};

constexpr SchemaEntry kDataset[] = {
    Attr("format", T::kString, "", 1, "`soty.dataset`"),
    Attr("version", T::kInt32, "", 1, "`1`"),
    Attr("uuid", T::kString, "", 1, "derived from the content when not given"),
    Attr("notes", T::kString, "", 1, "how it was made (command, none ratio, seed)"),
    {"classes",
     K::kAttribute,
     T::kString,
     1,
     {{"classes"}},
     "",
     1,
     true,
     "the class set of `/y`, as in a labels file (absent = `sweep_ball`, `block`)"},
    {"X",
     K::kDataset,
     T::kFloat64,
     2,
     {{"rows"}, N(10)},
     "rad, rad, m, m, m, m, m, m, m/s, m/s",
     1,
     false,
     "the ten situation variables, raw SI units (the `units` attribute lists them)"},
    ListAttr("X@feature_names", T::kString, N(10), 1,
             "column names: theta_BR, theta_BO, D_BR, D_BO, D_BRG, D_IRG, D_BOG, D_IOG, V_B, "
             "V_O"),
    {"y",
     K::kDataset,
     T::kInt8,
     1,
     {{"rows"}},
     "",
     1,
     false,
     "class: 0 none, 1 sweep_ball, 2 block (or, with `classes`, value i + 1 its i-th name)",
     "",
     "0 none, 1 sweep_ball, 2 block"},
    {"sources",
     K::kDataset,
     T::kString,
     1,
     {{"sources"}},
     "",
     1,
     false,
     "UUIDs of the game logs the rows came from",
     "",
     "UUIDs of the game logs the rows came from"},
    {"source",
     K::kDataset,
     T::kInt32,
     1,
     {{"rows"}},
     "",
     1,
     false,
     "index into `/sources` of each row's log",
     "",
     "index into /sources of each row's log"},
    {"frame",
     K::kDataset,
     T::kInt64,
     1,
     {{"rows"}},
     "",
     1,
     false,
     "frame of each row in its log, >= 0",
     "",
     "frame of each row in its log"},
};

constexpr SchemaDim kInputs{"inputs"};
constexpr SchemaEntry kModel[] = {
    Attr("format", T::kString, "", 1, "`soty.model`"),
    Attr("version", T::kInt32, "", 1, "`1`"),
    Attr("uuid", T::kString, "", 1, "derived from the content when not given"),
    Attr("slope", T::kFloat64, "", 1, "a in phi(v) = 1 / (1 + exp(-a v)), > 0, on every layer"),
    Attr("threshold", T::kFloat64, "", 1,
         "intervene when the largest output reaches it; in (0, 1)"),
    Attr("activation", T::kString, "", 1, "the formula above, for people reading the file"),
    ListAttr("feature_names", T::kString, kInputs, 1, "input names, in order"),
    ListAttr("output_names", T::kString, {"outputs"}, 1,
             "output names: the model's class set, one known class name per output "
             "(`sweep_ball`, `block` for the paper's; `guard`, `keeper_out`, `clear_wing`)"),
    {"layer_sizes",
     K::kDataset,
     T::kInt32,
     1,
     {{"layers+1"}},
     "",
     1,
     false,
     "neurons per layer, inputs first (default 10, 12, 6, k: k = 2 for the paper's classes); "
     "layers = weight layers",
     "",
     "neurons per layer, inputs first"},
    {"layers/{l}/weights",
     K::kDataset,
     T::kFloat64,
     2,
     {{"layer_sizes[l+1]"}, {"layer_sizes[l]"}},
     "",
     1,
     false,
     "weight layer l = 0 .. layers-1, out x in: v = W x + b",
     "",
     "shape [out, in]: v = weights * x + bias"},
    {"layers/{l}/bias", K::kDataset, T::kFloat64, 1, {{"layer_sizes[l+1]"}}, "", 1, false, "b"},
    Attr("normalizer@description", T::kString, "", 1, "x_norm = (x_raw - mean) / scale, per input"),
    {"normalizer/mean",
     K::kDataset,
     T::kFloat64,
     1,
     {kInputs},
     "",
     1,
     false,
     "in the units of the raw input"},
    {"normalizer/scale",
     K::kDataset,
     T::kFloat64,
     1,
     {kInputs},
     "",
     1,
     false,
     "> 0; in the units of the raw input"},
    Attr("training@dataset_uuid", T::kString, "", 1, "the dataset trained on"),
    Attr("training@epochs", T::kInt32, "", 1, "epochs run, >= 0"),
    Attr("training@final_loss", T::kFloat64, "", 1, "training loss at the end"),
    Attr("training@val_accuracy", T::kFloat64, "", 1, "validation accuracy, in [0, 1]"),
    Attr("training@seed", T::kUint64, "", 1, "training seed"),
    Attr("training@loss", T::kString, "", 1, "`mse` or `cross_entropy`"),
    Attr("training@learning_rate", T::kFloat64, "", 1, "SGD learning rate"),
    Attr("training@momentum", T::kFloat64, "", 1, "SGD momentum"),
    Attr("training@batch_size", T::kInt32, "", 1, "1 = online SGD, >= 1"),
    Attr("training@soty_version", T::kString, "", 1, "soty version that trained it"),
};

const SchemaTable kGameLogTable{"GAME_LOG", kGameLogFormat, kGameLogVersion, kGameLog};
const SchemaTable kLabelsTable{"LABELS", kLabelsFormat, kLabelsVersion, kLabels};
const SchemaTable kDatasetTable{"DATASET", kDatasetFormat, kDatasetVersion, kDataset};
const SchemaTable kModelTable{"MODEL", kModelFormat, kModelVersion, kModel};
const std::array<const SchemaTable*, 4> kTables = {&kGameLogTable, &kLabelsTable, &kDatasetTable,
                                                   &kModelTable};

std::string PyString(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string PyShape(const SchemaEntry& e) {
  std::string s = "(";
  for (int d = 0; d < e.rank; ++d) {
    if (d > 0) s += ", ";
    const SchemaDim& dim = e.shape[d];
    s += dim.name.empty() ? std::to_string(dim.extent) : PyString(dim.name);
  }
  return s + (e.rank == 1 ? ",)" : ")");
}

std::string DocShape(const SchemaEntry& e) {
  if (e.rank == 0) return "";
  std::string s = "[";
  for (int d = 0; d < e.rank; ++d) {
    if (d > 0) s += ", ";
    const SchemaDim& dim = e.shape[d];
    s += dim.name.empty() ? std::to_string(dim.extent) : std::string(dim.name);
  }
  return s + "]";
}

}  // namespace

const SchemaTable& GameLogSchema() {
  return kGameLogTable;
}
const SchemaTable& LabelsSchema() {
  return kLabelsTable;
}
const SchemaTable& DatasetSchema() {
  return kDatasetTable;
}
const SchemaTable& ModelSchema() {
  return kModelTable;
}
std::span<const SchemaTable* const> Schemas() {
  return kTables;
}

std::string_view SchemaTypeName(SchemaType type) {
  switch (type) {
    case T::kFloat64:
      return "float64";
    case T::kInt8:
      return "int8";
    case T::kUint8:
      return "uint8";
    case T::kInt32:
      return "int32";
    case T::kInt64:
      return "int64";
    case T::kUint64:
      return "uint64";
    case T::kString:
      return "str";
    case T::kEvents:
      return "compound";
  }
  return "?";
}

const SchemaEntry* FindEntry(const SchemaTable& table, std::string_view path) {
  for (const SchemaEntry& e : table.entries)
    if (e.path == path) return &e;
  return nullptr;
}

std::string SchemaPythonModule(std::string_view command) {
  std::string s;
  s += "# Generated from the C++ schema tables (lib/src/io/schema.cpp) by ";
  s += command;
  s += "; do not edit.\n";
  s += "\"\"\"The entries of soty's HDF5 files (docs/formats.md), one list per format.\n\n";
  s += "path: inside the file, no leading '/'; \"NAME\" is an attribute of the root, \"OBJ@NAME\" "
       "one of\nthe dataset or group OBJ, \"{l}\" stands for each weight layer 0, 1, ...\n";
  s += "shape: ints and dimension names; () for a scalar. since: the first format version with "
       "it.\noptional: may be absent from a file of a version that has it. A \"compound\" lists "
       "its fields.\n\"\"\"\n\n";
  s += "VERSIONS = {";
  for (std::size_t i = 0; i < kTables.size(); ++i) {
    if (i > 0) s += ", ";
    s += PyString(kTables[i]->format) + ": " + std::to_string(kTables[i]->version);
  }
  s += "}\n";
  for (const SchemaTable* t : kTables) {
    s += "\n";
    s += std::string(t->name) + " = [  # one dict per HDF5 dataset or attribute, in file order\n";
    for (const SchemaEntry& e : t->entries) {
      s += "    {\"path\": " + PyString(e.path) +
           ", \"kind\": " + PyString(e.kind == K::kDataset ? "dataset" : "attribute") +
           ", \"dtype\": " + PyString(SchemaTypeName(e.type)) + ", \"shape\": " + PyShape(e) +
           ", \"unit\": " + PyString(e.unit) + ", \"since\": " + std::to_string(e.since) +
           ", \"optional\": " + (e.optional ? "True" : "False");
      if (e.type == T::kEvents) {
        s += ", \"fields\": ((\"frame\", \"int64\"), (\"kind\", \"int32\"), (\"team\", "
             "\"int32\"))";
      }
      s += "},\n";
    }
    s += "]\n";
  }
  return s;
}

std::string SchemaMarkdownTable(const SchemaTable& table) {
  std::string s = "| Name | Kind | Type | Shape | Unit | Since | Meaning |\n";
  s += "|---|---|---|---|---|---|---|\n";
  for (const SchemaEntry& e : table.entries) {
    const bool dataset = e.kind == K::kDataset;
    std::string name = "`" + std::string(dataset ? "/" : "") + std::string(e.path) + "`";
    if (e.optional) name += " (optional)";
    std::string type(SchemaTypeName(e.type));
    if (e.type == T::kString) type = "string";
    s += "| " + name + " | " + (dataset ? "dataset" : "attribute") + " | " + type + " | " +
         DocShape(e) + " | " + std::string(e.unit) + " | " + std::to_string(e.since) + " | " +
         std::string(e.meaning) + " |\n";
  }
  return s;
}

}  // namespace soty::io
