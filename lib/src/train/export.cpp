#include "soty/train/export.hpp"

#include <cctype>
#include <cstdio>
#include <sstream>

#include "soty/core/error.hpp"
#include "soty/core/version.hpp"
#include "soty/io/files.hpp"

namespace soty::train {
namespace {

std::string D(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  // Keep it a floating literal in C ("1" -> "1.0"), so no integer arithmetic sneaks in.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// Text safe inside a C block comment.
std::string CommentSafe(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '*' && i + 1 < s.size() && s[i + 1] == '/') {
      out += "* ";
      continue;
    }
    if (c == '\n' || c == '\r') {
      out += ' ';
      continue;
    }
    out += (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) ? '?' : c;
  }
  return out;
}

std::string Upper(const std::string& s) {
  std::string u = s;
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

}  // namespace

bool ExportOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (prefix.empty()) return fail("`name` must not be empty");
  if (prefix.size() > 40) return fail("`name` must be at most 40 characters");
  if (!(std::isalpha(static_cast<unsigned char>(prefix[0])) || prefix[0] == '_'))
    return fail("`name` '" + prefix + "' must start with a letter or '_' (a C identifier)");
  for (char c : prefix)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return fail("`name` '" + prefix + "' may hold only letters, digits and '_' (a C identifier)");
  return true;
}

