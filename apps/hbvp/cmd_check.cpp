// hbvp check MAP: how many reachable free cells descend to the goal on the solved field.
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"

namespace hbvp::cli {

void addCheckCommand(CLI::App& parent, Action& run) {
  struct Args {
    MapArgs map;
    SolveArgs solve;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = parent.add_subcommand(
      "check", "Count reachable free cells whose 8-neighbour steepest descent reaches a goal");
  args->map.add(*cmd);
  args->solve.add(*cmd);
  cmd->add_flag("--json", args->json, "Print a JSON object");
  cmd->callback([args, &run] {
    run = [args] {
      const Loaded in = load(args->map, args->solve);
      const Computed computed = computeField(in.problem, args->solve);
      const ValidityReport v = checkValidity(in.problem, computed.field, args->solve.threads);
      if (args->json) {
        nlohmann::json j = {{"map", args->map.file}};
        j.update(toJson(v));
        j["solve"] = computed.solve;
        printJson(j);
      } else {
        std::printf("%s: %lld of %lld reachable cells valid (%.4f%%), solve %.2f ms (%s)\n",
                    args->map.file.c_str(), static_cast<long long>(v.valid_cells),
                    static_cast<long long>(v.reachable_cells), 100.0 * v.valid_fraction,
                    computed.time_ms, computed.solve["reason"].get<std::string>().c_str());
        if (!v.invalid_examples.empty()) {
          std::printf("invalid, e.g.:");
          for (Cell c : v.invalid_examples) std::printf(" (%d,%d)", c.x, c.y);
          std::printf("\n");
        }
      }
      return 0;  // the numbers are the answer, even when some cells are invalid
    };
  });
}

}  // namespace hbvp::cli
