#include "support/TestSupport.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/Scene.h"
#include "aura/Viewport.h"
#include "aura/sdk/Frame.h"
#include "aura/sdk/RenderTarget.h"
#include "core/gl/RenderContext.h"

namespace aura::test {

std::string DataFile(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(AURA_TEST_DATA_DIR) / name;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

ImageDiff Compare(const Image& a, const Image& b, int channels) {
  AURA_ASSERT(a.Width() == b.Width() && a.Height() == b.Height(),
              "aura::test::Compare(): images differ in size");
  ImageDiff d;
  double sum = 0.0, squares = 0.0;
  for (unsigned y = 0; y < a.Height(); ++y)
    for (unsigned x = 0; x < a.Width(); ++x) {
      const Color ca = a.At(x, y), cb = b.At(x, y);
      for (int c = 0; c < channels; ++c) {
        const double diff = std::abs(double(ca[c]) - double(cb[c]));
        if (diff > d.max) {
          d.max = diff;
          d.x = x;
          d.y = y;
        }
        sum += diff;
        squares += diff * diff;
      }
    }
  const double n = double(channels) * a.Width() * a.Height();
  d.mean = n > 0 ? sum / n : 0.0;
  d.rms = n > 0 ? std::sqrt(squares / n) : 0.0;
  return d;
}

double ImageDiff::Psnr() const { return rms > 0.0 ? 20.0 * std::log10(1.0 / rms) : INFINITY; }

std::string ImageDiff::Where() const {
  return "largest at (" + std::to_string(x) + ", " + std::to_string(y) + ")";
}

std::string TempDir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(AURA_BINARY_DIR) / "test-output" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

std::string Program(const std::string& name) { return std::string(AURA_BINARY_DIR) + "/apps/" + name; }

std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
    text.replace(at, from.size(), to);
  return text;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Process::Process(const std::vector<std::string>& argv, const std::string& logFile,
                 const std::vector<std::string>& env)
    : logFile_(logFile) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> envStrings;
  const auto replaced = [&](const char* entry) {  // by an entry of `env` with the same name
    return std::any_of(env.begin(), env.end(), [&](const std::string& e) {
      const auto eq = e.find('=');
      return eq != std::string::npos && std::strncmp(entry, e.c_str(), eq + 1) == 0;
    });
  };
  for (char** e = environ; *e; ++e)
    if (!replaced(*e)) envStrings.emplace_back(*e);
  envStrings.insert(envStrings.end(), env.begin(), env.end());
  std::vector<char*> envp;
  for (auto& e : envStrings) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, logFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  AURA_ASSERT(rc == 0, "aura::test::Process: cannot start " + argv[0]);
}

Process::~Process() {
  if (status_ < 0 && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

int Process::Wait(double seconds) {
  if (status_ >= 0) return status_;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    int st = 0;
    if (waitpid(pid_, &st, WNOHANG) == pid_) {
      status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      return status_;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

void Process::Kill(int signal) {
  if (status_ < 0) ::kill(pid_, signal);
}

std::string Process::Log() const { return ReadFile(logFile_); }

bool Process::WaitForLog(const std::string& text, double seconds) const {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (Log().find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

CommandResult RunCommand(const std::string& commandLine) {
  CommandResult r;
  FILE* p = popen(commandLine.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) r.output.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

Config RenderConfig(const std::string& framebuffer, unsigned width, unsigned height, const std::string& method) {
  Config config;
  config.renderer.framebuffer = framebuffer;
  config.renderer.method = method;
  config.renderer.earlyTermination = 1.0f;  // exact: the tests that want it set it
  config.display.width = width;
  config.display.height = height;
  config.viewports = {ViewportConfig{"default", {ProcessorConfig{"opengl", {}, "", 0}}, 0}};
  return config;
}

Image Render(Environment& env, Scene& scene) {
  Frame frame{scene, env, env.Target()};
  env.GetViewport().Run(frame);
  return env.Target().ReadColor();
}

std::unique_ptr<RenderContext> HeadlessContext() {
  Config config;
  config.display.width = 8;
  config.display.height = 8;
  return RenderContext::Create(config);
}

}  // namespace aura::test
