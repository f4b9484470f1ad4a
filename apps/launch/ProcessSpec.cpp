#include "launch/ProcessSpec.h"

#include <algorithm>
#include <cctype>
#include <cstring>

#include "launch/LaunchError.h"

namespace aura {

std::string ShellQuote(const std::string& word) {
  if (word.empty()) return "''";
  const bool plain = std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || (c != '\0' && std::strchr("_@%+=:,./-", c));
  });
  if (plain) return word;
  if (word.find('\'') == std::string::npos) return "'" + word + "'";
  // Double quotes read better than '\'' escapes when nothing in them expands.
  if (word.find_first_of("$`\\\"!") == std::string::npos) return "\"" + word + "\"";
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::vector<std::string> ExecArgv(const ProcessSpec& spec) {
  if (spec.host.empty()) return spec.argv;
  // ssh joins its arguments with spaces for the remote shell, so each remote
  // word is quoted for that shell; ssh does not pass the environment on.
  std::vector<std::string> argv{"ssh", "-o", "BatchMode=yes", spec.host};
  bool plain = false;  // an env entry that goes on the command line
  for (const auto& [key, value] : spec.env) {
    if (!IsSecretEnv(key)) {
      plain = true;
      continue;
    }
    for (const char* word : {"IFS=", "read", "-r"}) argv.emplace_back(word);
    argv.insert(argv.end(), {key, "&&", "export", key, "&&"});
  }
  if (argv.size() > 4) argv.emplace_back("exec");
  if (plain) argv.emplace_back("env");
  for (const auto& [key, value] : spec.env)
    if (!IsSecretEnv(key)) argv.push_back(key + "=" + ShellQuote(value));
  for (const auto& word : spec.argv) argv.push_back(ShellQuote(word));
  return argv;
}

bool IsSecretEnv(const std::string& key) { return key == "AURA_TOKEN"; }

std::string StdinText(const ProcessSpec& spec) {
  if (spec.host.empty()) return "";
  std::string text;
  for (const auto& [key, value] : spec.env) {
    if (!IsSecretEnv(key)) continue;
    if (value.find('\n') != std::string::npos)
      throw LaunchError(spec.label + ": " + key + " holds a newline, which cannot pass to " + spec.host + " on stdin");
    text += value + "\n";
  }
  return text;
}

std::string CommandLine(const ProcessSpec& spec) {
  std::string line;
  auto add = [&](const std::string& word) { line += (line.empty() ? "" : " ") + word; };
  if (spec.host.empty())
    for (const auto& [key, value] : spec.env) add(key + "=" + ShellQuote(value));
  for (const auto& word : ExecArgv(spec)) add(ShellQuote(word));
  return line;
}

}  // namespace aura
