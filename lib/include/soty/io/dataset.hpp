#pragma once
// Training datasets (DATASET.h5), see docs/formats.md.
#include <cstdint>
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
  std::size_t size() const { return y.size(); }
  bool operator==(const Dataset&) const = default;
};

void WriteDataset(const std::string& path, const Dataset& dataset);  ///< throws DataError
Dataset ReadDataset(const std::string& path);                         ///< throws DataError

}  // namespace soty::io
