#include "soty/io/model_file.hpp"

#include <cmath>
#include <vector>

#include "io/common.hpp"
#include "soty/core/error.hpp"
#include "io/hdf5.hpp"
#include "soty/core/hash.hpp"
#include "soty/io/files.hpp"

namespace soty::io {
namespace {

std::string LayerPath(int l) { return "layers/" + std::to_string(l); }

void RequirePositiveFinite(const std::string& file, const std::string& field, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw DataError(file, field, "must be a positive finite number, not " + std::to_string(v));
  }
}

// Everything but the weights, which the Mlp already holds in the right shapes.
void ValidateModelFields(const nn::Model& m, const std::string& file) {
  const int in = m.net.num_inputs();
  const int out = m.net.num_outputs();
  RequirePositiveFinite(file, "/@slope", m.net.slope());
  if (!std::isfinite(m.threshold) || m.threshold <= 0.0 || m.threshold >= 1.0) {
    throw DataError(file, "/@threshold",
                    "must lie in (0, 1), not " + std::to_string(m.threshold));
  }
  if (m.norm.mean.size() != static_cast<std::size_t>(in)) {
    throw DataError(file, "/normalizer/mean",
                    "has " + std::to_string(m.norm.mean.size()) + " values for " +
                        std::to_string(in) + " inputs");
  }
  if (m.norm.scale.size() != static_cast<std::size_t>(in)) {
    throw DataError(file, "/normalizer/scale",
                    "has " + std::to_string(m.norm.scale.size()) + " values for " +
                        std::to_string(in) + " inputs");
  }
  detail::RequireFinite(file, "/normalizer/mean", m.norm.mean);
  for (std::size_t i = 0; i < m.norm.scale.size(); ++i) {
    RequirePositiveFinite(file, "/normalizer/scale element " + std::to_string(i),
                          m.norm.scale[i]);
  }
  if (m.feature_names.size() != static_cast<std::size_t>(in)) {
    throw DataError(file, "/@feature_names",
                    "has " + std::to_string(m.feature_names.size()) + " names for " +
                        std::to_string(in) + " inputs");
  }
  if (m.output_names.size() != static_cast<std::size_t>(out)) {
    throw DataError(file, "/@output_names",
                    "has " + std::to_string(m.output_names.size()) + " names for " +
                        std::to_string(out) + " outputs");
  }
  const nn::TrainingInfo& t = m.training;
  if (t.epochs < 0) throw DataError(file, "/training@epochs", "is negative");
  detail::RequireFinite(file, "/training@final_loss", t.final_loss);
  if (!(t.val_accuracy >= 0.0 && t.val_accuracy <= 1.0)) {
    throw DataError(file, "/training@val_accuracy",
                    "must lie in [0, 1], not " + std::to_string(t.val_accuracy));
  }
  if (t.loss != "mse" && t.loss != "cross_entropy") {
    throw DataError(file, "/training@loss", "is '" + t.loss + "', expected mse or cross_entropy");
  }
  detail::RequireFinite(file, "/training@learning_rate", t.learning_rate);
  detail::RequireFinite(file, "/training@momentum", t.momentum);
  if (t.batch_size < 1) {
    throw DataError(file, "/training@batch_size",
                    "must be >= 1, not " + std::to_string(t.batch_size));
  }
}

std::vector<double> RowMajor(const Eigen::MatrixXd& m) {
  std::vector<double> v(static_cast<std::size_t>(m.size()));
  std::size_t i = 0;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) v[i++] = m(r, c);
  }
  return v;
}

std::string ModelUuid(const nn::Model& m) {
  Hasher h;
  h.Values<int>(m.net.layer_sizes());
  h.Value(m.net.slope());
  for (int l = 0; l < m.net.num_weight_layers(); ++l) {
    h.Values<double>(RowMajor(m.net.GetWeights(l)));
    const Eigen::VectorXd b = m.net.GetBias(l);
    h.Values<double>(std::span<const double>(b.data(), static_cast<std::size_t>(b.size())));
  }
  h.Values<double>(m.norm.mean);
  h.Values<double>(m.norm.scale);
  for (const std::string& s : m.feature_names) h.Str(s);
  for (const std::string& s : m.output_names) h.Str(s);
  h.Value(m.threshold);
  h.Str(m.training.dataset_uuid);
  h.Value(m.training.seed);
  h.Value(m.training.epochs);
  return detail::ContentUuid(kModelFormat, h.value());
}

}  // namespace

