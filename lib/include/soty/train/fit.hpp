#pragma once
// Fitting the intervention model on a dataset (soty-train fit): targets by EncodeTarget, the
// nn trainer (backpropagation, momentum, validation split, early stop), and the training
// curve as CSV and PNG. See docs/training.md.
#include <span>
#include <string>

#include "soty/io/dataset.hpp"
#include "soty/nn/trainer.hpp"

namespace soty::train {

struct FitOptions {
  /// Trainer settings (layer sizes, slope, learning rate, momentum, epochs, batch, loss,
  /// validation split, patience, seed, threshold) with nn's documented defaults. The feature
  /// and output names and the dataset UUID are filled in by Fit.
  nn::TrainOptions train;
  /// Valid when train is, the first layer has 10 neurons (the situation variables) and the
  /// last 1 to kMaxClasses (Fit requires the dataset's number of classes: 2 for the paper's
  /// sweep_ball, block). Messages name the options (`learning_rate`; the app writes its flag,
  /// --lr).
  bool IsValid(std::string* why) const;
};

/// Trains on every row of the dataset (nn::Train splits off the validation part); the model's
/// output_names are the dataset's class set.
/// Throws UsageError on invalid options (a last layer that is not the set's size among them);
/// DataError naming `dataset_path` for an empty dataset,
/// one whose rows are all of one class (io::RequireRows) or bad rows; ComputationError when
/// training diverges (nn::Train).
nn::TrainResult Fit(const io::Dataset& dataset, const FitOptions& options,
                    const std::string& dataset_path = "");

/// MODEL.h5 -> MODEL.curve.csv / MODEL.curve.png (the extension of the model path is replaced).
std::string CurvePathFor(const std::string& model_path, const std::string& extension);

/// The curve as CSV: header "epoch,train_loss,val_loss,val_accuracy", one row per epoch
/// (NaN written as "nan" when there was no validation part). Throws DataError.
void WriteCurveCsv(const std::string& path, std::span<const nn::EpochRecord> history);
/// Loss (train and validation, left axis) and validation accuracy (right axis, 0..1) per
/// epoch, the kept epoch marked. Throws DataError.
void WriteCurvePng(const std::string& path, std::span<const nn::EpochRecord> history,
                   int best_epoch, const std::string& title);

}  // namespace soty::train
