// The base class of an Aura application (the master).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "aura/Event.h"
#include "aura/Reactor.h"
#include "aura/Scene.h"

namespace CLI {
class App;
}

namespace aura {

class Environment;

// Run<App>(argc, argv) parses the common options (--config, --frames,
// --size, --out, --set), plus the ones the app adds in Options(), reads
// aura.cfg, creates the Environment, calls Build() once and then, per
// frame, Step() and the viewport chain. Errors in input are printed and
// give exit code 1.
class Application {
 public:
  // Out of line: Environment is incomplete here, and the implicit ones
  // would need its destructor in every app.
  Application();
  virtual ~Application();
  Application(const Application&) = delete;
  Application& operator=(const Application&) = delete;

  // Adds the app's own options. CLI11 is a public dependency of Aura:
  // include <CLI/CLI.hpp> to use `cli` (docs/architecture.md says why).
  virtual void Options(CLI::App& cli) { (void)cli; }
  virtual void Build(Scene& scene) = 0;
  virtual void Step(double dt) { (void)dt; }
  virtual void React(const InputEvent& event) { (void)event; }

  // Reactors see every event, in the order added, before React(); what they
  // change in the scene goes out with the frame's delta.
  void AddReactor(std::shared_ptr<Reactor> reactor);
  // This frame's picture is written next to Display output as
  // screenshot_NNNN.png, NNNN the frame number: by this process after the
  // chain has run (Server mode="local"), or in the cluster by the display
  // server, which has the composited frame (the transmit processor asks it).
  void RequestScreenshot() { screenshot_ = true; }

  Scene& GetScene() { return scene_; }
  Environment& GetEnvironment() { return *environment_; }
  unsigned FrameCount() const { return frames_; }  // 0 = until the window closes

 private:
  friend int RunApplication(Application& app, int argc, char** argv);
  Scene scene_;
  std::unique_ptr<Environment> environment_;
  unsigned frames_ = 0;
  std::vector<std::shared_ptr<Reactor>> reactors_;
  bool screenshot_ = false;
};

int RunApplication(Application& app, int argc, char** argv);

template <class App>
int Run(int argc, char** argv) {
  App app;
  return RunApplication(app, argc, argv);
}

}  // namespace aura
