#pragma once
// Each subcommand registers itself on the parent app and sets `run` when chosen.
#include <CLI/CLI.hpp>

#include <functional>

namespace hbvp::cli {

using Action = std::function<int()>;

void addInfoCommand(CLI::App& parent, Action& run);
void addPlanCommand(CLI::App& parent, Action& run);
void addCheckCommand(CLI::App& parent, Action& run);
void addScenCommand(CLI::App& parent, Action& run);
void addReplanCommand(CLI::App& parent, Action& run);
void addServeCommand(CLI::App& parent, Action& run);
void addExploreCommand(CLI::App& parent, Action& run);

}  // namespace hbvp::cli
