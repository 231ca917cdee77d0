#include "soty/io/dataset.hpp"

#include <algorithm>

#include "io/common.hpp"
#include "soty/core/error.hpp"
#include "io/hdf5.hpp"
#include "soty/core/hash.hpp"
#include "soty/io/files.hpp"

namespace soty::io {
namespace {

constexpr hsize_t kRowChunk = 4096;

void ValidateDataset(const Dataset& d, const std::string& file) {
  const std::size_t n = d.y.size();
  if (d.X.size() != n) {
    throw DataError(file, "/X",
                    "has " + std::to_string(d.X.size()) + " rows but /y has " + std::to_string(n));
  }
  if (d.source.size() != n) {
    throw DataError(file, "/source",
                    "has " + std::to_string(d.source.size()) + " rows but /y has " +
                        std::to_string(n));
  }
  if (d.frame.size() != n) {
    throw DataError(file, "/frame",
                    "has " + std::to_string(d.frame.size()) + " rows but /y has " +
                        std::to_string(n));
  }
  if (d.feature_names.size() != static_cast<std::size_t>(kNumSituationVariables)) {
    throw DataError(file, "/X@feature_names",
                    "has " + std::to_string(d.feature_names.size()) + " names, expected " +
                        std::to_string(kNumSituationVariables));
  }
  for (std::size_t i = 0; i < n; ++i) {
    detail::RequireFinite(file, "/X row " + std::to_string(i), d.X[i]);
    const auto c = static_cast<std::int8_t>(d.y[i]);
    if (c < 0 || c > d.classes.size()) {
      throw DataError(file, "/y",
                      "row " + std::to_string(i) + ": unknown class id " + std::to_string(c) +
                          " (the dataset's classes: " + d.classes.Description() + ")");
    }
    if (d.source[i] < 0 || static_cast<std::size_t>(d.source[i]) >= d.sources.size()) {
      throw DataError(file, "/source",
                      "row " + std::to_string(i) + ": index " + std::to_string(d.source[i]) +
                          " is outside /sources (" + std::to_string(d.sources.size()) + ")");
    }
    if (d.frame[i] < 0) {
      throw DataError(file, "/frame", "row " + std::to_string(i) + ": negative frame");
    }
  }
}

// Chunked and compressed for big tables, contiguous for empty ones (chunks need extent > 0).
h5::DatasetOptions RowStorage(std::size_t rows, std::initializer_list<hsize_t> rest) {
  h5::DatasetOptions o;
  if (rows == 0) return o;
  o.chunk.push_back(std::min<hsize_t>(rows, kRowChunk));
  for (hsize_t r : rest) o.chunk.push_back(r);
  o.deflate = 4;
  o.shuffle = true;
  return o;
}

std::string DatasetUuid(const Dataset& d) {
  Hasher h;
  for (const std::string& s : d.feature_names) h.Str(s);
  for (const SituationVector& x : d.X) h.Values<double>(x);
  for (LabelClass c : d.y) h.Value(c);
  for (const std::string& s : d.sources) h.Str(s);
  h.Values<std::int32_t>(d.source);
  h.Values<std::int64_t>(d.frame);
  h.Str(d.notes);
  // Only another set enters the hash, so that a dataset of the paper's keeps its UUID.
  if (!d.classes.IsPaper())
    for (const std::string& s : d.classes.names()) h.Str(s);
  return detail::ContentUuid(kDatasetFormat, h.value());
}

}  // namespace

void WriteDataset(const std::string& path, const Dataset& dataset) {
  ValidateDataset(dataset, path);
  const std::string uuid = dataset.uuid.empty() ? DatasetUuid(dataset) : dataset.uuid;
  WriteFileAtomically(path, [&](const std::string& tmp) {
    h5::File f = h5::File::Create(tmp, {.overwrite = true});
    const h5::Object& root = f.root();
    detail::WriteFormat(root, kDatasetFormat, kDatasetVersion);
    root.WriteAttribute("uuid", uuid);
    root.WriteAttribute("notes", dataset.notes);
    detail::WriteClassSet(root, dataset.classes);
    const std::size_t n = dataset.size();
    const hsize_t rows = n;
    const hsize_t cols = kNumSituationVariables;
    std::vector<double> x;
    x.reserve(n * kNumSituationVariables);
    for (const SituationVector& v : dataset.X) x.insert(x.end(), v.begin(), v.end());
    {
      h5::Object d = root.WriteDataset<double>("X", x, {rows, cols}, RowStorage(n, {cols}));
      d.WriteStringsAttribute("feature_names", dataset.feature_names);
      d.WriteAttribute("units", "rad, rad, m, m, m, m, m, m, m/s, m/s");
    }
    std::vector<std::int8_t> y(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = static_cast<std::int8_t>(dataset.y[i]);
    root.WriteDataset<std::int8_t>("y", y, {rows}, RowStorage(n, {}))
        .WriteAttribute("description", dataset.classes.Description());
    root.WriteStrings("sources", dataset.sources)
        .WriteAttribute("description", "UUIDs of the game logs the rows came from");
    root.WriteDataset<std::int32_t>("source", dataset.source, {rows}, RowStorage(n, {}))
        .WriteAttribute("description", "index into /sources of each row's log");
    root.WriteDataset<std::int64_t>("frame", dataset.frame, {rows}, RowStorage(n, {}))
        .WriteAttribute("description", "frame of each row in its log");
    f.Close();
  }, {.expected_bytes = 64 * 1024 + dataset.size() * (kNumSituationVariables * 8 + 1 + 4 + 8)});
}

void RequireRows(const Dataset& dataset, const std::string& path, int min_classes) {
  if (dataset.size() == 0) throw DataError(path, "/y", "the dataset has no rows");
  std::vector<std::int64_t> counts(static_cast<std::size_t>(dataset.classes.size()) + 1, 0);
  for (LabelClass c : dataset.y) ++counts[static_cast<std::size_t>(c)];
  int present = 0, only = 0;
  for (std::size_t c = 0; c < counts.size(); ++c) {
    if (counts[c] == 0) continue;
    if (present++ == 0) only = static_cast<int>(c);
  }
  if (present < min_classes) {
    std::string classes = dataset.classes.Joined(" or ");
    throw DataError(path, "/y",
                    "every row is " +
                        std::string(dataset.classes.Name(static_cast<LabelClass>(only))) +
                        ": a model needs rows of at least " + std::to_string(min_classes) +
                        " classes (label " + classes + " frames, or raise `none_ratio`)");
  }
}

namespace {

Dataset ReadDatasetFrom(const h5::File& f) {
  const std::string& path = f.path();
  const h5::Object& root = f.root();
  detail::CheckFormat(root, kDatasetFormat, kDatasetVersion);
  Dataset d;
  d.uuid = root.ReadStringAttribute("uuid");
  if (d.uuid.empty()) throw DataError(path, "/@uuid", "is empty");
  d.notes = root.ReadStringAttribute("notes");
  d.classes = detail::ReadClassSet(root, path);
  std::vector<hsize_t> dims;
  const std::vector<double> x =
      root.ReadDataset<double>("X", {-1, kNumSituationVariables}, &dims);
  const std::size_t n = static_cast<std::size_t>(dims[0]);
  detail::RequireFinite(path, "/X", x);
  d.feature_names = root.Open("X").ReadStringsAttribute("feature_names");
  d.X.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::copy_n(x.begin() + static_cast<std::ptrdiff_t>(i * kNumSituationVariables),
                kNumSituationVariables, d.X[i].begin());
  }
  const long long rows = static_cast<long long>(n);
  const std::vector<std::int8_t> y = root.ReadDataset<std::int8_t>("y", {rows});
  d.y.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (y[i] < 0 || y[i] > d.classes.size()) {
      throw DataError(path, "/y",
                      "row " + std::to_string(i) + ": unknown class id " + std::to_string(y[i]) +
                          " (the dataset's classes: " + d.classes.Description() + ")");
    }
    d.y[i] = static_cast<LabelClass>(y[i]);
  }
  d.sources = root.ReadStrings("sources");
  d.source = root.ReadDataset<std::int32_t>("source", {rows});
  d.frame = root.ReadDataset<std::int64_t>("frame", {rows});
  ValidateDataset(d, path);
  return d;
}

}  // namespace

Dataset ReadDataset(const std::string& path) {
  return ReadDatasetFrom(h5::File::OpenRead(path, false, "dataset"));
}

Dataset ReadDatasetImage(std::span<const std::uint8_t> image, const std::string& name) {
  return ReadDatasetFrom(h5::File::OpenImage(image, name));
}

}  // namespace soty::io
