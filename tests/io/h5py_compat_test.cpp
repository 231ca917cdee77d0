// The files are meant to be read by other tools: h5py reads a written log, dataset and model
// and reports shapes, dtypes and values, checked here against what was written.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <sstream>
#include <string>

#include "io_test_util.hpp"
#include "soty/io/dataset.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"
#include "soty/io/model_file.hpp"

namespace soty::io {
namespace {

using testing::SampleLog;
using soty::test::TempDir;

bool HaveH5py() {
  static const bool have = [] {
    return soty::test::RunPython("import h5py, numpy").code == 0;
  }();
  return have;
}

// Runs a Python script with h5py on `file`; returns its "key=value" lines.
std::map<std::string, std::string> PythonValues(const std::string& script,
                                                const std::string& file) {
  const soty::test::RunResult r = soty::test::RunPython(script, "'" + file + "'");
  EXPECT_EQ(r.code, 0) << r.all();
  std::map<std::string, std::string> out;
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) out[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return out;
}

std::string Repr(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

TEST(H5py, ReadsGameLog) {
  if (!HaveH5py()) GTEST_SKIP() << SOTY_PYTHON << " has no h5py";
  TempDir dir;
  const GameLog log = SampleLog(1500);
  testing::WriteLog(dir.Path("g.h5"), log);
  const auto out = PythonValues(R"(
import sys, h5py
with h5py.File(sys.argv[1], 'r') as f:
    print('format=%s' % f.attrs['format'])
    print('version=%d' % f.attrs['version'])
    print('uuid=%s' % f.attrs['uuid'])
    print('team_names=%s' % ','.join(f.attrs['team_names']))
    print('team_sides=%s' % ','.join(str(int(s)) for s in f.attrs['team_sides']))
    print('field_length=%.17g' % f.attrs['field_length'])
    print('time=%s' % (f['time'].shape,))
    print('ball=%s' % (f['ball'].shape,))
    print('robots=%s' % (f['robots'].shape,))
    print('action=%s %s' % (f['action'].shape, f['action'].dtype))
    print('robot_team=%s' % list(f['robot_team'][:]))
    print('heading=%.17g' % f['robots'][777, 1, 2])
    print('ball_y=%.17g' % f['ball'][1234, 1])
    ev = f['events'][:]
    print('events=%d %s' % (len(ev), ','.join(ev.dtype.names)))
    print('goal=%d %d %d' % (ev['frame'][1], ev['kind'][1], ev['team'][1]))
)",
                             dir.Path("g.h5"));
  EXPECT_EQ(out.at("format"), "soty.gamelog");
  EXPECT_EQ(out.at("version"), "2");
  EXPECT_EQ(out.at("uuid"), log.header.uuid);
  EXPECT_EQ(out.at("team_names"), "R,O");
  EXPECT_EQ(out.at("team_sides"), "-1,1");
  EXPECT_EQ(out.at("field_length"), Repr(1.30));
  EXPECT_EQ(out.at("time"), "(1500,)");
  EXPECT_EQ(out.at("ball"), "(1500, 2)");
  EXPECT_EQ(out.at("robots"), "(1500, 2, 3)");
  EXPECT_EQ(out.at("action"), "(1500, 2) int8");
  EXPECT_EQ(out.at("robot_team"), "[0, 1]");
  EXPECT_EQ(out.at("heading"), Repr(log.robot(777, 1).heading));
  EXPECT_EQ(out.at("ball_y"), Repr(log.ball[1234].y));
  EXPECT_EQ(out.at("events"), "4 frame,kind,team");
  EXPECT_EQ(out.at("goal"), "750 1 1");
}

TEST(H5py, ReadsLabels) {
  if (!HaveH5py()) GTEST_SKIP() << SOTY_PYTHON << " has no h5py";
  TempDir dir;
  LabelSet l;
  l.uuid = "u";
  l.log_uuid = "log";
  l.log_num_frames = 100;
  l.intervals = {{3, 9, LabelClass::kSweepBall, "ana", 5.5}, {20, 30, LabelClass::kBlock, "bo", 6}};
  WriteLabels(dir.Path("g.labels.h5"), l);
  const auto out = PythonValues(R"(
import sys, h5py
with h5py.File(sys.argv[1], 'r') as f:
    print('log_uuid=%s' % f.attrs['log_uuid'])
    print('start=%s' % list(int(v) for v in f['start_frame'][:]))
    print('end=%s' % list(int(v) for v in f['end_frame'][:]))
    print('class=%s %s' % (list(int(v) for v in f['class'][:]), f['class'].dtype))
    print('annotator=%s' % ','.join(f['annotator'].asstr()[:]))
)",
                             dir.Path("g.labels.h5"));
  EXPECT_EQ(out.at("log_uuid"), "log");
  EXPECT_EQ(out.at("start"), "[3, 20]");
  EXPECT_EQ(out.at("end"), "[9, 30]");
  EXPECT_EQ(out.at("class"), "[1, 2] int8");
  EXPECT_EQ(out.at("annotator"), "ana,bo");
}

TEST(H5py, ReadsDataset) {
  if (!HaveH5py()) GTEST_SKIP() << SOTY_PYTHON << " has no h5py";
  TempDir dir;
  Dataset d;
  d.feature_names.assign(kSituationNames.begin(), kSituationNames.end());
  d.sources = {"log-a", "log-b"};
  for (int i = 0; i < 300; ++i) {
    SituationVector x;
    for (int j = 0; j < 10; ++j) x[j] = 0.01 * i - 0.1 * j;
    d.X.push_back(x);
    d.y.push_back(static_cast<LabelClass>(i % 3));
    d.source.push_back(i % 2);
    d.frame.push_back(i);
  }
  WriteDataset(dir.Path("d.h5"), d);
  const auto out = PythonValues(R"(
import sys, h5py
with h5py.File(sys.argv[1], 'r') as f:
    print('X=%s %s' % (f['X'].shape, f['X'].dtype))
    print('names=%s' % ','.join(f['X'].attrs['feature_names']))
    print('y=%s %s' % (f['y'].shape, f['y'].dtype))
    print('x=%.17g' % f['X'][123, 4])
    print('y123=%d' % f['y'][123])
    print('sources=%s' % ','.join(f['sources'].asstr()[:]))
)",
                             dir.Path("d.h5"));
  EXPECT_EQ(out.at("X"), "(300, 10) float64");
  EXPECT_EQ(out.at("names"), "theta_BR,theta_BO,D_BR,D_BO,D_BRG,D_IRG,D_BOG,D_IOG,V_B,V_O");
  EXPECT_EQ(out.at("y"), "(300,) int8");
  EXPECT_EQ(out.at("x"), Repr(d.X[123][4]));
  EXPECT_EQ(out.at("y123"), "0");
  EXPECT_EQ(out.at("sources"), "log-a,log-b");
}