void WriteModel(const std::string& path, const nn::Model& model) {
  ValidateModelFields(model, path);
  const int layers = model.net.num_weight_layers();
  const std::vector<int>& sizes = model.net.layer_sizes();
  for (int l = 0; l < layers; ++l) {
    const std::string field = "/" + LayerPath(l);
    const Eigen::MatrixXd w = model.net.GetWeights(l);
    const Eigen::VectorXd b = model.net.GetBias(l);
    if (w.rows() != sizes[l + 1] || w.cols() != sizes[l] || b.size() != sizes[l + 1]) {
      throw DataError(path, field, "weights do not match the layer sizes");
    }
    if (!w.allFinite()) throw DataError(path, field + "/weights", "not finite");
    if (!b.allFinite()) throw DataError(path, field + "/bias", "not finite");
  }
  const std::string uuid = model.uuid.empty() ? ModelUuid(model) : model.uuid;

  WriteFileAtomically(path, [&](const std::string& tmp) {
    h5::File f = h5::File::Create(tmp, {.overwrite = true});
    const h5::Object& root = f.root();
    detail::WriteFormat(root, kModelFormat, kModelVersion);
    root.WriteAttribute("uuid", uuid);
    root.WriteAttribute("slope", model.net.slope());
    root.WriteAttribute("threshold", model.threshold);
    root.WriteAttribute("activation", "sigmoid: phi(v) = 1 / (1 + exp(-slope * v))");
    root.WriteStringsAttribute("feature_names", model.feature_names);
    root.WriteStringsAttribute("output_names", model.output_names);
    std::vector<std::int32_t> sizes32(sizes.begin(), sizes.end());
    root.WriteDataset<std::int32_t>("layer_sizes", sizes32, {sizes32.size()})
        .WriteAttribute("description", "neurons per layer, inputs first");
    {
      h5::Object group = root.CreateGroup("layers");
      for (int l = 0; l < layers; ++l) {
        h5::Object g = group.CreateGroup(std::to_string(l));
        const Eigen::MatrixXd w = model.net.GetWeights(l);
        const Eigen::VectorXd b = model.net.GetBias(l);
        const std::vector<double> wv = RowMajor(w);
        const hsize_t rows = static_cast<hsize_t>(w.rows()), cols = static_cast<hsize_t>(w.cols());
        g.WriteDataset<double>("weights", wv, {rows, cols})
            .WriteAttribute("description", "shape [out, in]: v = weights * x + bias");
        g.WriteDataset<double>(
            "bias", std::span<const double>(b.data(), static_cast<std::size_t>(b.size())),
            {static_cast<hsize_t>(b.size())});
      }
    }
    {
      h5::Object g = root.CreateGroup("normalizer");
      g.WriteAttribute("description", "x_normalised = (x_raw - mean) / scale, per input");
      const hsize_t in = model.norm.mean.size();
      g.WriteDataset<double>("mean", model.norm.mean, {in});
      g.WriteDataset<double>("scale", model.norm.scale, {in});
    }
    {
      h5::Object g = root.CreateGroup("training");
      const nn::TrainingInfo& t = model.training;
      g.WriteAttribute("dataset_uuid", t.dataset_uuid);
      g.WriteAttribute<std::int32_t>("epochs", t.epochs);
      g.WriteAttribute("final_loss", t.final_loss);
      g.WriteAttribute("val_accuracy", t.val_accuracy);
      g.WriteAttribute<std::uint64_t>("seed", t.seed);
      g.WriteAttribute("loss", t.loss);
      g.WriteAttribute("learning_rate", t.learning_rate);
      g.WriteAttribute("momentum", t.momentum);
      g.WriteAttribute<std::int32_t>("batch_size", t.batch_size);
      g.WriteAttribute("soty_version", t.soty_version);
    }
    f.Close();
  });
}

