// The --keys script parser (label::ParseScriptLine), each key then applied to a labelling
// session over a 600-frame log, as soty-label --keys does.
// soty-modules: label
#include <string>
#include <string_view>

#include "fuzz_util.hpp"
#include "soty/label/keys.hpp"
#include "soty/label/session.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return soty::fuzz::Run(data, size, [](std::span<const std::uint8_t> bytes) {
    soty::io::LabelSet labels;
    labels.uuid = "fuzz";
    labels.log_uuid = "fuzz-log";
    labels.log_num_frames = 600;
    soty::label::SessionOptions options;
    options.clock = [] { return 0.0; };
    soty::label::Session session(600, 1.0 / 60.0, labels, options);
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    long line_no = 0;
    for (std::size_t start = 0; start <= text.size();) {
      std::size_t end = text.find('\n', start);
      if (end == std::string_view::npos) end = text.size();
      const soty::label::ScriptLine s = soty::label::ParseScriptLine(
          std::string(text.substr(start, end - start)), "keys.txt", ++line_no);
      if (s.kind == soty::label::ScriptLine::kKey && session.Apply(s.key).quit) return;
      if (s.kind != soty::label::ScriptLine::kSkip) session.Advance(1.0 / 60.0);
      start = end + 1;
    }
  });
}
