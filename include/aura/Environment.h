// The set-up of an Aura process: config, rendering context, viewport.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "aura/Config.h"
#include "aura/Event.h"

namespace aura {

class ClusterSession;
class PerformanceMonitor;
class PluginLibraries;
class ProcessorRegistry;
class RenderContext;
class RenderTarget;
class Viewport;

// Loads the <Plugin> libraries, creates the RenderContext named by
// <Renderer context>, its render target (Display width x height, Renderer
// framebuffer) and the Viewport of the given type with the processor chain
// from aura.cfg. Slaves pass their ClusterSession (rank, peers), which the
// cluster processors use. It owns the process's PerformanceMonitor, made
// from <Performance> (docs/performance.md), for the frame loop and the
// processors.
class Environment {
 public:
  Environment(Config config, const std::string& viewportType, ClusterSession* cluster = nullptr);
  ~Environment();

  const Config& GetConfig() const { return config_; }
  Viewport& GetViewport() { return *viewport_; }
  RenderTarget& Target();
  RenderContext& Context() { return *context_; }
  ProcessorRegistry& Registry() { return *registry_; }
  ClusterSession* Cluster() const { return cluster_; }  // null outside aura-slave
  PerformanceMonitor& Performance() { return *performance_; }  // disabled unless <Performance enabled="on">

  // This process's window input, then what QueueInput() added since.
  std::vector<InputEvent> PollEvents();
  bool ShouldClose() const;  // the window was closed, or a queued Close event asked to end
  // Input from elsewhere (the display server's window or browser viewer,
  // through the Transmit processor) for the next PollEvents().
  void QueueInput(const std::vector<InputEvent>& events);

 private:
  Config config_;
  ClusterSession* cluster_;
  std::unique_ptr<PerformanceMonitor> performance_;  // outlives the processors, which record into it
  std::unique_ptr<PluginLibraries> plugins_;  // outlives everything made from its code
  std::unique_ptr<ProcessorRegistry> registry_;
  std::unique_ptr<RenderContext> context_;
  std::unique_ptr<Viewport> viewport_;
  std::vector<InputEvent> queued_;
  bool closeQueued_ = false;
};

}  // namespace aura
