// cagex: the command line of Cage Explorer. Thin: subcommands register
// themselves (command.h); the work is in lib/.
#include <exception>
#include <iostream>

#include "cagex/mesh/error.h"
#include "cagex/mesh/memory.h"
#include "cagex/vtk/formats.h"
#include "cagex/pipeline/run_info.h"
#include "cagex_git_commit.h"  // CAGEX_GIT_COMMIT, generated at build time
#include "command.h"

int main(int argc, char** argv) {
  // Large meshes: fewer, cheaper first-touch page faults (cagex/mesh/memory.h).
  cagex::prefer_huge_pages();
  cagex::vtk::register_formats();  // .vtp
  CLI::App app{"cagex: shape exploration of heterogeneous 3D models with cages"};
  app.require_subcommand(1);
  app.set_version_flag("--version",
                       std::string("cagex ") + cagex::program_version() + " (git " CAGEX_GIT_COMMIT ")");
  cagex::cli::setup_all_commands(app);
  // Exit codes (README, "Exit codes"): 0 done; 2 bad input (a file, an
  // option, a project value); 3 a stage failed (numerical failure, a cage
  // that cannot be built, no display for rendering); 4 the outputs could
  // not be written; 130 interrupted. Every error is one line on stderr.
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "cagex: error: " << e.what() << " (see cagex --help)\n";
    return 2;
  } catch (const cagex::Error& e) {
    std::cerr << "cagex: error: " << e.what() << "\n";
    return cagex::cli::exit_code(e.kind());
  } catch (const std::bad_alloc&) {
    std::cerr << "cagex: error: out of memory\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "cagex: error: " << e.what() << "\n";
    return 3;
  }
  return cagex::cli::exit_code_set();
}
