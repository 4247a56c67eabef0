// hbvp info MAP: size and cell counts.
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"

namespace hbvp::cli {

void addInfoCommand(CLI::App& parent, Action& run) {
  struct Args {
    MapArgs map;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = parent.add_subcommand("info", "Print a map's size and cell counts");
  args->map.add(*cmd, /*with_goals=*/false);
  cmd->add_flag("--json", args->json, "Print a JSON object");
  cmd->callback([args, &run] {
    run = [args] {
      const OccupancyMap map = loadMapOnly(args->map);
      const MapCounts n = countCells(map);
      nlohmann::json j = {{"map", args->map.file},        {"width", map.width()},
                          {"height", map.height()},       {"free_cells", n.free},
                          {"obstacle_cells", n.obstacle}, {"unknown_cells", n.unknown},
                          {"goal_cells", n.goal},         {"unknown_policy", args->map.unknown}};
      if (map.geometry) {
        j["resolution_m"] = map.geometry->resolution;
        j["origin"] = {map.geometry->origin.x, map.geometry->origin.y, map.geometry->origin.yaw};
      }
      if (args->json) {
        printJson(j);
      } else {
        std::printf("%s: %d x %d cells\n", args->map.file.c_str(), map.width(), map.height());
        std::printf("free %lld, obstacle %lld, unknown %lld (planned as %s), goal %lld\n",
                    static_cast<long long>(n.free), static_cast<long long>(n.obstacle),
                    static_cast<long long>(n.unknown), args->map.unknown.c_str(),
                    static_cast<long long>(n.goal));
        if (map.geometry) {
          std::printf("resolution %g m/cell, origin (%g, %g, %g)\n", map.geometry->resolution,
                      map.geometry->origin.x, map.geometry->origin.y, map.geometry->origin.yaw);
        }
      }
      return 0;
    };
  });
}

}  // namespace hbvp::cli
