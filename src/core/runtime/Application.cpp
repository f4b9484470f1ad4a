#include "aura/Application.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "aura/Config.h"
#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "core/io/Screenshot.h"
#include "core/perf/PerformanceMonitor.h"
#include "core/perf/RecentSamples.h"
#include "core/runtime/CommandLine.h"

namespace aura {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

Application::Application() = default;
Application::~Application() = default;

void Application::AddReactor(std::shared_ptr<Reactor> reactor) {
  AURA_ASSERT(reactor != nullptr, "aura::Application::AddReactor(): null reactor");
  reactors_.push_back(std::move(reactor));
}

namespace {

// With a display server the transmit processor has handed the request on
// (and cleared it); a local app writes its own image.
void writeScreenshot(const Frame& frame, const std::string& program) {
  if (!frame.image) {
    std::cerr << program << ": screenshot: this process has no image and no display server to write it\n";
    return;
  }
  const std::string line = WriteScreenshot(*frame.image, frame.environment.GetConfig().display.output, frame.number);
  std::cerr << (program + ": " + line + "\n");
}

}  // namespace

int RunApplication(Application& app, int argc, char** argv) {
  const std::string program = std::filesystem::path(argc > 0 ? argv[0] : "aura").filename().string();
  CLI::App cli{"An Aura application.", program};
  std::string configPath;
  std::string size;
  std::string outDir;
  std::vector<std::string> overrides;
  unsigned frames = 0;
  bool framesGiven = false;
  cli.add_option("--config", configPath,
                 "aura.cfg to read (default: " + DefaultConfigSearch() + ")");
  cli.add_option_function<unsigned>("--frames", [&](unsigned n) { frames = n; framesGiven = true; },
                                    "number of frames to render (headless default 36; window: until closed)")
      ->check(CLI::PositiveNumber);
  cli.add_option("--size", size, "image size WxH, overrides <Display width height>");
  cli.add_option("--out", outDir, "folder for the PNG frames, overrides <Display output> with DIR/frame_%04d.png");
  cli.add_option("--set", overrides, "override a config value: Tag.attribute=value (repeatable)");
  bool quiet = false;
  cli.add_flag("--quiet", quiet, "print nothing but errors (no progress line on a terminal, no summary)");
  app.Options(cli);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return ExitOnParseError(cli, e, program);
  }

  try {
    Config config = LoadConfig(configPath, overrides);
    if (!size.empty()) {
      const auto x = size.find('x');
      if (x == std::string::npos) {
        std::cerr << program << ": error: --size " << size << ": expected WxH, e.g. 512x512 (see " << program
                  << " --help)\n";
        return kExitUsage;
      }
      ApplyOverride(config, "Display.width=" + size.substr(0, x));
      ApplyOverride(config, "Display.height=" + size.substr(x + 1));
    }
    if (!outDir.empty()) {
      std::filesystem::create_directories(outDir);
      ApplyOverride(config, "Display.output=" + (std::filesystem::path(outDir) / "frame_%04d.png").string());
    }
    const bool window = config.display.mode == "window";
    if (!framesGiven) frames = window ? 0 : 36;
    app.frames_ = frames;

    Progress progress(program, quiet);
    const std::string viewportType = config.server.mode == "local" ? "default" : "remote";
    progress.Show("starting (" + config.renderer.context + ")");
    app.environment_ = std::make_unique<Environment>(std::move(config), viewportType);
    Environment& env = *app.environment_;
    progress.Show("building the scene (loading its data)");
    app.Build(app.scene_);
    progress.Show(frames ? "frame 1/" + std::to_string(frames) + " (uploading the scene)" : "frame 1 (uploading the scene)");

    using Clock = std::chrono::steady_clock;
    RecentSamples<double> frameMs;  // bounded: a window session may run for days
    auto last = Clock::now();
    PerformanceMonitor& performance = env.Performance();
    for (std::uint64_t n = 0; !env.ShouldClose() && (frames == 0 || n < frames); ++n) {
      performance.BeginFrame();
      const auto start = Clock::now();
      Frame frame{app.scene_, env, env.Target()};
      frame.number = n;
      frame.dt = std::chrono::duration<double>(start - last).count();
      frame.events = env.PollEvents();
      last = start;
      {
        const PerfScope scope(&performance, "application");
        for (const auto& e : frame.events) {
          for (const auto& reactor : app.reactors_) reactor->React(e, app.scene_);
          app.React(e);
        }
        app.Step(frame.dt);
      }
      frame.screenshot = app.screenshot_;
      app.screenshot_ = false;
      env.GetViewport().Run(frame);
      if (frame.screenshot) {
        writeScreenshot(frame, program);
      }
      frameMs.Add(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
      performance.EndFrame(n);
      progress.Frame(n + 1, frames);
    }
    env.GetViewport().Finish();
    performance.Flush();
    progress.Done();
    if (!quiet)
      std::cout << program << ": " << frameMs.Count() << " frames, median " << median(frameMs.Values())
                << " ms per frame\n";
  } catch (const std::exception& e) {
    // One write: a launcher that stops the session when a peer fails must
    // not cut the line that names the failure in two.
    std::cerr << (program + ": error: " + e.what() + "\n");
    return kExitError;
  }
  return 0;
}

}  // namespace aura
