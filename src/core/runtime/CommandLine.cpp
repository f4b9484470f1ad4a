#include "core/runtime/CommandLine.h"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <chrono>
#include <iostream>

namespace aura {

int ExitOnParseError(const CLI::App& cli, const CLI::ParseError& error, const std::string& program) {
  if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return cli.exit(error);
  std::cerr << program << ": error: " << error.what() << " (see " << program << " --help)\n";
  return kExitUsage;
}

Progress::Progress(std::string program, bool quiet)
    : program_(std::move(program)), enabled_(!quiet && ::isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() { Done(); }

void Progress::Show(const std::string& what) {
  if (!enabled_) return;
  // \r, the text, then erase the rest of a longer previous line.
  std::cerr << '\r' << program_ << ": " << what << "\x1b[K" << std::flush;
  shown_ = true;
}

void Progress::Frame(std::uint64_t n, std::uint64_t total) {
  if (!enabled_) return;
  const auto now = std::chrono::duration_cast<std::chrono::milliseconds>(
                       std::chrono::steady_clock::now().time_since_epoch())
                       .count();
  if (now - lastMs_ < 100 && n != total) return;  // a terminal cannot show faster; the last always
  lastMs_ = now;
  Show("frame " + std::to_string(n) + (total ? "/" + std::to_string(total) : ""));
}

void Progress::Done() {
  if (!shown_) return;
  std::cerr << "\r\x1b[K" << std::flush;
  shown_ = false;
}

}  // namespace aura
