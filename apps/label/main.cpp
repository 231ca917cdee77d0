// soty-label: placeholder main; the label issue gives it its subcommands.
#include "common/app_main.hpp"

int main(int argc, char** argv) {
  CLI::App app{"soty-label"};
  app.require_subcommand(0, 1);
  return soty::app::Main(app, argc, argv, [] { return 0; });
}
