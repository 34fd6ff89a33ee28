// granrt: entry point. Maps errors to the exit-status contract:
//   0 success, 1 run failed (RunError and anything unexpected), 2 bad input (InputError).
#include <exception>
#include <iostream>
#include <new>

#include "cli.hpp"
#include "parallel_launch.hpp"
#include "granrt/errors.hpp"
#include "granrt/version.hpp"

using namespace granrt;

static int dispatch(int argc, char** argv) {
  if (argc >= 2) {
    const std::string first = argv[1];
    if (first == "--help" || first == "-h" || first == "help") {
      std::cout << cli::main_help();
      return kExitOk;
    }
    if (first == "--version" || first == "-V") {
      std::cout << "granrt " << kVersionString << "\n";
      return kExitOk;
    }
  }
  const cli::Args a = cli::parse(argc, argv);
  if (a.help) {
    std::cout << cli::command_help(*cli::find_command(a.command));
    return kExitOk;
  }
  cli::refuse_parallel_launch(a.command);
  return cli::find_command(a.command)->run(a);  // parse() refused an unknown subcommand
}

int main(int argc, char** argv) {
  try {
    return dispatch(argc, argv);
  } catch (const InputError& e) {
    std::cerr << "granrt: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const RunError& e) {
    std::cerr << "granrt: run failed: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const std::bad_alloc&) {
    std::cerr << "granrt: run failed: out of memory\n";
    return kExitRunFailed;
  } catch (const std::exception& e) {
    std::cerr << "granrt: run failed (internal error): " << e.what() << "\n";
    return kExitRunFailed;
  } catch (...) {
    std::cerr << "granrt: run failed (unknown internal error)\n";
    return kExitRunFailed;
  }
}
