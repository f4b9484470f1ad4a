// aura-slave: a render node. Registers with the ARS, joins the forwarding
// tree, and runs the <Viewport type="slave"> chain on its replica of the
// master's scene until the master says goodbye.
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "aura/Config.h"
#include "aura/Environment.h"
#include "aura/Scene.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "core/base/Allocator.h"
#include "core/cluster/ClusterSession.h"
#include "core/perf/PerformanceMonitor.h"
#include "core/runtime/CommandLine.h"
#include "core/gl/RenderContext.h"
#include "core/gl/GL.h"

namespace {

// mpirun and srun tell each process its rank; use it as the rank hint.
int launcherRank() {
  for (const char* var : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "SLURM_PROCID"})
    if (const char* v = std::getenv(var)) return std::atoi(v);
  return -1;
}

// With --dump, rank 0 also writes each frame's visibility order (ranks
// back to front), so the dumped bricks can be composited by hand.
void writeOrder(const std::string& dir, std::uint64_t frame, const aura::ClusterSession& session) {
  char name[64];
  std::snprintf(name, sizeof name, "order-frame_%04llu.txt", static_cast<unsigned long long>(frame));
  std::ofstream out(std::filesystem::path(dir) / name);
  for (unsigned r : session.Visibility()) out << r << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  aura::KeepFrameBuffersMapped();
  CLI::App cli{"Aura render node: registers with the ARS and renders its replica of the master's scene.",
               "aura-slave"};
  std::string configPath;
  std::vector<std::string> overrides;
  int rankHint = -1;
  std::string dumpDir;
  cli.add_option("--config", configPath, "aura.cfg to read (default: " + aura::DefaultConfigSearch() + ")");
  cli.add_option("--set", overrides, "override a config value: Tag.attribute=value (repeatable)");
  cli.add_option("--rank-hint", rankHint,
                 "ask the ARS for this rank (default: $OMPI_COMM_WORLD_RANK, $PMI_RANK or $SLURM_PROCID, else any)");
  cli.add_option("--dump", dumpDir,
                 "also write every frame this rank renders to DIR/rank<R>-frame_NNNN.png (and, with sort_last, rank 0 "
                 "the visibility order to DIR/order-frame_NNNN.txt)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return aura::ExitOnParseError(cli, e, "aura-slave");
  }
  if (rankHint < 0) rankHint = launcherRank();

  std::unique_ptr<aura::ClusterSession> session;
  try {
    aura::Config config = aura::LoadConfig(configPath, overrides);
    session = aura::ClusterSession::Join(config, rankHint);
    const unsigned rank = session->Rank();
    if (rank == 0)
      for (const std::string& warning : aura::IneffectiveSettings(config))
        std::cerr << "aura-slave: " << warning << "\n";
    // The frame size is the master's, for the whole session: read it from
    // the first update (the full scene) before the render target is made.
    if (const aura::net::Message& first = session->PeekUpstream(); first.type == aura::net::MessageType::SceneUpdate) {
      const aura::FrameSize size = aura::FrameSizeOf(first);
      config.display.width = size.width;
      config.display.height = size.height;
    }
    if (!dumpDir.empty()) {
      std::filesystem::create_directories(dumpDir);
      aura::ApplyOverride(config, "Display.output=" + (std::filesystem::path(dumpDir) /
                                                        ("rank" + std::to_string(rank) + "-frame_%04d.png")).string());
      // A dumped brick is a partial image: over a background it could not
      // be composited with the others any more.
      aura::ApplyOverride(config, "Renderer.background=0 0 0 0");
      for (auto& v : config.viewports)
        if (v.type == "slave") v.processors.push_back(aura::ProcessorConfig{"present", {}, "--dump", 0});
    }
    if (rank == 0)
      std::cerr << "aura-slave: rank 0 of " << session->WorldSize() << ": session wired, forwarding by "
                << config.server.forward << "\n";

    aura::Environment env(std::move(config), "slave", session.get());
    aura::Scene replica;
    std::uint64_t frames = 0;
    aura::PerformanceMonitor& performance = env.Performance();
    for (;;) {
      performance.BeginFrame();
      aura::Frame frame(replica, env, env.Target());
      env.GetViewport().Run(frame);
      if (frame.endSession) break;
      {
        // GL queues the work: the frame is done when its pixels are.
        const aura::PerfScope scope(&performance, "gl_finish");
        env.Context().gl().Finish();
      }
      if (!dumpDir.empty() && rank == 0 && !session->Visibility().empty()) writeOrder(dumpDir, frame.number, *session);
      {
        const aura::PerfScope scope(&performance, "finish_frame");  // waits for the children's FrameDone
        session->FinishFrame(frame.number);
      }
      performance.EndFrame(frame.number);
      ++frames;
    }
    env.GetViewport().Finish();
    performance.Flush();
    if (rank == 0) std::cerr << "aura-slave: rank 0: session over after " << frames << " frames\n";
  } catch (const std::exception& e) {
    const std::string who = session ? "slave " + std::to_string(session->Rank()) : std::string("slave");
    std::cerr << ("aura-slave: " + who + ": error: " + e.what() + "\n");  // one write, as Run()'s
    if (session) session->ReportError(who + ": " + e.what());
    return 1;
  }
  return 0;
}