std::string ExportCHeader(const nn::Model& model, const ExportOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  const std::string& p = options.prefix;
  const std::string P = Upper(p);
  const nn::Mlp& net = model.net;
  const std::vector<int>& sizes = net.layer_sizes();
  const int n_in = net.num_inputs(), n_out = net.num_outputs();
  const int layers = net.num_weight_layers();
  if (model.norm.mean.size() != static_cast<std::size_t>(n_in) ||
      model.norm.scale.size() != static_cast<std::size_t>(n_in))
    throw DataError("model", "norm", "normalisation does not match the number of inputs");

  std::ostringstream h;
  h << "/* " << p << ".h: a trained soty intervention model, exported by soty-train export\n"
    << " * (soty " << kVersion << "). Dependency-free C89/C99/C++: needs only <math.h>.\n"
    << " *\n"
    << " * model uuid:   " << CommentSafe(model.uuid) << "\n"
    << " * dataset uuid: " << CommentSafe(model.training.dataset_uuid) << "\n"
    << " * layers:      ";
  for (int s : sizes) h << " " << s;
  h << " (sigmoid 1 / (1 + exp(-slope * v)) on every layer, slope " << D(net.slope()) << ")\n"
    << " * inputs (raw, SI units: rad, m, m/s):";
  for (const auto& f : model.feature_names) h << " " << CommentSafe(f);
  h << "\n * outputs:";
  for (const auto& o : model.output_names) h << " " << CommentSafe(o);
  h << "\n * decision: the index of the largest output if it reaches " << P << "_THRESHOLD ("
    << D(model.threshold) << "), else -1 (no intervention).\n"
    << " *\n"
    << " * " << p << "_predict(in, out): in[i] is normalised as (in[i] - " << p << "_mean[i]) / "
    << p << "_scale[i],\n"
    << " * then each layer computes out = sigmoid(W x + b) with W stored row-major [out][in].\n"
    << " */\n"
    << "#ifndef " << P << "_H\n#define " << P << "_H\n\n#include <math.h>\n\n"
    << "#if defined(__GNUC__) || defined(__clang__)\n#define " << P
    << "_UNUSED __attribute__((unused))\n#else\n#define " << P << "_UNUSED\n#endif\n\n"
    << "#define " << P << "_NUM_INPUTS " << n_in << "\n"
    << "#define " << P << "_NUM_OUTPUTS " << n_out << "\n"
    << "#define " << P << "_NUM_LAYERS " << layers << "\n"
    << "#define " << P << "_SLOPE " << D(net.slope()) << "\n"
    << "#define " << P << "_THRESHOLD " << D(model.threshold) << "\n\n";

  auto vec = [&](const std::string& name, const std::vector<double>& v) {
    h << "static const double " << p << "_" << name << "[" << v.size() << "] = {";
    for (std::size_t i = 0; i < v.size(); ++i) h << (i ? ", " : "") << D(v[i]);
    h << "};\n";
  };
  vec("mean", model.norm.mean);
  vec("scale", model.norm.scale);
  for (int l = 0; l < layers; ++l) {
    const Eigen::MatrixXd w = net.GetWeights(l);
    const Eigen::VectorXd b = net.GetBias(l);
    h << "static const double " << p << "_w" << l << "[" << w.rows() << "][" << w.cols()
      << "] = {\n";
    for (Eigen::Index r = 0; r < w.rows(); ++r) {
      h << "  {";
      for (Eigen::Index c = 0; c < w.cols(); ++c) h << (c ? ", " : "") << D(w(r, c));
      h << "}" << (r + 1 < w.rows() ? "," : "") << "\n";
    }
    h << "};\n";
    h << "static const double " << p << "_b" << l << "[" << b.size() << "] = {";
    for (Eigen::Index r = 0; r < b.size(); ++r) h << (r ? ", " : "") << D(b(r));
    h << "};\n";
  }

  h << "\n/* Raw situation variables in[" << n_in << "] -> outputs out[" << n_out
    << "] in [0, 1]. */\n"
    << "static " << P << "_UNUSED void " << p << "_predict(const double in[" << n_in
    << "], double out[" << n_out << "]) {\n";
  for (int l = 0; l < layers; ++l)
    h << "  double x" << l << "[" << sizes[static_cast<std::size_t>(l)] << "];\n";
  h << "  int i, j;\n"
    << "  for (i = 0; i < " << n_in << "; ++i) x0[i] = (in[i] - " << p << "_mean[i]) / " << p
    << "_scale[i];\n";
  for (int l = 0; l < layers; ++l) {
    const int n_o = sizes[static_cast<std::size_t>(l + 1)];
    const int n_i = sizes[static_cast<std::size_t>(l)];
    const std::string dst = l + 1 == layers ? "out" : "x" + std::to_string(l + 1);
    h << "  for (i = 0; i < " << n_o << "; ++i) {\n"
      << "    double v = " << p << "_b" << l << "[i];\n"
      << "    for (j = 0; j < " << n_i << "; ++j) v += " << p << "_w" << l << "[i][j] * x" << l
      << "[j];\n"
      << "    " << dst << "[i] = 1.0 / (1.0 + exp(-" << P << "_SLOPE * v));\n"
      << "  }\n";
  }
  h << "}\n\n"
    << "/* Index of the largest output if it reaches the threshold, else -1. */\n"
    << "static " << P << "_UNUSED int " << p << "_decide_outputs(const double out[" << n_out
    << "]) {\n"
    << "  int i, best = 0;\n"
    << "  for (i = 1; i < " << n_out << "; ++i)\n"
    << "    if (out[i] > out[best]) best = i;\n"
    << "  return out[best] >= " << P << "_THRESHOLD ? best : -1;\n"
    << "}\n\n"
    << "/* Raw situation variables -> -1 (no intervention) or the index of the chosen output"
    << " (";
  for (std::size_t i = 0; i < model.output_names.size(); ++i)
    h << (i ? ", " : "") << i << " " << CommentSafe(model.output_names[i]);
  h << "). */\n"
    << "static " << P << "_UNUSED int " << p << "_decide(const double in[" << n_in << "]) {\n"
    << "  double out[" << n_out << "];\n"
    << "  " << p << "_predict(in, out);\n"
    << "  return " << p << "_decide_outputs(out);\n"
    << "}\n\n"
    << "#endif /* " << P << "_H */\n";
  return h.str();
}

void WriteCHeader(const std::string& path, const nn::Model& model, const ExportOptions& options) {
  io::WriteTextFileAtomically(path, ExportCHeader(model, options));
}

}  // namespace soty::train
