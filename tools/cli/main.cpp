// rfekit command-line entry point; everything else lives in the rfekit::cli library.
#include <string>
#include <vector>

#include "tools/cli/cli.h"
#include "tools/io/output.h"

int main(int argc, char** argv) {
  rfekit::io::InstallInterruptHandlers();
  std::vector<std::string> args(argv + 1, argv + argc);
  return rfekit::cli::RunCli(args);
}
