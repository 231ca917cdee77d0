// The Python package soty (python/soty, docs/formats.md "Python"), from the build tree
// (build/python on PYTHONPATH) with Debian's /usr/bin/python3: on a log, labels and a dataset
// written by the apps its arrays equal h5py's; its ids agree with the names the files carry;
// open_model("models/default.h5").classify gives exactly the accuracy `soty-train evaluate
// --json` reports on the shipped held-out set, and predict the reference outputs.
#include <gtest/gtest.h>

#include <string>

#include "common/test_util.hpp"

namespace soty {
namespace {

using test::RunApp;
using test::TempDir;

std::string Python(const std::string& script, const std::string& args) {
  const TempDir dir("py");
  const std::string path = dir.Path("script.py");
  test::WriteFile(path, script);
  const auto r = test::Run("PYTHONPATH='" + std::string(SOTY_BIN_DIR) + "/../python' " +
                           SOTY_PYTHON + " '" + path + "' " + args);
  EXPECT_EQ(r.code, 0) << r.all();
  return r.out;
}

TEST(PythonPackage, ArraysEqualH5pyOnFilesTheAppsWrote) {
  const TempDir dir;
  ASSERT_EQ(RunApp("soty-record", "sim --games 2 --minutes 0.3 --seed 9 --position-noise 0.002 "
                                  "--heading-noise 0.02 --out " + dir.Path("g"))
                .code,
            0);
  const std::string logs = dir.Path("g/game-000.h5") + " " + dir.Path("g/game-001.h5");
  ASSERT_EQ(RunApp("soty-label", "auto " + logs).code, 0);
  const auto ds = RunApp("soty-train", "dataset " + logs + " --out " + dir.Path("d.h5"));
  ASSERT_EQ(ds.code, 0) << ds.all();
  const std::string out = Python(R"(
import sys, h5py, numpy as np, soty
log_path, data_path = sys.argv[1], sys.argv[2]
log = soty.open_log(log_path)
with h5py.File(log_path, "r") as f:
    for name in ("time", "ball", "robots", "action", "events", "robot_team", "robot_id",
                 "ball_observed", "robots_observed"):
        a, b = getattr(log, name), f[name][:]
        assert a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b), name
    for k, v in f.attrs.items():
        got = log.attrs[k]
        want = v.tolist() if isinstance(v, np.ndarray) else v
        assert np.array_equal(got, want) if isinstance(v, np.ndarray) else got == want, k
    assert set(log.attrs) == set(f.attrs), set(f.attrs) ^ set(log.attrs)
    # The package's ids are the names the log itself gives.
    named = dict((n, int(i)) for i, n in (x.split(" ", 1) for x in
                 f["action"].attrs["description"].split(", ")))
    assert named == soty.ACTIONS, named
    kinds = dict((n, int(i)) for i, n in (x.split(" ", 1) for x in
                 f["events"].attrs["kinds"].split(", ")))
    assert kinds == soty.EVENT_KINDS, kinds
assert log.num_frames == 1080 and log.num_robots == 2 and log.source == "sim"
assert log.robot_index(1, 0) == 1
labels = soty.open_labels(log.labels_path, log)
with h5py.File(log_path[:-3] + ".labels.h5", "r") as f:
    assert len(labels) == len(f["start_frame"]) > 0
    assert np.array_equal(labels.start, f["start_frame"][:])
    assert np.array_equal(labels.end, f["end_frame"][:])
    assert np.array_equal(labels.cls, f["class"][:])
    assert labels.annotator == list(f["annotator"].asstr()[:])
    assert labels.log_uuid == f.attrs["log_uuid"] == log.uuid
    classes = dict((n, int(i)) for i, n in (x.split(" ", 1) for x in
                   f["class"].attrs["description"].split(", ")))
    assert classes == soty.CLASSES, classes
    assert labels.intervals[0] == (int(f["start_frame"][0]), int(f["end_frame"][0]),
                                   int(f["class"][0]), "teacher")
data = soty.open_dataset(data_path)
with h5py.File(data_path, "r") as f:
    assert data.x.shape == f["X"].shape and data.x.shape[1] == 10
    assert np.array_equal(data.x, f["X"][:]) and np.array_equal(data.y, f["y"][:])
    assert np.array_equal(data.frame, f["frame"][:]) and np.array_equal(data.source, f["source"][:])
    assert data.feature_names == list(f["X"].attrs["feature_names"])
    assert data.sources == list(f["sources"].asstr()[:])
try:
    soty.open_log(log.labels_path)
    raise SystemExit("a labels file opened as a log")
except soty.DataError as e:
    assert "/@format" in str(e) and "soty.labels" in str(e), e
print("rows", len(data), "intervals", len(labels))
)",
                                 "'" + dir.Path("g/game-000.h5") + "' '" + dir.Path("d.h5") + "'");
  EXPECT_NE(out.find("rows "), std::string::npos) << out;
}

TEST(PythonPackage, ClassifyGivesEvaluatesAccuracyOnTheShippedModel) {
  const std::string model = std::string(SOTY_SOURCE_DIR) + "/models/default.h5";
  const std::string data = std::string(SOTY_SOURCE_DIR) + "/datasets/heldout.h5";
  const auto eval = RunApp("soty-train", "evaluate --json " + model + " " + data);
  ASSERT_EQ(eval.code, 0) << eval.all();
  const std::string out = Python(R"(
import sys, json, csv, numpy as np, soty
model, data = soty.open_model(sys.argv[1]), soty.open_dataset(sys.argv[2])
report = json.loads(sys.argv[3])
cls = model.classify(data.x)
assert cls.shape == data.y.shape
accuracy = float(np.mean(cls == data.y))
assert accuracy == report["accuracy"], (accuracy, report["accuracy"])
for name, c in soty.CLASSES.items():
    assert int(np.sum(data.y == c)) == report["classes"][name]["support"], name
    hits = int(np.sum((cls == c) & (data.y == c)))
    assert abs(hits / max(1, int(np.sum(data.y == c))) - report["classes"][name]["recall"]) < 1e-15
# predict: the reference outputs (row, label, sweep_ball, block) the C++ model is tested on.
with open(sys.argv[4]) as f:
    ref = np.array([[float(r["sweep_ball"]), float(r["block"])] for r in csv.DictReader(f)])
y = model.predict(data.x)
assert y.shape == ref.shape and np.max(np.abs(y - ref)) < 1e-9, np.max(np.abs(y - ref))
assert model.classify(data.x[0]) == cls[0] and model.predict(data.x[0]).shape == (2,)
print("accuracy", accuracy)
)",
                                 "'" + model + "' '" + data + "' '" + eval.out + "' '" +
                                     std::string(SOTY_SOURCE_DIR) +
                                     "/models/default.reference.csv'");
  EXPECT_NE(out.find("accuracy 0.9"), std::string::npos) << out;
}

}  // namespace
}  // namespace soty
