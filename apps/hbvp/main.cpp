// hbvp: path planning with BVP potential fields solved by multigrid.
// Exit codes: 0 success, 1 planning failed (e.g. a start is unreachable), 2 bad usage or input.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include "commands.hpp"
#include "hbvp/error.hpp"
#include "hbvp/version.hpp"

namespace {

int fail(const std::string& message) {
  std::string line = message;
  for (char& ch : line) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  std::fprintf(stderr, "hbvp: error: %s\n", line.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hbvp: robot path planning with BVP potential fields solved by multigrid"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hbvp " + std::string(hbvp::version()));
  hbvp::cli::Action run;
  hbvp::cli::addInfoCommand(app, run);
  hbvp::cli::addPlanCommand(app, run);
  hbvp::cli::addCheckCommand(app, run);
  hbvp::cli::addScenCommand(app, run);
  hbvp::cli::addReplanCommand(app, run);
  hbvp::cli::addExploreCommand(app, run);
  hbvp::cli::addServeCommand(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(std::string(e.what()) + " (see --help)");
  }
  try {
    return run ? run() : 0;
  } catch (const hbvp::InputError& e) {
    return fail(e.what());
  } catch (const std::bad_alloc&) {
    return fail("out of memory");
  } catch (const std::exception& e) {
    std::string line = e.what();
    std::fprintf(stderr, "hbvp: error: %s\n", line.c_str());
    return 1;
  }
}
