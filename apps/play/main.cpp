// soty-play: placeholder main; the play issue gives it its subcommands.
#include "common/app_main.hpp"

int main(int argc, char** argv) {
  CLI::App app{"soty-play"};
  app.require_subcommand(0, 1);
  return soty::app::Main(app, argc, argv, [] { return 0; });
}
