// rfekit command-line entry point; everything else lives in the rfekit_tools library.
#include <string>
#include <vector>

#include "tools/cli.h"
#include "tools/output.h"

int main(int argc, char** argv) {
  rfekit::tools::InstallInterruptHandlers();
  std::vector<std::string> args(argv + 1, argv + argc);
  return rfekit::tools::RunCli(args);
}