namespace {

nn::Model ReadModelFrom(const h5::File& f) {
  const std::string& path = f.path();
  const h5::Object& root = f.root();
  detail::CheckFormat(root, kModelFormat, kModelVersion);
  nn::Model m;
  m.uuid = root.ReadStringAttribute("uuid");
  if (m.uuid.empty()) throw DataError(path, "/@uuid", "is empty");
  const double slope = root.ReadAttribute<double>("slope");
  RequirePositiveFinite(path, "/@slope", slope);
  m.threshold = root.ReadAttribute<double>("threshold");
  m.feature_names = root.ReadStringsAttribute("feature_names");
  m.output_names = root.ReadStringsAttribute("output_names");

  const std::vector<std::int32_t> sizes32 = root.ReadDataset<std::int32_t>("layer_sizes", {-1});
  if (sizes32.size() < 2) {
    throw DataError(path, "/layer_sizes",
                    "needs at least 2 layers, has " + std::to_string(sizes32.size()));
  }
  for (std::size_t i = 0; i < sizes32.size(); ++i) {
    if (sizes32[i] < 1 || sizes32[i] > 100000) {
      throw DataError(path, "/layer_sizes",
                      "layer " + std::to_string(i) + " has " + std::to_string(sizes32[i]) +
                          " neurons");
    }
  }
  const std::vector<int> sizes(sizes32.begin(), sizes32.end());
  const int layers = static_cast<int>(sizes.size()) - 1;
  const h5::Object group = root.Open("layers");
  if (group.Has(std::to_string(layers))) {
    throw DataError(path, "/" + LayerPath(layers),
                    "more weight layers than /layer_sizes has (" + std::to_string(layers) + ")");
  }
  m.net = nn::Mlp(sizes, slope);
  for (int l = 0; l < layers; ++l) {
    const h5::Object g = group.Open(std::to_string(l));
    std::vector<hsize_t> dims;
    const std::vector<double> w = g.ReadDataset<double>("weights", {-1, -1}, &dims);
    if (dims[0] != static_cast<hsize_t>(sizes[l + 1]) ||
        dims[1] != static_cast<hsize_t>(sizes[l])) {
      throw DataError(path, g.ChildPath("weights"),
                      "shape [" + std::to_string(dims[0]) + ", " + std::to_string(dims[1]) +
                          "] does not match the layer sizes [" + std::to_string(sizes[l + 1]) +
                          ", " + std::to_string(sizes[l]) + "] (out x in)");
    }
    detail::RequireFinite(path, g.ChildPath("weights"), w);
    const std::vector<double> b = g.ReadDataset<double>("bias", {-1}, &dims);
    if (dims[0] != static_cast<hsize_t>(sizes[l + 1])) {
      throw DataError(path, g.ChildPath("bias"),
                      "has " + std::to_string(dims[0]) + " values, but layer " +
                          std::to_string(l + 1) + " has " + std::to_string(sizes[l + 1]) +
                          " neurons");
    }
    detail::RequireFinite(path, g.ChildPath("bias"), b);
    Eigen::MatrixXd wm(sizes[l + 1], sizes[l]);
    for (Eigen::Index r = 0; r < wm.rows(); ++r) {
      for (Eigen::Index c = 0; c < wm.cols(); ++c) {
        wm(r, c) = w[static_cast<std::size_t>(r * wm.cols() + c)];
      }
    }
    m.net.SetWeights(l, wm);
    m.net.SetBias(l, Eigen::Map<const Eigen::VectorXd>(b.data(), sizes[l + 1]));
  }
  const h5::Object norm = root.Open("normalizer");
  m.norm.mean = norm.ReadDataset<double>("mean", {-1});
  m.norm.scale = norm.ReadDataset<double>("scale", {-1});

  const h5::Object tr = root.Open("training");
  nn::TrainingInfo& t = m.training;
  t.dataset_uuid = tr.ReadStringAttribute("dataset_uuid");
  t.epochs = tr.ReadAttribute<std::int32_t>("epochs");
  t.final_loss = tr.ReadAttribute<double>("final_loss");
  t.val_accuracy = tr.ReadAttribute<double>("val_accuracy");
  t.seed = tr.ReadAttribute<std::uint64_t>("seed");
  t.loss = tr.ReadStringAttribute("loss");
  t.learning_rate = tr.ReadAttribute<double>("learning_rate");
  t.momentum = tr.ReadAttribute<double>("momentum");
  t.batch_size = tr.ReadAttribute<std::int32_t>("batch_size");
  t.soty_version = tr.ReadStringAttribute("soty_version");
  ValidateModelFields(m, path);
  return m;
}

}  // namespace

nn::Model ReadModel(const std::string& path) {
  return ReadModelFrom(h5::File::OpenRead(path, false, "model"));
}

nn::Model ReadModelImage(std::span<const std::uint8_t> image, const std::string& name) {
  return ReadModelFrom(h5::File::OpenImage(image, name));
}

}  // namespace soty::io
