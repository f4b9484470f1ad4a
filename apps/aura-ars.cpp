// aura-ars: the Aura Rendering Service. Gives each slave of a session its
// rank, sends them the session table, and tells the master where rank 0
// listens. docs/ars.md.
#include <CLI/CLI.hpp>

#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "aura/Config.h"
#include "core/cluster/FramePackets.h"
#include "core/runtime/CommandLine.h"
#include "core/cluster/ArsService.h"

int main(int argc, char** argv) {
  CLI::App cli{"The Aura Rendering Service: ranks the slaves of a session and tells the master its access point.",
               "aura-ars"};
  std::string configPath;
  unsigned expect = 0;
  int port = -1;
  std::vector<std::string> overrides;
  cli.add_option("--config", configPath, "aura.cfg to read (default: " + aura::DefaultConfigSearch() + ")");
  cli.add_option("--expect", expect, "number of slaves in the session")->required()->check(CLI::Range(1u, unsigned(aura::kMaxWorldSize)));
  cli.add_option("--port", port, "port to listen on (default: the port of Server.ars; 0: any free port)")
      ->check(CLI::Range(0, 65535));
  cli.add_option("--set", overrides, "override a config value: Tag.attribute=value (repeatable)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return aura::ExitOnParseError(cli, e, "aura-ars");
  }

  try {
    aura::Config config = aura::LoadConfig(configPath, overrides);
    aura::ArsService service(config, expect,
                             port >= 0 ? std::optional<std::uint16_t>(std::uint16_t(port)) : std::nullopt);
    service.StopOnSignals();
    // A launcher waits for this line to learn the port.
    if (config.server.tls)
      std::cout << "aura-ars: TLS with " << config.server.certificate << ", peers checked against "
                << config.server.ca << std::endl;
    std::cout << "aura-ars: listening on " << service.Address() << std::endl;
    service.Run();
  } catch (const std::exception& e) {
    std::cerr << "aura-ars: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
