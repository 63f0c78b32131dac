// cagex: the command line of Cage Explorer. Thin: subcommands register
// themselves (command.h); the work is in lib/.
#include <exception>
#include <iostream>

#include "cagex/error.h"
#include "cagex/memory.h"
#include "command.h"

int main(int argc, char** argv) {
  // Large meshes: fewer, cheaper first-touch page faults (cagex/memory.h).
  cagex::prefer_huge_pages();
  CLI::App app{"cagex: shape exploration of heterogeneous 3D models with cages"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cagex 0.1.0");
  cagex::cli::setup_all_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const cagex::Error& e) {
    std::cerr << "cagex: error: " << e.what() << "\n";
    return e.kind() == cagex::ErrorKind::Cancelled ? 130 : 2;
  } catch (const std::exception& e) {
    std::cerr << "cagex: error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
