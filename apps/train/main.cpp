// soty-train: datasets from labelled logs, fitting the intervention MLP, evaluating it, and
// exporting it as a C header. Flags -> options structs -> lib train. See docs/training.md.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/app_main.hpp"
#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/io/dataset.hpp"
#include "soty/io/files.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"
#include "soty/io/model_file.hpp"
#include "soty/nn/trainer.hpp"
#include "soty/rules/outputs.hpp"
#include "soty/rules/roles.hpp"
#include "soty/train/dataset.hpp"
#include "soty/train/evaluate.hpp"
#include "soty/train/export.hpp"
#include "soty/train/fit.hpp"

namespace {

using soty::UsageError;

void Require(bool ok, const std::string& why) {
  if (!ok) throw UsageError(why);
}

template <class Options>
void Validate(const Options& o) {
  std::string why;
  if (!o.IsValid(&why)) throw UsageError(why);
}

void Print(const std::string& s) {
  std::fputs(s.c_str(), stdout);
}

// "wrote OUT: N rows from L logs"; three a side, where /sources holds a log once for each
// labelled home robot, also how many robots' rows.
void PrintRowSources(const std::string& out, const soty::io::Dataset& ds) {
  std::vector<std::string> logs = ds.sources;
  std::sort(logs.begin(), logs.end());
  logs.erase(std::unique(logs.begin(), logs.end()), logs.end());
  std::printf("wrote %s: %zu rows from %zu logs", out.c_str(), ds.size(), logs.size());
  if (logs.size() != ds.sources.size())
    std::printf(" (%zu labelled home robots)", ds.sources.size());
  std::printf("\n");
}

int RunDataset(const std::vector<std::string>& logs, const std::string& out,
               const soty::train::DatasetOptions& options, bool overwrite) {
  Validate(options);
  std::vector<std::string> inputs = logs;
  for (const auto& l : logs) inputs.push_back(soty::io::LabelsPathFor(l));
  soty::io::CheckOutputFile(out, "--out", inputs, overwrite);
  // Three a side's labels files (GAME.robotK.labels.h5) are inputs too.
  const std::string labels_of = soty::rules::LogPathOfLabels(out);
  Require(labels_of.empty() || std::find(logs.begin(), logs.end(), labels_of) == logs.end(),
          "--out " + out + " is a labels file of the log " + labels_of + ", an input");
  const soty::io::Dataset ds = soty::train::BuildDatasetFromFiles(logs, options);
  soty::io::WriteDataset(out, ds);
  const auto c = soty::train::CountClasses(ds.y, ds.classes.size());
  PrintRowSources(out, ds);
  for (int v = 0; v <= ds.classes.size(); ++v) {
    const auto cls = static_cast<soty::LabelClass>(v);
    std::printf("  %-12s%8lld\n", std::string(ds.classes.Name(cls)).c_str(),
                static_cast<long long>(c[cls]));
  }
  return soty::app::kExitOk;
}

// `layers_given`: --layers was on the command line; without it the output layer follows the
// dataset's class set (10-12-6-k).
int RunFit(const std::string& dataset_path, const std::string& out, soty::train::FitOptions options,
           bool layers_given, bool overwrite) {
  Validate(options);
  const std::string csv = soty::train::CurvePathFor(out, ".csv");
  const std::string png = soty::train::CurvePathFor(out, ".png");
  const std::string inputs[] = {dataset_path};
  soty::io::CheckOutputFile(out, "--out", inputs, overwrite);
  soty::io::CheckOutputFile(csv, "--out (its curve)", inputs, overwrite);
  soty::io::CheckOutputFile(png, "--out (its curve)", inputs, overwrite);
  const soty::io::Dataset ds = soty::io::ReadDataset(dataset_path);
  const int k = ds.classes.size();
  if (!layers_given) options.train.layer_sizes.back() = k;
  Require(options.train.layer_sizes.back() == k,
          "--layers ends with " + std::to_string(options.train.layer_sizes.back()) + " but " +
              dataset_path + " has " + std::to_string(k) + " classes (" + ds.classes.Joined() +
              "): end it with " + std::to_string(k) + ", or leave --layers out");
  const soty::nn::TrainResult r = soty::train::Fit(ds, options, dataset_path);
  soty::io::WriteModel(out, r.model);
  soty::train::WriteCurveCsv(csv, r.history);
  soty::train::WriteCurvePng(png, r.history, r.best_epoch, "training curve: " + out);
  const auto& last = r.history.back();
  const auto& best = r.history[static_cast<std::size_t>(
      std::clamp<int>(r.best_epoch, 1, static_cast<int>(r.history.size())) - 1)];
  std::printf("trained on %lld rows, validated on %lld: %zu epochs%s, kept epoch %d\n", r.num_train,
              r.num_val, r.history.size(), r.stopped_early ? " (stopped early)" : "", r.best_epoch);
  std::printf("  final train loss %.6g; kept epoch: val loss %.6g, val accuracy %.4f\n",
              last.train_loss, best.val_loss, best.val_accuracy);
  std::printf("wrote %s, %s, %s\n", out.c_str(), csv.c_str(), png.c_str());
  return soty::app::kExitOk;
}

struct EvaluateArgs {
  std::string model;
  std::string dataset;
  std::string log;
  std::string plot;
  bool json = false;
  bool overwrite = false;
  soty::train::LogEvaluationOptions log_options;
};

int RunEvaluate(const EvaluateArgs& a) {
  Require(a.dataset.empty() != a.log.empty(),
          "evaluate takes either a DATASET or --log GAME.h5 (exactly one)");
  Require(a.plot.empty() || !a.log.empty(), "--plot needs --log GAME.h5");
  Require(a.plot.empty() || std::filesystem::path(a.plot).extension() == ".png",
          "--plot " + a.plot + ": the plot is a PNG, name it FILE.png");
  Validate(a.log_options);
  if (!a.plot.empty()) {
    const std::string inputs[] = {a.model, a.log, soty::io::LabelsPathFor(a.log)};
    soty::io::CheckOutputFile(a.plot, "--plot", inputs, a.overwrite);
  }
  const soty::nn::Model model = soty::io::ReadModel(a.model);
  if (!a.dataset.empty()) {
    const soty::io::Dataset ds = soty::io::ReadDataset(a.dataset);
    soty::io::RequireRows(ds, a.dataset);
    const auto e = soty::train::Evaluate(model, ds, a.model, a.dataset);
    Print(a.json
              ? soty::train::EvaluationToJson(e) + "\n"
              : "model " + a.model + " on " + a.dataset + "\n" + soty::train::FormatEvaluation(e));
    return soty::app::kExitOk;
  }
  const soty::io::GameLog log = soty::io::ReadGameLog(a.log);
  soty::io::RequireFrames(log, a.log);
  const std::string labels_path = soty::io::LabelsPathFor(a.log);
  std::optional<soty::io::LabelSet> labels;
  std::error_code ec;
  if (std::filesystem::is_regular_file(labels_path, ec))
    labels = soty::io::ReadLabels(labels_path, log.header.uuid);
  else
    soty::LogWarn(a.log + ": no labels file (" + labels_path + "); plotting outputs only");
  const auto e =
      soty::train::EvaluateLog(model, log, labels ? &*labels : nullptr, a.log_options, a.log);
  if (!a.plot.empty()) soty::train::WriteLogPlot(a.plot, e, "model " + a.model + " on " + a.log);
  if (a.json) {
    Print(soty::train::LogEvaluationToJson(e) + "\n");
  } else {
    std::printf("model %s on every frame of %s (%zu frames)\n", a.model.c_str(), a.log.c_str(),
                e.time.size());
    long long playable = 0;
    std::vector<long long> per_class(static_cast<std::size_t>(e.classes.size()) + 1, 0);
    for (std::size_t i = 0; i < e.time.size(); ++i) {
      if (!e.playable[i]) continue;
      ++playable;
      ++per_class[static_cast<std::size_t>(e.decided[i])];
    }
    std::string classes;
    for (int c = 0; c < e.classes.size(); ++c)
      classes += (c ? ", " : "") + std::string(e.classes.Name(soty::ClassAt(c))) + " " +
                 std::to_string(per_class[static_cast<std::size_t>(c) + 1]);
    std::printf("intervenes on %lld of %lld playable frames (%s)\n", playable - per_class[0],
                playable, classes.c_str());
    if (e.has_labels)
      Print("playable frames against the labels (unlabelled = none):\n" +
            soty::train::FormatEvaluation(e.frames));
    if (!a.plot.empty()) std::printf("wrote %s\n", a.plot.c_str());
  }
  return soty::app::kExitOk;
}

int RunExport(const std::string& model_path, const std::string& header,
              const soty::train::ExportOptions& options, bool overwrite) {
  Validate(options);
  const std::string inputs[] = {model_path};
  soty::io::CheckOutputFile(header, "--header", inputs, overwrite);
  // The player's rule: a model it cannot use is refused here too, not on the robot.
  const soty::nn::Model model = soty::io::ReadModel(model_path);
  soty::rules::CheckInterventionModel(model, model_path);
  soty::train::WriteCHeader(header, model, options);
  std::printf("wrote %s (%s_predict, %s_decide)\n", header.c_str(), options.prefix.c_str(),
              options.prefix.c_str());
  return soty::app::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"soty-train: datasets, fitting, evaluation and export of the intervention MLP"};
  app.require_subcommand(1);
  app.fallthrough();  // -q, -v after the subcommand too

