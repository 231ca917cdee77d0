#pragma once
// soty-label export: a log's labels as CSV (included by apps/label/main.cpp only).
#include <string>

#include "common/app_main.hpp"
#include "soty/core/log.hpp"
#include "soty/label/tool.hpp"

namespace soty::labelapp {

inline CLI::App* AddExport(CLI::App* app, soty::label::ExportOptions& exporting) {
  CLI::App* export_cmd = app->add_subcommand("export", "Write a log's labels as CSV");
  export_cmd->add_option("log", exporting.log_path, "Game log GAME.h5")->required();
  export_cmd
      ->add_option("--csv", exporting.csv_path,
                   "Output CSV (header class,start_frame,end_frame,...)")
      ->required()
      ->type_name("FILE");
  export_cmd->add_flag("--overwrite", exporting.overwrite, "Replace an existing --csv file");
  export_cmd->add_flag("--per-frame", exporting.per_frame,
                       "One row per frame: frame,time,class,labelled");
  return export_cmd;
}

inline int RunExport(const soty::label::ExportOptions& exporting) {
  const auto rows = soty::label::ExportLabelsCsv(exporting);
  soty::LogInfo("wrote " + std::to_string(rows) + " rows to " + exporting.csv_path);
  return soty::app::kExitOk;
}

}  // namespace soty::labelapp
