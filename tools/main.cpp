// setik — command-line front end of the setik library.
#include <iostream>

#include "commands.hpp"
#include "setik/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"setik: set-based task-priority inverse kinematics with depth-camera safety"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "setik 0.1.0");
  setik::cli::addInspect(app);
  setik::cli::addDistances(app);
  setik::cli::addCalibrate(app);
  setik::cli::addRun(app);
  setik::cli::addSweep(app);
  setik::cli::addReplay(app);
  setik::cli::addCompare(app);
  setik::cli::addReference(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line on stderr, like every other bad input; --help lists the options.
    std::cerr << "setik: error: " << e.what() << " (see --help)\n";
    return setik::cli::kExitBadInput;
  } catch (const setik::Error& e) {
    std::cerr << "setik: error: " << e.what() << "\n";
    return setik::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "setik: error: " << e.what() << "\n";
    return setik::cli::kExitFailure;
  }
  return setik::cli::exitCode();
}