  // dataset
  std::vector<std::string> logs;
  std::string dataset_out;
  soty::train::DatasetOptions dopt;
  bool keep_stoppages = false;
  auto* ds = app.add_subcommand(
      "dataset",
      "The ten situation variables (home robot's view) of every labelled frame, plus "
      "unlabelled frames sampled as none, into DATASET.h5");
  ds->add_option("logs", logs,
                 "Game logs GAME.h5 (each needs its GAME.labels.h5; three a side each labelled "
                 "home robot k besides the first has GAME.robotK.labels.h5: docs/training.md)")
      ->required();
  ds->add_option("--out", dataset_out, "Dataset file to write")->required();
  soty::app::AddEntry(ds, "--none-ratio", &dopt, "none_ratio");
  ds->add_option("--seed", dopt.seed, "Seed of the none sampling")
      ->check(soty::app::NonNegativeInteger())
      ->capture_default_str();
  bool dataset_overwrite = false;
  ds->add_flag("--overwrite", dataset_overwrite, "Replace an existing --out file");
  soty::app::AddEntry(ds, "--position-noise", &dopt, "position_noise",
                      "The logs' camera noise (std dev per axis): the still speed of the "
                      "situation variables follows it as the agent's does "
                      "(rules::NoiseAwareSituation)");
  soty::app::AddEntry(ds, "--vision-latency", &dopt.host_view, "vision_latency",
                      "Seconds the agent's camera frames were late in the logs' games "
                      "(soty-record --vision-latency): each row is the scene the agent acted on "
                      "in its frame, with that frame's label (rules::HostView)");
  ds->add_flag("--predict", dopt.host_view.predict,
               "The agent predicted forward (soty-record --predict): rows are moved forward "
               "as the agent's view was (rules::PredictScene)");
  soty::app::AddEntry(ds, "--link-latency", &dopt.host_view, "link_latency",
                      "With --predict: seconds the link took to deliver a command (the world's "
                      "command delay; 0 on mirosot96)");
  soty::app::AddEntry(ds, "--home-team", &dopt, "home_team");
  ds->add_flag("--keep-stoppages", keep_stoppages,
               "Also use frames in stoppages (goal to kick-off, placements, after the end)");

