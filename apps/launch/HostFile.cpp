#include "launch/HostFile.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <sstream>

namespace aura {
namespace {

bool validHostName(const std::string& host) {
  // The name goes to ssh as an argument: a leading '-' would be an option.
  if (host.empty() || host[0] == '-') return false;
  return std::all_of(host.begin(), host.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || (c != '\0' && std::strchr("._-:@[]", c));
  });
}

}  // namespace

std::vector<HostSlots> ParseHosts(const std::string& text, const std::string& fileName) {
  std::vector<HostSlots> hosts;
  std::istringstream lines(text);
  std::string line;
  for (int lineNo = 1; std::getline(lines, line); ++lineNo) {
    const std::string where = fileName + ":" + std::to_string(lineNo) + ": ";
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string word;
    if (!(words >> word)) continue;
    if (!validHostName(word)) throw LaunchError(where + "bad host name \"" + word + "\"");
    HostSlots h{word, 1};
    bool slotsGiven = false;
    while (words >> word) {
      if (word.rfind("slots=", 0) != 0)
        throw LaunchError(where + "unexpected \"" + word + "\" (expected slots=K)");
      if (slotsGiven) throw LaunchError(where + "slots given twice");
      const std::string value = word.substr(6);
      const bool digits = !value.empty() && value.size() <= 6 &&
                          std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!digits || std::stoul(value) == 0)
        throw LaunchError(where + "bad slots value \"" + value + "\" (expected a positive integer)");
      h.slots = unsigned(std::stoul(value));
      slotsGiven = true;
    }
    hosts.push_back(h);
  }
  if (hosts.empty()) throw LaunchError(fileName + ": no hosts");
  return hosts;
}

std::vector<HostSlots> ParseHostFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LaunchError("cannot read host file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return ParseHosts(text.str(), path);
}

}  // namespace aura
