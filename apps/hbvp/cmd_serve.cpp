// hbvp serve MAP: the planner behind an HTTP API, and the browser viewer that uses it
// (docs/viewer.md). Binds 127.0.0.1 unless --host says otherwise; Ctrl-C stops it.
#include <pthread.h>

#include <csignal>
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "http_server.hpp"

namespace hbvp::cli {

void addServeCommand(CLI::App& parent, Action& run) {
  struct Args {
    MapArgs map;
    server::HttpOptions http;
    server::ServiceOptions service;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = parent.add_subcommand(
      "serve", "Serve the planner and a live viewer over HTTP (open the printed URL)");
  args->map.add(*cmd);
  cmd->add_option("--host", args->http.host, "Address to listen on (loopback by default)")
      ->capture_default_str();
  cmd->add_option("--port", args->http.port, "Port (0: any free port; the URL says which)")
      ->capture_default_str();
  cmd->add_option("--threads", args->service.threads, "Threads of each solve (0: all cores)")
      ->capture_default_str();
  cmd->add_option("--time-limit", args->service.time_limit_s, "Seconds a solve may take")
      ->capture_default_str();
  cmd->callback([args, &run] {
    run = [args] {
      args->http.validate();
      const OccupancyMap map = loadMapOnly(args->map);
      std::vector<Cell> goals;
      for (const std::string& g : args->map.goals) goals.push_back(parseCell(g, "--goal"));
      args->service.unknown =
          args->map.unknown == "free" ? UnknownPolicy::Free : UnknownPolicy::Obstacle;
      args->service.cost_weight = args->map.cost_weight;
      // SIGINT and SIGTERM wait for this thread (sigwait below): the server's threads, which
      // inherit the mask, never take them.
      sigset_t stop_signals;
      sigemptyset(&stop_signals);
      sigaddset(&stop_signals, SIGINT);
      sigaddset(&stop_signals, SIGTERM);
      pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
      server::PlannerService service(map, goals, args->service);
      server::HttpServer http(service, args->http);
      http.start();
      std::printf("hbvp serve: %s (Ctrl-C stops)\n", http.url().c_str());
      std::fflush(stdout);
      int signal = 0;
      sigwait(&stop_signals, &signal);
      http.stop();
      std::printf("hbvp serve: stopped\n");
      return 0;
    };
  });
}

}  // namespace hbvp::cli
