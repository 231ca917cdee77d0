#pragma once
// Training datasets (DATASET.h5), see docs/formats.md.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "soty/features/labels.hpp"
#include "soty/features/situation.hpp"

namespace soty::io {

inline constexpr const char* kDatasetFormat = "soty.dataset";
inline constexpr int kDatasetVersion = 1;

struct Dataset {
  std::string uuid;
  std::vector<std::string> feature_names;  ///< shape = [10], kSituationNames
  std::vector<SituationVector> X;          ///< shape = [N, 10], raw SI units
  std::vector<LabelClass> y;               ///< shape = [N]
  std::vector<std::string> sources;        ///< log UUIDs, shape = [S]
  std::vector<std::int32_t> source;        ///< shape = [N], index into sources
  std::vector<std::int64_t> frame;         ///< shape = [N], frame in that log
  std::string notes;                       ///< how it was made (command, ratio, seed)
  /// The classes y's values name (/@classes, written only when not the paper's set; the
  /// labels files' set, soty-train dataset).
  ClassSet classes;
  std::size_t size() const { return y.size(); }
  bool operator==(const Dataset&) const = default;
};

void WriteDataset(const std::string& path, const Dataset& dataset);  ///< throws DataError
Dataset ReadDataset(const std::string& path);                         ///< throws DataError
/// ReadDataset of the bytes of a whole dataset file held in memory; `name` names it.
Dataset ReadDatasetImage(std::span<const std::uint8_t> image, const std::string& name);
/// Throws DataError(path, "/y", ...) if the dataset has no rows; with `min_classes` > 1 also
/// if fewer distinct classes than that occur in /y (a model cannot learn from one class).
void RequireRows(const Dataset& dataset, const std::string& path, int min_classes = 1);

}  // namespace soty::io
