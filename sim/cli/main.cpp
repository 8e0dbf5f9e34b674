// histvs: closed-loop servo runs, renders and studies from the command line.
#include "commands.hpp"

int main(int argc, char** argv) { return histvs::cli::runCommandLine(argc, argv); }
