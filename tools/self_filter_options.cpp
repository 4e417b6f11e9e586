#include "self_filter_options.hpp"

namespace setik::cli {

void addSelfFilterOptions(CLI::App& cmd, SelfFilterOptions& filter) {
  cmd.add_option("--padding", filter.padding_m, "self-filter padding added on every collision shape [m]")
      ->capture_default_str();
  cmd.add_option("--scale", filter.scale, "self-filter scale of every collision shape")->capture_default_str();
  cmd.add_option("--tolerance", filter.tolerance_m, "self-filter tolerance t [m]")->capture_default_str();
}

}  // namespace setik::cli