TEST(H5py, ReadsModel) {
  if (!HaveH5py()) GTEST_SKIP() << SOTY_PYTHON << " has no h5py";
  TempDir dir;
  nn::Model m;
  m.net = nn::Mlp::Random({10, 12, 6, 2}, 2.0, 5);
  m.norm.mean.assign(10, 0.0);
  m.norm.scale.assign(10, 1.0);
  m.feature_names.assign(kSituationNames.begin(), kSituationNames.end());
  m.output_names = {"sweep_ball", "block"};
  WriteModel(dir.Path("m.h5"), m);
  // h5py recomputes the forward pass from the stored arrays alone.
  const auto out = PythonValues(R"(
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], 'r') as f:
    sizes = list(int(v) for v in f['layer_sizes'][:])
    print('sizes=%s' % sizes)
    print('w0=%s' % (f['layers/0/weights'].shape,))
    a = float(f.attrs['slope'])
    x = (np.linspace(-1, 1, 10) - f['normalizer/mean'][:]) / f['normalizer/scale'][:]
    for l in range(len(sizes) - 1):
        g = f['layers/%d' % l]
        x = 1.0 / (1.0 + np.exp(-a * (g['weights'][:] @ x + g['bias'][:])))
    print('out=%.17g,%.17g' % (x[0], x[1]))
)",
                             dir.Path("m.h5"));
  EXPECT_EQ(out.at("sizes"), "[10, 12, 6, 2]");
  EXPECT_EQ(out.at("w0"), "(12, 10)");
  std::vector<double> raw(10), y(2);
  for (int i = 0; i < 10; ++i) raw[i] = -1.0 + 2.0 * i / 9.0;
  m.Predict(raw, y);
  const std::string s = out.at("out");
  const double py0 = std::stod(s.substr(0, s.find(',')));
  const double py1 = std::stod(s.substr(s.find(',') + 1));
  EXPECT_NEAR(py0, y[0], 1e-9 * std::max(1.0, std::abs(y[0])));
  EXPECT_NEAR(py1, y[1], 1e-9 * std::max(1.0, std::abs(y[1])));
}

}  // namespace
}  // namespace soty::io
