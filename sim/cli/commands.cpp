#include "commands.hpp"

#include <exception>
#include <iostream>
#include <new>
#include <opencv2/core.hpp>

#include "histvs/error.hpp"
#include "histvs_sim/files/resource_error.hpp"
#include "histvs_sim/raycast/embree_error.hpp"

namespace histvs::cli {

namespace {

const char* const kOutOfMemory =
    "Out of memory: the machine could not allocate what the command asked for; ask for less (a smaller "
    "--image-size, --supersampling or scene, fewer --threads).";

}  // namespace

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
  // Bad input and what the machine refused (a file that cannot be written,
  // memory that cannot be had) are errors with a sentence; any other
  // exception is a failure of histvs itself.
  try {
    return run ? run() : 2;
  } catch (const InvalidArgument& e) {
    std::cerr << "histvs: error: " << e.what() << "\n";
    return 2;
  } catch (const sim::ResourceError& e) {
    std::cerr << "histvs: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "histvs: error: " << kOutOfMemory << "\n";
    return 2;
  } catch (const cv::Exception& e) {
    if (e.code != cv::Error::StsNoMem) {
      std::cerr << "histvs: failure: " << e.what() << "\n";
      return 2;
    }
    std::cerr << "histvs: error: " << kOutOfMemory << " (OpenCV: " << e.err << ")\n";
    return 2;
  } catch (const sim::EmbreeError& e) {
    if (!e.outOfMemory()) {
      std::cerr << "histvs: failure: " << e.what() << "\n";
      return 2;
    }
    std::cerr << "histvs: error: " << kOutOfMemory << " (" << e.what() << ")\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "histvs: failure: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace histvs::cli
