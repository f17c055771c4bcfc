// spinstrike — calibration, dataset, fitting and simulation tools for a table-tennis robot
// that returns topspin and backspin balls. See README.md and docs/.
#include <iostream>
#include <string>

#include "cli.hpp"

int main(int argc, char** argv) {
  using namespace spinstrike::cli;
  SetCommandLine(argc, argv);
  CLI::App app{
      "spinstrike — offline toolchain for a table-tennis robot that returns spinning balls\n"
      "(Sun et al. 2024). Units: cm, cm/s, ms, degrees, pixels. See README.md and docs/.\n"
      "Shipped configs (defaults): --version says where they are found."};
  const std::string configs = ShippedConfigDir();
  app.set_version_flag("--version", std::string("spinstrike ") + SPINSTRIKE_VERSION + "\nshipped configs: " +
                                        (configs.empty() ? std::string("not found") : configs));
  app.require_subcommand(1);
  app.fallthrough(false);
  Runner runner;
  RegisterAll(app, runner);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ValidationError& e) {
    // A named input file that does not exist is bad input (exit 1, one line), like every
    // other unreadable input; other validation failures are bad usage.
    const std::string what = e.what();
    if (what.find("does not exist") != std::string::npos) {
      const auto subs = app.get_subcommands();
      std::cerr << "spinstrike" << (subs.empty() ? std::string() : " " + subs.front()->get_name())
                << ": error: " << what << std::endl;
      return kExitBadInput;
    }
    app.exit(e);  // prints the message and a hint to stderr
    return kExitBadUsage;
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message and a hint to stderr
    return kExitBadUsage;
  }
  if (!runner) return kExitBadUsage;
  try {
    return runner();
  } catch (const std::exception& e) {
    std::cerr << "spinstrike: internal error: " << e.what() << std::endl;
    return 3;
  }
}
