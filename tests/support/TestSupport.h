// Helpers shared by the tests: data paths and image comparison.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <chrono>

#include "aura/Config.h"
#include "aura/Image.h"
#include "core/net/Message.h"

namespace aura {
class Environment;
class RenderContext;
class Scene;

// Readable Endpoints in failure messages (found by argument-dependent lookup).
inline void PrintTo(const Endpoint& e, std::ostream* os) { *os << e.ToString(); }
}  // namespace aura

namespace aura::test {

// data/<name> as prepared by scripts/setup.sh; empty if it does not exist.
std::string DataFile(const std::string& name);

struct ImageDiff {
  double max = 0.0;   // largest channel difference, in [0, 1]
  double mean = 0.0;  // mean channel difference
  double rms = 0.0;   // root mean square channel difference
  unsigned x = 0, y = 0;  // where the largest is (the first such pixel)
  std::string Where() const;  // "largest at (x, y)"
  double Psnr() const;        // 20 log10(1 / rms) in dB; infinity when equal
};
// Over the first `channels` channels: 4 for RGBA, 3 for the premultiplied
// colour alone, which is the image composited over black. Sizes must match.
ImageDiff Compare(const Image& a, const Image& b, int channels = 4);

// A fresh empty directory under the build tree for a test's outputs.
std::string TempDir(const std::string& name);

// The path of one of the project's programs in the build tree (apps/NAME).
std::string Program(const std::string& name);

// A child process whose stdout and stderr go to a log file. The destructor
// kills it (SIGKILL) if it still runs, so a failing test leaves nothing behind.
class Process {
 public:
  Process(const std::vector<std::string>& argv, const std::string& logFile,
          const std::vector<std::string>& env = {});  // env: NAME=value entries, added or replacing
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  int Pid() const { return pid_; }
  // Waits up to `seconds`; the exit status (128 + signal if killed), or -1 on timeout.
  int Wait(double seconds);
  void Kill(int signal);
  std::string Log() const;  // what it wrote so far
  // Waits up to `seconds` until the log contains text; false on timeout.
  bool WaitForLog(const std::string& text, double seconds) const;

 private:
  int pid_ = -1;
  int status_ = -1;
  std::string logFile_;
};

std::string ReadFile(const std::string& path);

// `text` with every `from` replaced by `to`, searching on after each
// replacement, so that a `to` which contains `from` (a folder ending in "D"
// for "D/") is not replaced again.
std::string ReplaceAll(std::string text, const std::string& from, const std::string& to);

// Runs a shell command line to the end; its exit status (-1 if it did not
// exit normally) and its stdout and stderr.
struct CommandResult {
  int status = -1;
  std::string output;
};
CommandResult RunCommand(const std::string& commandLine);

// A headless config of the given framebuffer and size whose default
// viewport holds only `opengl`, and one frame of it read back.
// A one-viewport config (opengl) that renders by method, without early ray
// termination so renders are exact.
Config RenderConfig(const std::string& framebuffer, unsigned width, unsigned height,
                    const std::string& method = "raycast");
Image Render(Environment& env, Scene& scene);

// The default (OSMesa) context with an 8x8 render target, current.
std::unique_ptr<RenderContext> HeadlessContext();

// The text of the Error (ConfigError, UsageError, ...) f throws, or "no error".
template <class Error, class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// The text of the NetError f throws, or "no error".
template <class F>
std::string NetErrorOf(F&& f) {
  return ErrorOf<net::NetError>(std::forward<F>(f));
}

inline std::chrono::milliseconds Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t);
}

}  // namespace aura::test

// Skips the current test when a data file from scripts/setup.sh is missing.
#define AURA_REQUIRE_DATA(var, name)                                            \
  const std::string var = ::aura::test::DataFile(name);                          \
  if (var.empty()) GTEST_SKIP() << "data/" << name << " missing: run scripts/setup.sh"
