#include "tools/cli/cli.h"

#include <exception>
#include <iostream>

#include <boost/program_options/errors.hpp>

#include "rfekit/version.h"
#include "tools/cli/command_line.h"
#include "tools/io/input_error.h"

namespace rfekit::cli {

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"modes", "modal analysis of the boom clamped at its foot", RunModesCommand},
      {"simulate", "one simulation of the crane with a given drive", RunSimulateCommand},
      {"optimize", "the study: optimise the drive on the reduced model, verify on the full model",
       RunOptimizeCommand},
      {"verify", "replay a drive on the full RFE model", RunVerifyCommand},
      {"bench", "timing of the rigid, m = 3 and full models on the same work", RunBenchCommand},
      {"reduction", "model-reduction study: m = 0..K against the full RFE model",
       RunReductionCommand},
      {"map", "map of base functions: build one over a grid (threads, MPI), query it", RunMapCommand},
  };
  return commands;
}

UsageError::UsageError(const std::string& message)
    : std::runtime_error(io::PrintableText(message)) {}

std::vector<CommandSpec> AllCommandSpecs() {
  std::vector<CommandSpec> specs;
  specs.push_back(ModesSpec());
  specs.push_back(SimulateSpec(false));
  specs.push_back(OptimizeSpec());
  specs.push_back(SimulateSpec(true));
  specs.push_back(BenchSpec());
  specs.push_back(ReductionSpec());
  specs.push_back(MapBuildSpec());
  specs.push_back(MapQuerySpec());
  return specs;
}

namespace {

void PrintMainHelp(std::ostream& out) {
  out << "rfekit " << kVersion
      << " - crane motion planning by dynamic optimisation on rigid finite element boom models\n\n"
         "usage: rfekit <command> [MODEL] [options]\n"
         "       rfekit --help | --version\n\n"
         "commands:\n";
  for (const auto& c : Commands()) {
    out << "  " << c.name << std::string(12 - c.name.size(), ' ') << c.synopsis << "\n";
  }
  out << "\n'rfekit <command> --help' describes each command's options.\n"
         "Exit codes: 0 success, 1 a run that failed (divergence, solver failure),\n"
         "2 bad usage or bad input, 3 outputs written but the result fails a check\n"
         "(an infeasible optimum, a verification that violates a constraint or differs\n"
         "from the reduced model by more than --verify-tolerance): read the message.\n";
}

}  // namespace

int RunCli(const std::vector<std::string>& args) {
  if (args.empty()) {
    PrintMainHelp(std::cerr);
    return kExitBadInput;
  }
  const std::string& first = args.front();
  if (first == "--help" || first == "-h" || first == "help") {
    PrintMainHelp(std::cout);
    return kExitSuccess;
  }
  if (first == "--version" || first == "-V") {
    std::cout << "rfekit " << kVersion << "\n";
    return kExitSuccess;
  }
  // The British spellings the docs use are aliases.
  const std::string name = first == "optimise" ? "optimize" : first;
  const Command* command = nullptr;
  std::vector<std::string> names;
  for (const auto& c : Commands()) {
    if (c.name == name) command = &c;
    names.push_back(c.name);
  }
  if (command == nullptr) {
    std::cerr << "rfekit: error: unknown command '" << io::PrintableText(first) << "'\n";
    const std::string hint = io::NearestNameHint(first, names, "commands");
    if (!hint.empty()) std::cerr << "  hint: " << hint << "\n";
    std::cerr << "\n";
    PrintMainHelp(std::cerr);
    return kExitBadInput;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    return command->run(rest);
  } catch (const io::InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const UsageError& e) {
    std::cerr << "rfekit " << command->name << ": error: " << e.what() << "\n"
              << "(see 'rfekit " << command->name << " --help')\n";
    return kExitBadInput;
  } catch (const boost::program_options::error& e) {
    std::cerr << "rfekit " << command->name << ": error: " << io::PrintableText(e.what()) << "\n"
              << "(see 'rfekit " << command->name << " --help')\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    // A library's input check (e.g. a parameter the model file cannot express wrongly): the
    // message names the field.
    std::cerr << "rfekit " << command->name << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::logic_error& e) {
    // A broken internal invariant: never the user's input.
    std::cerr << "rfekit " << command->name << ": internal error: " << e.what()
              << "\n(please report it with the command line and the model file)\n";
    return kExitRunFailed;
  } catch (const RunError& e) {
    std::cerr << "rfekit " << command->name << ": run failed: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const std::exception& e) {
    std::cerr << "rfekit " << command->name << ": run failed: " << e.what() << "\n";
    return kExitRunFailed;
  }
}

}  // namespace rfekit::cli
