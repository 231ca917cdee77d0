// The schema tables (soty/io/schema.hpp) against what they generate and what the writers write:
// python/soty/_schema.py and the entry tables of docs/formats.md must be what the tables give
// (SOTY_UPDATE_SCHEMA=1 rewrites both), and every file a writer writes must hold exactly the
// entries of its table, with their types and shapes.
#include "soty/io/schema.hpp"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdlib>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "io_test_util.hpp"

namespace soty::io {
namespace {

using soty::test::ReadFile;
using soty::test::TempDir;
using soty::test::WriteFile;

constexpr const char* kUpdate = "SOTY_UPDATE_SCHEMA=1 ctest --test-dir build -R '^schema_test$'";
const std::string kPython = std::string(SOTY_SOURCE_DIR) + "/python/soty/_schema.py";
const std::string kDocs = std::string(SOTY_SOURCE_DIR) + "/docs/formats.md";

bool Updating() {
  return std::getenv("SOTY_UPDATE_SCHEMA") != nullptr;
}

std::string PythonModule() {
  return SchemaPythonModule("tests/io/schema_test.cpp (" + std::string(kUpdate) + ")");
}

std::string BeginMarker(const SchemaTable& t) {
  return "<!-- schema " + std::string(t.name) + ": generated from lib/src/io/schema.cpp by " +
         kUpdate + "; do not edit -->\n";
}
std::string EndMarker(const SchemaTable& t) {
  return "<!-- end schema " + std::string(t.name) + " -->\n";
}

TEST(Schema, PythonModuleIsWhatTheTablesGive) {
  const std::string want = PythonModule();
  if (Updating()) WriteFile(kPython, want);
  EXPECT_TRUE(std::filesystem::exists(kPython)) << kPython << " is missing; make it: " << kUpdate;
  EXPECT_TRUE(std::filesystem::exists(kPython) && ReadFile(kPython) == want)
      << "python/soty/_schema.py differs from the C++ schema tables (lib/src/io/schema.cpp); "
         "regenerate it: "
      << kUpdate;
}

TEST(Schema, DocsTablesAreWhatTheTablesGive) {
  std::string docs = ReadFile(kDocs);
  for (const SchemaTable* t : Schemas()) {
    const std::string begin = BeginMarker(*t), end = EndMarker(*t);
    const std::size_t a = docs.find(begin);
    const std::size_t b = docs.find(end);
    ASSERT_NE(a, std::string::npos) << "docs/formats.md has no line " << begin;
    ASSERT_NE(b, std::string::npos) << "docs/formats.md has no line " << end;
    ASSERT_LT(a, b);
    const std::size_t from = a + begin.size();
    const std::string want = SchemaMarkdownTable(*t);
    if (Updating()) {
      docs.replace(from, b - from, want);
      continue;
    }
    EXPECT_EQ(docs.substr(from, b - from), want)
        << "the " << t->name << " table of docs/formats.md differs from lib/src/io/schema.cpp; "
        << "regenerate it: " << kUpdate;
  }
  if (Updating()) WriteFile(kDocs, docs);
}

TEST(Schema, TablesAreWellFormed) {
  for (const SchemaTable* t : Schemas()) {
    std::set<std::string> paths;
    ASSERT_GE(t->entries.size(), 3u);
    EXPECT_EQ(t->entries[0].path, "format");
    EXPECT_EQ(t->entries[1].path, "version");
    for (const SchemaEntry& e : t->entries) {
      EXPECT_TRUE(paths.insert(std::string(e.path)).second) << t->name << ": " << e.path;
      EXPECT_GE(e.since, 1) << e.path;
      EXPECT_LE(e.since, t->version) << e.path;
      EXPECT_FALSE(e.meaning.empty()) << e.path;
      EXPECT_GE(e.rank, 0);
      EXPECT_LE(e.rank, 3);
      if (e.kind == SchemaKind::kAttribute) {
        EXPECT_TRUE(e.columns.empty() && e.description.empty()) << e.path;
      }
    }
  }
}

// --- the tables against files the writers wrote ----------------------------------------------

struct Found {
  SchemaKind kind;
  std::string dtype;
  std::vector<hsize_t> dims;
};

std::string TypeName(hid_t type) {
  const std::size_t size = H5Tget_size(type);
  switch (H5Tget_class(type)) {
    case H5T_INTEGER:
      return std::string(H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") +
             std::to_string(8 * size);
    case H5T_FLOAT:
      return "float" + std::to_string(8 * size);
    case H5T_STRING:
      return "str";
    case H5T_COMPOUND:
      return "compound";
    default:
      return "other";
  }
}

std::vector<hsize_t> Dims(hid_t space) {
  std::vector<hsize_t> d(static_cast<std::size_t>(std::max(H5Sget_simple_extent_ndims(space), 0)));
  if (!d.empty()) H5Sget_simple_extent_dims(space, d.data(), nullptr);
  return d;
}

// Every dataset and attribute of a file, by schema path ("{l}" for a layer's number).
struct Walker {
  std::map<std::string, Found> found;
  std::map<std::string, std::string> text;  // string attributes' values

  static std::string SchemaPath(std::string p) {
    return std::regex_replace(p, std::regex("layers/[0-9]+"), "layers/{l}");
  }
  void Attributes(hid_t obj, const std::string& prefix) {
    H5O_info_t info;
    H5Oget_info2(obj, &info, H5O_INFO_NUM_ATTRS);
    for (hsize_t i = 0; i < info.num_attrs; ++i) {
      const hid_t a =
          H5Aopen_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, i, H5P_DEFAULT, H5P_DEFAULT);
      char name[256];
      H5Aget_name(a, sizeof name, name);
      const hid_t t = H5Aget_type(a);
      const hid_t s = H5Aget_space(a);
      const std::string path = SchemaPath(prefix.empty() ? name : prefix + "@" + name);
      found[path] = {SchemaKind::kAttribute, TypeName(t), Dims(s)};
      if (H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0 &&
          H5Sget_simple_extent_type(s) == H5S_SCALAR) {
        char* value = nullptr;
        const hid_t mem = H5Tcopy(H5T_C_S1);
        H5Tset_size(mem, H5T_VARIABLE);
        H5Tset_cset(mem, H5T_CSET_UTF8);
        if (H5Aread(a, mem, &value) >= 0 && value) {
          text[path] = value;
          H5free_memory(value);
        }
        H5Tclose(mem);
      }
      H5Sclose(s);
      H5Tclose(t);
      H5Aclose(a);
    }
  }
  static herr_t Visit(hid_t root, const char* name, const H5O_info_t* info, void* self) {
    auto* w = static_cast<Walker*>(self);
    const std::string n = name;
    if (n == ".") return 0;
    const hid_t obj = H5Oopen(root, name, H5P_DEFAULT);
    if (info->type == H5O_TYPE_DATASET) {
      const hid_t t = H5Dget_type(obj);
      const hid_t s = H5Dget_space(obj);
      w->found[SchemaPath(n)] = {SchemaKind::kDataset, TypeName(t), Dims(s)};
      H5Sclose(s);
      H5Tclose(t);
    }
    w->Attributes(obj, n);
    H5Oclose(obj);
    return 0;
  }
  explicit Walker(const std::string& path) {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    EXPECT_GE(f, 0) << path;
    Attributes(f, "");
    H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_INC, &Walker::Visit, this, H5O_INFO_BASIC);
    H5Fclose(f);
  }
};

// The file at `path` holds every entry of `table` (the optional ones may be absent unless
// `with_optional`),
// of its kind, type and shape, the named dimensions consistent across entries, and nothing
// else but the `units`, `columns` and `description` attributes the entries give.
void ExpectFileMatches(const std::string& path, const SchemaTable& table, bool with_optional) {
  SCOPED_TRACE(path);
  const Walker w(path);
  std::map<std::string, hsize_t> named;
  std::set<std::string> expected;
  for (const SchemaEntry& e : table.entries) {
    const std::string p(e.path);
    const auto it = w.found.find(p);
    if (it == w.found.end() && e.optional && !with_optional) continue;
    ASSERT_NE(it, w.found.end()) << p << " is in the table but not in the file";
    expected.insert(p);
    const Found& f = it->second;
    EXPECT_EQ(f.kind, e.kind) << p;
    EXPECT_EQ(f.dtype, SchemaTypeName(e.type)) << p;
    ASSERT_EQ(f.dims.size(), static_cast<std::size_t>(e.rank)) << p;
    for (int d = 0; d < e.rank; ++d) {
      const SchemaDim& dim = e.shape[d];
      if (dim.name.empty()) {
        EXPECT_EQ(f.dims[d], static_cast<hsize_t>(dim.extent)) << p << " dimension " << d;
      } else if (dim.name.find('[') == std::string_view::npos) {
        const auto [at, fresh] = named.emplace(std::string(dim.name), f.dims[d]);
        EXPECT_EQ(at->second, f.dims[d]) << p << ": " << dim.name << " differs between entries";
      }
    }
    if (e.kind != SchemaKind::kDataset) continue;
    // The dataset's metadata attributes are those its entry gives, with its values.
    const std::pair<const char*, std::string_view> meta[] = {
        {"units", e.unit}, {"columns", e.columns}, {"description", e.description}};
    if (e.type == SchemaType::kEvents) {
      EXPECT_EQ(w.found.count(p + "@kinds"), 1u) << p;
      expected.insert(p + "@kinds");
    }
    for (const auto& [name, value] : meta) {
      const std::string a = p + "@" + name;
      EXPECT_EQ(w.found.count(a), value.empty() ? 0u : 1u) << a;
      if (value.empty()) continue;
      expected.insert(a);
      if (w.text.count(a)) {
        EXPECT_EQ(w.text.at(a), value) << a;
      }
    }
  }
  for (const auto& [p, f] : w.found) {
    EXPECT_TRUE(expected.count(p))
        << p << " is in the file but not in the " << table.name << " table";
  }
  EXPECT_TRUE(named.count("frames") || table.name != "GAME_LOG");
}

TEST(Schema, GameLogTableIsWhatTheWriterWrites) {
  TempDir dir;
  GameLog log = testing::SampleLog(1500);
  testing::WriteLog(dir.Path("plain.h5"), log);
  ExpectFileMatches(dir.Path("plain.h5"), GameLogSchema(), false);
  log.header.has_wheels = true;
  for (std::size_t i = 0; i < log.robots.size(); ++i) log.wheels.push_back({1.0, -1.0});
  testing::WriteLog(dir.Path("wheels.h5"), log);
  ExpectFileMatches(dir.Path("wheels.h5"), GameLogSchema(), true);
}

TEST(Schema, LabelsDatasetAndModelTablesAreWhatTheWritersWrite) {
  TempDir dir;
  // Files of the paper's class set, which have no `classes` (the one optional entry of both
  // tables, written only for another set: tests/integration/class_set_files_test.cpp).
  WriteLabels(dir.Path("g.labels.h5"), testing::SampleLabels());
  ExpectFileMatches(dir.Path("g.labels.h5"), LabelsSchema(), false);
  WriteDataset(dir.Path("d.h5"), testing::SampleDataset(50));
  ExpectFileMatches(dir.Path("d.h5"), DatasetSchema(), false);
  WriteModel(dir.Path("m.h5"), testing::SampleModel());
  ExpectFileMatches(dir.Path("m.h5"), ModelSchema(), true);
}

// A table that lacks an entry the file has, or has one the file lacks, is caught.
TEST(Schema, TheFileCheckCatchesAMissingEntry) {
  TempDir dir;
  WriteLabels(dir.Path("g.labels.h5"), testing::SampleLabels());
  std::vector<SchemaEntry> fewer;
  for (const SchemaEntry& e : LabelsSchema().entries)
    if (e.path != "annotator") fewer.push_back(e);
  const SchemaTable t{"LABELS", LabelsSchema().format, LabelsSchema().version, fewer};
  EXPECT_NONFATAL_FAILURE(ExpectFileMatches(dir.Path("g.labels.h5"), t, false),
                          "is in the file but not in the LABELS table");
}

// The Python module loads with Debian's Python and agrees with h5py on files the writers wrote.
TEST(Schema, PythonModuleAgreesWithH5py) {
  TempDir dir;
  testing::WriteLog(dir.Path("g.h5"), testing::SampleLog(300));
  WriteLabels(dir.Path("g.labels.h5"), testing::SampleLabels());
  WriteDataset(dir.Path("d.h5"), testing::SampleDataset(20));
  WriteModel(dir.Path("m.h5"), testing::SampleModel());
  const std::string script = R"PY(
import importlib.util, sys
import h5py, numpy as np
spec = importlib.util.spec_from_file_location("_schema", sys.argv[1])
s = importlib.util.module_from_spec(spec)
spec.loader.exec_module(s)
def dtype_of(x):
    dt = x.dtype if hasattr(x, "dtype") else np.asarray(x).dtype
    if dt.kind in "OSU" or h5py.check_string_dtype(dt) is not None:
        return "str"
    if dt.names:
        return "compound"
    return dt.name
for table, path in ((s.GAME_LOG, sys.argv[2]), (s.LABELS, sys.argv[3]), (s.DATASET, sys.argv[4]), (s.MODEL, sys.argv[5])):
    with h5py.File(path, "r") as f:
        for e in table:
            p = e["path"].replace("{l}", "0")
            if e["kind"] == "dataset":
                if e["optional"] and p not in f:
                    continue
                x = f[p]
            else:
                obj, _, attr = p.rpartition("@")
                holder = f[obj] if obj else f
                if e["optional"] and attr not in holder.attrs:
                    continue
                x = holder.attrs[attr]
            got = dtype_of(x)
            assert got == e["dtype"], (path, p, got, e["dtype"])
            shape = x.shape if hasattr(x, "shape") else ()
            assert len(shape) == len(e["shape"]), (path, p, shape, e["shape"])
            for have, want in zip(shape, e["shape"]):
                assert not isinstance(want, int) or have == want, (path, p, shape, e["shape"])
            if e["dtype"] == "compound":
                assert tuple(x.dtype.names) == tuple(n for n, _ in e["fields"]), (p, x.dtype)
        assert f.attrs["version"] == s.VERSIONS[f.attrs["format"]]
print("ok")
)PY";
  std::string args;
  for (const std::string& a :
       {kPython, dir.Path("g.h5"), dir.Path("g.labels.h5"), dir.Path("d.h5"), dir.Path("m.h5")})
    args += "'" + a + "' ";
  const auto r = soty::test::RunPython(script, args);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ok"), std::string::npos) << r.out << r.err;
}

}  // namespace
}  // namespace soty::io