  // fit
  std::string fit_dataset, model_out, loss = "mse";
  soty::train::FitOptions fopt;
  auto& t = fopt.train;
  auto* fit = app.add_subcommand(
      "fit",
      "Train the 10-12-6-k sigmoid MLP by backpropagation (k: the dataset's classes, 2 for the "
      "paper's sweep_ball, block)");
  fit->add_option("dataset", fit_dataset, "DATASET.h5 from soty-train dataset")->required();
  fit->add_option("--out", model_out, "Model file to write (also MODEL.curve.csv/.png)")
      ->required();
  std::string layers = "10,12,6,2";
  auto* layers_flag = fit->add_option(
      "--layers", layers,
      "Neurons per layer, input first, comma-separated; the last is the dataset's number of "
      "classes (left out: 10,12,6 and that number)");
  layers_flag->type_name("N,N,...")
      ->check(soty::app::WholeNumberList(1, 10000))
      ->capture_default_str();
  soty::app::NameFlag("layer_sizes", "--layers");
  soty::app::AddEntry(fit, "--slope", &t, "slope");
  soty::app::AddEntry(fit, "--lr", &t, "learning_rate");
  soty::app::AddEntry(fit, "--momentum", &t, "momentum");
  soty::app::AddEntry(fit, "--epochs", &t, "epochs");
  soty::app::AddEntry(fit, "--batch", &t, "batch_size");
  fit->add_option("--loss", loss, "mse or cross_entropy")->capture_default_str();
  soty::app::AddEntry(fit, "--val-split", &t, "validation_fraction");
  soty::app::AddEntry(fit, "--patience", &t, "patience");
  soty::app::AddEntry(fit, "--weight-decay", &t, "weight_decay");
  fit->add_option("--seed", t.seed, "Seed of initialisation, split and shuffling")
      ->check(soty::app::NonNegativeInteger())
      ->capture_default_str();
  bool fit_overwrite = false;
  fit->add_flag("--overwrite", fit_overwrite,
                "Replace an existing --out model and its curve files");
  soty::app::AddEntry(fit, "--threshold", &t, "threshold");

