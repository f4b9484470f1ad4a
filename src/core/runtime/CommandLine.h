// The command-line conventions of every Aura program (docs/architecture.md):
// "program: error: ..." on stderr, exit 1 for errors and 2 for usage
// errors; progress as one updating line, on a terminal only.
#pragma once

#include <cstdint>
#include <string>

namespace CLI {
class App;
class ParseError;
}  // namespace CLI

namespace aura {

inline constexpr int kExitError = 1;
inline constexpr int kExitUsage = 2;

// What CLI11's parse error becomes: --help (and friends) print to stdout
// and give 0; anything else is "program: error: what (see program --help)"
// on stderr and kExitUsage.
int ExitOnParseError(const CLI::App& cli, const CLI::ParseError& error, const std::string& program);

// One line on stderr rewritten in place ("aura-volume: frame 12/36"), when
// stderr is a terminal and not quiet; nothing otherwise. The destructor
// (or Done()) clears it, so later output starts on a clean line.
class Progress {
 public:
  Progress(std::string program, bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Show(const std::string& what);
  // "frame n/total" (total 0: "frame n"), at most every 100 ms.
  void Frame(std::uint64_t n, std::uint64_t total);
  void Done();
  bool Enabled() const { return enabled_; }

 private:
  std::string program_;
  bool enabled_;
  bool shown_ = false;
  std::int64_t lastMs_ = -1000;
};

}  // namespace aura
