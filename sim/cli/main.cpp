// histvs: closed-loop servo runs, renders and studies from the command line.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "histvs/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"histvs: direct visual servoing from multiple intensity histograms"};
  app.require_subcommand(1);
  histvs::cli::Run run;
  histvs::cli::addServoCommand(app, run);
  histvs::cli::addStudyCommand(app, run);
  histvs::cli::addFidelityCommand(app, run);
  histvs::cli::addRenderCommand(app, run);
  try {
    app.parse(argc, argv);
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
  } catch (const histvs::InvalidArgument& e) {
    std::cerr << "histvs: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "histvs: failure: " << e.what() << "\n";
    return 2;
  }
}
