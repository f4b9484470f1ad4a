// aura-display: the display server at the end of the sort-last pipeline.
// Takes every rank's tiles of a frame, assembles and writes the frame, and
// acknowledges it to the master. docs/displayserver.md.
#include <CLI/CLI.hpp>

#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "aura/Config.h"
#include "core/cluster/FramePackets.h"
#include "core/runtime/CommandLine.h"
#include "core/base/Allocator.h"
#include "displayserver/DisplayServer.h"

int main(int argc, char** argv) {
  aura::KeepFrameBuffersMapped();
  CLI::App cli{"The Aura display server: assembles the ranks' tiles into frames and writes them.", "aura-display"};
  std::string configPath;
  std::string outDir;
  unsigned port = 0;
  unsigned expect = 0;
  std::optional<unsigned> http;
  std::vector<std::string> overrides;
  cli.add_option("--config", configPath, "aura.cfg to read (default: " + aura::DefaultConfigSearch() + ")");
  cli.add_option("--set", overrides, "override a config value: Tag.attribute=value (repeatable)");
  cli.add_option("--port", port, "port to listen on (default 0: any free port)")->check(CLI::Range(0, 65535));
  cli.add_option("--out", outDir, "write the frames to DIR/frame_%04d.png instead of Display output");
  cli.add_option("--expect", expect, "world size every rank must announce (default: any)")
      ->check(CLI::Range(1u, unsigned(aura::kMaxWorldSize)));
  cli.add_option("--http", http, "serve the browser viewer on PORT of Server.bind (0: any free port)")
      ->check(CLI::Range(0, 65535));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return aura::ExitOnParseError(cli, e, "aura-display");
  }

  try {
    aura::Config config = aura::LoadConfig(configPath, overrides);
    aura::DisplayServerOptions options;
    options.port = std::uint16_t(port);
    if (!outDir.empty()) {
      std::string escaped;  // the folder goes into a printf pattern
      for (const char c : outDir) escaped += c == '%' ? std::string("%%") : std::string(1, c);
      options.output = escaped + "/frame_%04d.png";
    }
    options.expect = expect;
    if (http) options.http = std::uint16_t(*http);
    aura::DisplayServer display(config, options);
    display.StopOnSignals();
    // A launcher waits for this line to learn the port.
    if (http) std::cout << "aura-display: viewer on " << display.ViewerUrl() << std::endl;
    if (config.server.tls)
      std::cout << "aura-display: TLS with " << config.server.certificate << ", peers checked against "
                << config.server.ca << std::endl;
    std::cout << "aura-display: listening on " << display.Address() << std::endl;
    display.Run();
  } catch (const std::exception& e) {
    std::cerr << "aura-display: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
