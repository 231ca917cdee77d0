// Every file format's reader against damaged files, as one table: each case damages one
// field of a valid file (a game log, a dataset, a labels file, a model) and expects the
// reader's DataError to name the file, the field and what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "soty/io/dataset.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"
#include "soty/io/model_file.hpp"

namespace soty::io {
namespace {

using soty::test::ExpectDataError;
using soty::test::TempDir;
using testing::RawFile;

enum class Format { kGameLog, kDataset, kLabels, kModel };

struct Corruption {
  const char* name;      // the test's name: Format_WhatIsWrong
  Format format;         // the kind of file damaged
  const char* field;     // what the message must name ("" = only the file)
  const char* fragment;  // and what it must say ("" = anything)
  bool header_too;       // a game log's header reader must refuse it too
  std::function<void(const std::string& path)> damage;  // damages the valid file at path
};

void PrintTo(const Corruption& c, std::ostream* os) {
  *os << c.name;
}

// Writes a valid file of the format (the samples of io_test_util.hpp) and returns its reader.
std::function<void()> WriteValid(Format format, const std::string& path) {
  switch (format) {
    case Format::kGameLog:
      testing::WriteLog(path, testing::SampleLog(200));
      return [path] { ReadGameLog(path); };
    case Format::kDataset:
      WriteDataset(path, testing::SampleDataset(100));
      return [path] { ReadDataset(path); };
    case Format::kLabels:
      WriteLabels(path, testing::SampleLabels());
      return [path] { ReadLabels(path); };
    case Format::kModel:
      WriteModel(path, testing::SampleModel());
      return [path] { ReadModel(path); };
  }
  return {};
}

class CorruptFile : public ::testing::TestWithParam<Corruption> {};

TEST_P(CorruptFile, ReaderNamesTheFieldAndTheFault) {
  const Corruption& c = GetParam();
  const TempDir dir;
  const std::string path = dir.Path("file.h5");
  const std::function<void()> read = WriteValid(c.format, path);
  ASSERT_NO_THROW(read()) << "the sample file must be valid before it is damaged";
  c.damage(path);
  ExpectDataError(read, path, c.field, c.fragment);
  if (c.header_too) ExpectDataError([&] { ReadGameLogHeader(path); }, path, c.field, c.fragment);
}

const Corruption kCorruptions[] = {
    {"GameLog_NotHdf5", Format::kGameLog, "", "not an HDF5 file", false,
     [](const std::string& p) {
        soty::test::WriteFile(p, "time,ball_x,ball_y\n0,0,0\n");
     }},
    {"GameLog_EmptyFile", Format::kGameLog, "", "not an HDF5 file", false,
     [](const std::string& p) {
        soty::test::WriteFile(p, "");
     }},
    {"GameLog_WrongFormat", Format::kGameLog, "/@format", "soty.dataset", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute("format", "soty.dataset"); }
     }},
    {"GameLog_MissingFormat", Format::kGameLog, "/@format", "missing", false,
     [](const std::string& p) {
        { RawFile(p).DeleteAttribute("/", "format"); }
     }},
    {"GameLog_WrongVersion", Format::kGameLog, "/@version", "version 3", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute<std::int32_t>("version", 3); }
     }},
    {"GameLog_MissingObservedFlags", Format::kGameLog, "/robots_observed", "missing", false,
     [](const std::string& p) {
        { RawFile(p).Delete("/robots_observed"); }
     }},
    {"GameLog_ObservedFlagNotZeroOrOne", Format::kGameLog, "/ball_observed", "expected 0 or 1",
     false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/ball_observed");
          const std::vector<std::uint8_t> bad(200, 2);
          f.Object().WriteDataset<std::uint8_t>("ball_observed", bad, {200});
        }
     }},
    {"GameLog_MissingAttribute", Format::kGameLog, "/@frame_period", "missing", false,
     [](const std::string& p) {
        { RawFile(p).DeleteAttribute("/", "frame_period"); }
     }},
    {"GameLog_AttributeOfWrongType", Format::kGameLog, "/@frame_period", "wrong type", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute("frame_period", "fast"); }
     }},
    {"GameLog_NonFiniteAttribute", Format::kGameLog, "/@field_length", "not finite", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute("field_length", std::nan("")); }
     }},
    {"GameLog_MissingDataset", Format::kGameLog, "/ball", "missing", false,
     [](const std::string& p) {
        { RawFile(p).Delete("/ball"); }
     }},
    {"GameLog_WrongShape", Format::kGameLog, "/ball", "wrong shape", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/ball");
          std::vector<double> v(200 * 3, 0.0);
          f.Object().WriteDataset<double>("ball", v, {200, 3});
        }
     }},
    {"GameLog_TooFewFrames", Format::kGameLog, "/robots", "150 frames", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/robots");
          std::vector<double> v(150 * 2 * 3, 0.0);
          f.Object().WriteDataset<double>("robots", v, {150, 2, 3});
        }
     }},
    {"GameLog_WrongType", Format::kGameLog, "/action", "wrong type", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/action");
          std::vector<double> v(200 * 2, 1.0);
          f.Object().WriteDataset<double>("action", v, {200, 2});
        }
     }},
    {"GameLog_NanValue", Format::kGameLog, "/robots", "not finite", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          h5::Object d = f.Object().Open("robots");
          std::vector<double> v(200 * 2 * 3);
          d.ReadAll(H5T_NATIVE_DOUBLE, v.data());
          v[3 * 57 + 2] = std::nan("");
          d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
        }
     }},
    {"GameLog_InfiniteTime", Format::kGameLog, "/time", "not finite", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          h5::Object d = f.Object().Open("time");
          std::vector<double> v(200);
          d.ReadAll(H5T_NATIVE_DOUBLE, v.data());
          v[10] = std::numeric_limits<double>::infinity();
          d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
        }
     }},
    {"GameLog_TimeGoingBackwards", Format::kGameLog, "/time", "frame 10", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          h5::Object d = f.Object().Open("time");
          std::vector<double> v(200);
          d.ReadAll(H5T_NATIVE_DOUBLE, v.data());
          v[10] = v[9];
          d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
        }
     }},
    {"GameLog_BadAction", Format::kGameLog, "/action", "frame 33", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          h5::Object d = f.Object().Open("action");
          std::vector<std::int8_t> v(200 * 2);
          d.ReadAll(H5T_NATIVE_INT8, v.data());
          v[2 * 33 + 1] = 0;
          d.WriteAll(H5T_NATIVE_INT8, v.data());
        }
     }},
    {"GameLog_EventOutsideLog", Format::kGameLog, "/events", "frame 500", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/events");
          struct Row {
            std::int64_t frame;
            std::int32_t kind, team;
          } rows[1] = {{500, 1, 0}};
          h5::DatatypeHandle t(H5Tcreate(H5T_COMPOUND, sizeof(Row)));
          H5Tinsert(t.get(), "frame", offsetof(Row, frame), H5T_NATIVE_INT64);
          H5Tinsert(t.get(), "kind", offsetof(Row, kind), H5T_NATIVE_INT32);
          H5Tinsert(t.get(), "team", offsetof(Row, team), H5T_NATIVE_INT32);
          const hsize_t dims[1] = {1};
          h5::Object d = f.Object().CreateDataset("events", t.get(), dims);
          d.WriteAll(t.get(), rows);
        }
     }},
    {"GameLog_EventsNotCompound", Format::kGameLog, "/events", "compound", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/events");
          std::vector<std::int64_t> v = {1, 2, 3};
          f.Object().WriteDataset<std::int64_t>("events", v, {3});
        }
     }},
    {"GameLog_UnknownSource", Format::kGameLog, "/@source", "camera", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute("source", "camera"); }
     }},
    {"GameLog_MissingFile", Format::kGameLog, "", "no such file", true,
     [](const std::string& p) {
      std::filesystem::remove(p);
     }},
    {"GameLog_Truncated9", Format::kGameLog, "", "", false,
     [](const std::string& p) {
      testing::Truncate(p, 0.9);
     }},
    {"GameLog_Truncated5", Format::kGameLog, "", "", false,
     [](const std::string& p) {
      testing::Truncate(p, 0.5);
     }},
    {"GameLog_Truncated1", Format::kGameLog, "", "", false,
     [](const std::string& p) {
      testing::Truncate(p, 0.1);
     }},
    {"GameLog_RobotTableInconsistent", Format::kGameLog, "/robot_id", "", true,
     [](const std::string& p) {
      {
        RawFile f(p);
        f.Delete("/robot_id");
        std::vector<std::int32_t> v = {0, 0, 1};
        f.Object().WriteDataset<std::int32_t>("robot_id", v, {3});
      }
     }},
    {"Dataset_NotHdf5", Format::kDataset, "", "not an HDF5 file", false,
     [](const std::string& p) {
        soty::test::WriteFile(p, std::string(4096, '\x7f'));
     }},
    {"Dataset_Truncated", Format::kDataset, "", "", false,
     [](const std::string& p) {
        testing::Truncate(p, 0.75);
     }},
    {"Dataset_WrongFormat", Format::kDataset, "/@format", "soty.model", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute("format", "soty.model"); }
     }},
    {"Dataset_WrongVersion", Format::kDataset, "/@version", "version 99", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute<std::int32_t>("version", 99); }
     }},
    {"Dataset_MissingDataset", Format::kDataset, "/y", "missing", false,
     [](const std::string& p) {
        { RawFile(p).Delete("/y"); }
     }},
    {"Dataset_MissingFeatureNames", Format::kDataset, "/X@feature_names", "missing", false,
     [](const std::string& p) {
        { RawFile(p).DeleteAttribute("/X", "feature_names"); }
     }},
    {"Dataset_WrongShape", Format::kDataset, "/X", "wrong shape: [100, 9], expected [*, 10]", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/X");
          std::vector<double> v(100 * 9, 0.0);
          f.Object().WriteDataset<double>("X", v, {100, 9});
        }
     }},
    {"Dataset_RowCountsDiffer", Format::kDataset, "/frame", "wrong shape", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/frame");
          std::vector<std::int64_t> v(99, 0);
          f.Object().WriteDataset<std::int64_t>("frame", v, {99});
        }
     }},
    {"Dataset_WrongType", Format::kDataset, "/y", "wrong type: stored as float32, expected int8", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/y");
          std::vector<float> v(100, 1.0f);
          f.Object().WriteDataset<float>("y", v, {100});
        }
     }},
    {"Dataset_IntegerTooWide", Format::kDataset, "/source", "wrong type: stored as int64, expected int32", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/source");
          std::vector<std::int64_t> v(100, 0);
          f.Object().WriteDataset<std::int64_t>("source", v, {100});
        }
     }},
    {"Dataset_NanValue", Format::kDataset, "/X", "not finite", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          h5::Object d = f.Object().Open("X");
          std::vector<double> v(100 * 10);
          d.ReadAll(H5T_NATIVE_DOUBLE, v.data());
          v[10 * 42 + 7] = std::nan("");
          d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
        }
     }},
    {"Dataset_BadClass", Format::kDataset, "/y", "row 17", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          h5::Object d = f.Object().Open("y");
          std::vector<std::int8_t> v(100, 1);
          v[17] = -1;
          d.WriteAll(H5T_NATIVE_INT8, v.data());
        }
     }},
    {"Dataset_SourceOutOfRange", Format::kDataset, "/source", "outside /sources", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/sources");
          f.Object().WriteStrings("sources", {"log-a"});
        }
     }},
    {"Dataset_MissingFile", Format::kDataset, "", "no such file", false,
     [](const std::string& p) {
      std::filesystem::remove(p);
     }},
    {"Labels_NotHdf5", Format::kLabels, "", "not an HDF5 file", false,
     [](const std::string& p) {
        soty::test::WriteFile(p, "class,start_frame,end_frame\nblock,0,10\n");
     }},
    {"Labels_Truncated", Format::kLabels, "", "", false,
     [](const std::string& p) {
        testing::Truncate(p, 0.6);
     }},
    {"Labels_WrongFormat", Format::kLabels, "/@format", "soty.gamelog", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute("format", "soty.gamelog"); }
     }},
    {"Labels_WrongVersion", Format::kLabels, "/@version", "version 0", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute<std::int32_t>("version", 0); }
     }},
    {"Labels_MissingDataset", Format::kLabels, "/annotator", "missing", false,
     [](const std::string& p) {
        { RawFile(p).Delete("/annotator"); }
     }},
    {"Labels_MissingAttribute", Format::kLabels, "/@log_num_frames", "missing", false,
     [](const std::string& p) {
        { RawFile(p).DeleteAttribute("/", "log_num_frames"); }
     }},
    {"Labels_WrongShape", Format::kLabels, "/end_frame", "wrong shape", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/end_frame");
          std::vector<std::int64_t> v = {10, 11, 99};
          f.Object().WriteDataset<std::int64_t>("end_frame", v, {3});
        }
     }},
    {"Labels_WrongType", Format::kLabels, "/class", "wrong type", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/class");
          std::vector<double> v = {2, 1, 0, 2};
          f.Object().WriteDataset<double>("class", v, {4});
        }
     }},
    {"Labels_NanEditTime", Format::kLabels, "/edited_at", "not finite", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          h5::Object d = f.Object().Open("edited_at");
          std::vector<double> v = {1, 2, std::nan(""), 4};
          d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
        }
     }},
    {"Labels_UnknownClass", Format::kLabels, "/class", "class id 5", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          h5::Object d = f.Object().Open("class");
          std::vector<std::int8_t> v = {2, 1, 5, 2};
          d.WriteAll(H5T_NATIVE_INT8, v.data());
        }
     }},
    {"Labels_Overlapping", Format::kLabels, "/start_frame", "overlaps", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          h5::Object d = f.Object().Open("start_frame");
          std::vector<std::int64_t> v = {0, 11, 40, 60};
          d.WriteAll(H5T_NATIVE_INT64, v.data());
        }
     }},
    {"Labels_OutsideTheLog", Format::kLabels, "/end_frame", "outside the log", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute<std::int64_t>("log_num_frames", 600); }
     }},
    {"Labels_MissingFile", Format::kLabels, "", "no such file", false,
     [](const std::string& p) {
      std::filesystem::remove(p);
     }},
    {"Model_NotHdf5", Format::kModel, "", "not an HDF5 file", false,
     [](const std::string& p) {
        soty::test::WriteFile(p, "#define SOTY_MODEL_H\n");
     }},
    {"Model_Truncated", Format::kModel, "", "", false,
     [](const std::string& p) {
        testing::Truncate(p, 0.5);
     }},
    {"Model_WrongFormat", Format::kModel, "/@format", "fann", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute("format", "fann"); }
     }},
    {"Model_WrongVersion", Format::kModel, "/@version", "version 3", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute<std::int32_t>("version", 3); }
     }},
    {"Model_LayerSizesDoNotMatchWeights", Format::kModel, "/layers/0/weights", "does not match the layer sizes", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/layer_sizes");
          std::vector<std::int32_t> v = {10, 11, 6, 2};
          f.Object().WriteDataset<std::int32_t>("layer_sizes", v, {4});
        }
     }},
    {"Model_FewerLayerSizesThanWeightLayers", Format::kModel, "/layers/2", "more weight layers", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/layer_sizes");
          std::vector<std::int32_t> v = {10, 12, 6};
          f.Object().WriteDataset<std::int32_t>("layer_sizes", v, {3});
        }
     }},
    {"Model_BiasOfWrongLength", Format::kModel, "/layers/1/bias", "layer 2 has 6 neurons", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/layers/1/bias");
          std::vector<double> v(5, 0.0);
          f.Object("/layers/1").WriteDataset<double>("bias", v, {5});
        }
     }},
    {"Model_MissingWeights", Format::kModel, "/layers/2/weights", "missing", false,
     [](const std::string& p) {
        { RawFile(p).Delete("/layers/2/weights"); }
     }},
    {"Model_WeightsOfWrongType", Format::kModel, "/layers/0/weights", "wrong type", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          f.Delete("/layers/0/weights");
          std::vector<std::int32_t> v(12 * 10, 1);
          f.Object("/layers/0").WriteDataset<std::int32_t>("weights", v, {12, 10});
        }
     }},
    {"Model_NanWeight", Format::kModel, "/layers/1/weights", "element 13 is not finite", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          h5::Object d = f.Object().Open("layers/1/weights");
          std::vector<double> v(6 * 12);
          d.ReadAll(H5T_NATIVE_DOUBLE, v.data());
          v[13] = std::numeric_limits<double>::quiet_NaN();
          d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
        }
     }},
    {"Model_BadThreshold", Format::kModel, "/@threshold", "(0, 1)", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute("threshold", 1.5); }
     }},
    {"Model_BadSlope", Format::kModel, "/@slope", "positive", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteAttribute("slope", -1.0); }
     }},
    {"Model_ZeroScale", Format::kModel, "/normalizer/scale element 4", "positive", false,
     [](const std::string& p) {
        {
          RawFile f(p);
          h5::Object d = f.Object().Open("normalizer/scale");
          std::vector<double> v(10, 1.0);
          v[4] = 0.0;
          d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
        }
     }},
    {"Model_FeatureNamesDoNotMatchInputs", Format::kModel, "/@feature_names", "2 names for 10 inputs", false,
     [](const std::string& p) {
        { RawFile(p).Object().WriteStringsAttribute("feature_names", {"a", "b"}); }
     }},
    {"Model_MissingTrainingField", Format::kModel, "/training@seed", "missing", false,
     [](const std::string& p) {
        { RawFile(p).DeleteAttribute("/training", "seed"); }
     }},
    {"Model_UnknownLoss", Format::kModel, "/training@loss", "hinge", false,
     [](const std::string& p) {
        { RawFile(p).Object("/training").WriteAttribute("loss", "hinge"); }
     }},
    {"Model_MissingFile", Format::kModel, "", "no such file", false,
     [](const std::string& p) {
      std::filesystem::remove(p);
     }},
};

INSTANTIATE_TEST_SUITE_P(AllFormats, CorruptFile, ::testing::ValuesIn(kCorruptions),
                         [](const ::testing::TestParamInfo<Corruption>& param) {
                           return std::string(param.param.name);
                         });

}  // namespace
}  // namespace soty::io