  // evaluate
  EvaluateArgs ea;
  auto* ev = app.add_subcommand(
      "evaluate",
      "Metrics of a model on a dataset, or the model on every frame of a game log (--log)");
  ev->add_option("model", ea.model, "MODEL.h5")->required();
  ev->add_option("dataset", ea.dataset, "DATASET.h5 (omit with --log)");
  ev->add_option("--log", ea.log, "Apply the model to every frame of this game log");
  ev->add_option("--plot", ea.plot, "With --log: write outputs against labels as PNG");
  ev->add_flag("--json", ea.json, "Print one JSON object instead of the table");
  ev->add_flag("--overwrite", ea.overwrite, "Replace an existing --plot file");
  soty::app::AddEntry(ev, "--home-team", &ea.log_options, "home_team",
                      "With --log: team whose robot is R");

  // export
  std::string export_model, header;
  soty::train::ExportOptions xopt;
  auto* ex = app.add_subcommand("export", "Write the model as a dependency-free C header");
  ex->add_option("model", export_model, "MODEL.h5")->required();
  ex->add_option("--header", header, "C header to write")->required();
  ex->add_option("--name", xopt.prefix, "Prefix of every exported C name")->capture_default_str();
  bool export_overwrite = false;
  ex->add_flag("--overwrite", export_overwrite, "Replace an existing --header file");

  return soty::app::Main(app, argc, argv, [&] {
    if (ds->parsed()) {
      dopt.skip_stoppages = !keep_stoppages;
      return RunDataset(logs, dataset_out, dopt, dataset_overwrite);
    }
    if (fit->parsed()) {
      const auto l = soty::nn::LossFromName(loss);
      Require(l.has_value(), "--loss must be mse or cross_entropy, not '" + loss + "'");
      t.loss = *l;
      t.layer_sizes = soty::app::WholeNumbers("--layers", layers, 1, 10000);
      return RunFit(fit_dataset, model_out, fopt, layers_flag->count() > 0, fit_overwrite);
    }
    if (ev->parsed()) return RunEvaluate(ea);
    return RunExport(export_model, header, xopt, export_overwrite);
  });
}
