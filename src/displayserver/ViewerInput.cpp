#include "displayserver/ViewerInput.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "core/base/Bytes.h"

namespace aura {
namespace {

// Pointer positions beyond this are not pixels of any frame (16384 wide at most).
constexpr double kMaxCoordinate = 1e6;
constexpr double kMaxWheelSteps = 100;

[[noreturn]] void fail(const std::string& what) { throw DecodeError("viewer input: " + what); }

std::vector<std::string_view> fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    const std::size_t end = std::min(line.find(' ', i), line.size());
    if (end == i) fail("empty field (fields are separated by one space)");
    out.push_back(line.substr(i, end - i));
    if (out.size() > 5) fail("too many fields");
    i = end + 1;
    if (end + 1 == line.size()) fail("trailing space");
  }
  return out;
}

double number(std::string_view text, double limit, const char* name) {
  double v = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(v) || std::abs(v) > limit)
    fail(std::string(name) + ": not a number within +-" + std::to_string(int(limit)));
  return v;
}

int integer(std::string_view text, int lo, int hi, const char* name) {
  int v = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (error != std::errc() || end != text.data() + text.size() || v < lo || v > hi)
    fail(std::string(name) + ": not an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}

}  // namespace

InputEvent ParseViewerInput(std::string_view line) {
  const std::vector<std::string_view> f = fields(line);
  if (f.empty()) fail("empty message");
  auto expect = [&](std::size_t n) {
    if (f.size() != n)
      fail(std::string(f[0]) + ": expected " + std::to_string(n - 1) + " fields, got " + std::to_string(f.size() - 1));
  };
  InputEvent e;
  if (f[0] == "down" || f[0] == "up") {
    expect(5);
    e.kind = InputEvent::Kind::MouseButton;
    e.key = integer(f[1], 0, 7, "button");
    e.action = f[0] == "down" ? 1 : 0;
    e.x = number(f[2], kMaxCoordinate, "x");
    e.y = number(f[3], kMaxCoordinate, "y");
    e.mods = integer(f[4], 0, 63, "mods");
  } else if (f[0] == "move") {
    expect(3);
    e.kind = InputEvent::Kind::MouseMove;
    e.x = number(f[1], kMaxCoordinate, "x");
    e.y = number(f[2], kMaxCoordinate, "y");
  } else if (f[0] == "wheel") {
    expect(2);
    e.kind = InputEvent::Kind::Scroll;
    e.y = number(f[1], kMaxWheelSteps, "steps");
  } else if (f[0] == "key") {
    expect(4);
    e.kind = InputEvent::Kind::Key;
    e.key = integer(f[1], 0, 512, "key");
    e.action = integer(f[2], 0, 2, "action");
    e.mods = integer(f[3], 0, 63, "mods");
  } else {
    fail("unknown verb (expected down, up, move, wheel or key)");
  }
  return e;
}

}  // namespace aura
