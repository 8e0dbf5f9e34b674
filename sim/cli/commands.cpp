#include <exception>
#include <iostream>

#include "commands.hpp"
#include "histvs/error.hpp"

namespace histvs::cli {

void addAllCommands(CLI::App& app, Run& run) {
  app.require_subcommand(1);
  addServoCommand(app, run);
  addStudyCommand(app, run);
  addFidelityCommand(app, run);
  addOcclusionFidelityCommand(app, run);
  addRenderCommand(app, run);
  addReplayCommand(app, run);
}

int runCommandLine(int argc, const char* const* argv) {
  CLI::App app{"histvs: direct visual servoing from multiple intensity histograms"};
  app.set_version_flag("--version", "histvs " HISTVS_VERSION);
  Run run;
  addAllCommands(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    return run ? run() : 2;
  } catch (const InvalidArgument& e) {
    std::cerr << "histvs: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "histvs: failure: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace histvs::cli
