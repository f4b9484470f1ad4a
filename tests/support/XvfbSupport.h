// What the window tests share: an Xvfb of their own, the window found by its
// title and driven by xdotool, a small volume and cluster config, the
// master's printed camera, and the WM_DELETE_WINDOW a window manager sends.
#pragma once

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <regex>
#include <string>
#include <thread>

#include "aura/Image.h"
#include "support/TestSupport.h"

#include <X11/Xlib.h>  // last: its macros (None, Success, ...) break the headers above

namespace aura::test {

using XClock = std::chrono::steady_clock;

inline std::string WhereIs(const std::string& program) {
  std::string path = RunCommand("command -v " + program).output;
  while (!path.empty() && (path.back() == '\n' || path.back() == ' ')) path.pop_back();
  return path;
}

// An X server of its own; -displayfd makes it pick a free display number
// and write it once it accepts clients.
class Xvfb {
 public:
  Xvfb(const std::string& program, const std::string& dir)
      : process_({program, "-displayfd", "1", "-screen", "0", "1024x768x24", "-noreset", "-nolisten", "tcp"},
                 dir + "/xvfb.log") {}
  ~Xvfb() {
    process_.Kill(SIGTERM);
    process_.Wait(5);
  }
  // ":N", or "" if it did not come up within `seconds`.
  std::string DisplayName(double seconds) const {
    const std::regex number("(^|\n)([0-9]+)\n");
    const auto end = XClock::now() + std::chrono::duration<double>(seconds);
    while (XClock::now() < end) {
      std::smatch m;
      const std::string log = process_.Log();
      if (std::regex_search(log, m, number)) return ":" + m[2].str();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return "";
  }
  std::string Log() const { return process_.Log(); }

 private:
  Process process_;
};

// Ends an aura-launch session however the test ends: SIGTERM, so that the
// launcher stops its children (Process's own destructor would SIGKILL it
// alone), and a failed check leaves no session behind.
struct StopOnExit {
  Process& launch;
  ~StopOnExit() {
    launch.Kill(SIGTERM);
    launch.Wait(15);
  }
};

// A 24x20x16 volume with structure, as MetaImage (as the cluster tests).
inline std::string WriteWindowVolume(const std::string& dir) {
  std::ofstream raw(dir + "/vol.raw", std::ios::binary);
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 24; ++x) raw.put(char((x * 7 + y * 5 + z * 11) % 256));
  std::ofstream(dir + "/vol.mhd") << "ObjectType = Image\nNDims = 3\nDimSize = 24 20 16\nElementType = MET_UCHAR\n"
                                     "ElementSpacing = 1 1 1.5\nElementDataFile = vol.raw\n";
  return dir + "/vol.mhd";
}

// A 128x128 binary-swap session whose display's window is titled `title`.
inline std::string WriteWindowConfig(const std::string& dir, const std::string& title) {
  std::ofstream(dir + "/aura.cfg")
      << "<Aura>\n  <Display width=\"128\" height=\"128\" title=\"" << title << "\"/>\n"
      << "  <Server timeoutMs=\"10000\" framesInFlight=\"2\"/>\n  <Renderer slices=\"32\"/>\n"
      << "  <SortLast mode=\"binaryswap\"/>\n"
      << "  <Performance enabled=\"on\" output=\"" << dir << "/perf-%s.csv\"/>\n"
      << "  <Viewport type=\"remote\"><Processor name=\"transmit\"/></Viewport>\n"
         "  <Viewport type=\"slave\"><Processor name=\"receive\"/><Processor name=\"forward\"/>"
         "<Processor name=\"sort_last\"/><Processor name=\"opengl\"/><Processor name=\"send_buffer\"/></Viewport>\n"
         "</Aura>\n";
  return dir + "/aura.cfg";
}

// What a window manager sends when the user closes a window.
inline bool RequestClose(const std::string& display, unsigned long window) {
  ::Display* x = XOpenDisplay(display.c_str());
  if (!x) return false;
  XEvent e{};
  e.xclient.type = ClientMessage;
  e.xclient.window = window;
  e.xclient.message_type = XInternAtom(x, "WM_PROTOCOLS", False);
  e.xclient.format = 32;
  e.xclient.data.l[0] = long(XInternAtom(x, "WM_DELETE_WINDOW", False));
  e.xclient.data.l[1] = CurrentTime;
  const bool sent = XSendEvent(x, window, False, NoEventMask, &e) != 0;
  XCloseDisplay(x);  // flushes
  return sent;
}

// A window on `display` (id as xdotool prints it) titled "TITLE: frame N, F fps".
class ShownWindow {
 public:
  ShownWindow(std::string display, std::string id, std::string title = "")
      : display_(std::move(display)), id_(std::move(id)), title_(std::move(title)) {}
  const std::string& Id() const { return id_; }
  CommandResult X(const std::string& command) const {
    return RunCommand("DISPLAY=" + display_ + " timeout 20 " + command + " 2>&1");
  }
  // The first window whose title starts with `prefix`, within 20 s.
  static ShownWindow Find(const std::string& display, const std::string& title, const std::string& rest,
                          CommandResult* found) {
    *found = ShownWindow(display, "").X("xdotool search --sync --name '^" + title + rest + "'");
    return ShownWindow(display, found->output.substr(0, found->output.find('\n')), title);
  }
  // The frame its title names, -1 if none; fps, as the title says.
  long long Frame(double* fps = nullptr) const {
    const std::string name = X("xdotool getwindowname " + id_).output;
    std::smatch m;
    if (!std::regex_search(name, m, std::regex(title_ + ": frame ([0-9]+), ([0-9.]+) fps"))) return -1;
    if (fps) *fps = std::stod(m[2].str());
    return std::stoll(m[1].str());
  }
  // Waits up to `seconds` for a title frame above `frame`; the one seen.
  long long FrameAfter(long long frame, double seconds) const {
    const auto end = XClock::now() + std::chrono::duration<double>(seconds);
    long long shown = Frame();
    while (shown <= frame && XClock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      shown = Frame();
    }
    return shown;
  }

 private:
  std::string display_, id_, title_;
};

// The last "camera: frame N eye X Y Z" line of the master in `log`.
inline bool LastCamera(const std::string& log, long long* frame, double eye[3]) {
  const std::regex line("camera: frame ([0-9]+) eye (\\S+) (\\S+) (\\S+)\n");
  bool found = false;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), line); it != std::sregex_iterator(); ++it) {
    *frame = std::stoll((*it)[1].str());
    for (int i = 0; i < 3; ++i) eye[i] = std::stod((*it)[2 + i].str());
    found = true;
  }
  return found;
}

// Waits up to `seconds` for the master's camera to reach `expected` (1e-3).
inline bool CameraReaches(const Process& master, const double expected[3], double seconds, long long* frame) {
  double eye[3] = {0, 0, 0};
  auto at = [&] {
    return std::abs(eye[0] - expected[0]) < 1e-3 && std::abs(eye[1] - expected[1]) < 1e-3 &&
           std::abs(eye[2] - expected[2]) < 1e-3;
  };
  const auto end = XClock::now() + std::chrono::duration<double>(seconds);
  while (!(LastCamera(master.Log(), frame, eye) && at()) && XClock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return at();
}

// What the window shows once it shows a frame rendered from frame `from` on,
// grabbed with ImageMagick's `import`, against the display's PNGs: the frame
// nearest to it (colour only), and the grab itself. The title names a frame
// just before its swap, so the window may show any frame from the one before
// the title's first above `from` to the title's after the grab.
struct WindowGrab {
  bool ok = false;        // a frame from `from` on shown and grabbed, and a later frame's PNG came
  std::string why;        // what went wrong, if not ok
  Image screenshot;
  ImageDiff best;         // against frame `match`
  long long first = -1, last = -1, match = -1;
};
inline WindowGrab GrabAndMatch(const ShownWindow& window, const std::string& import, const std::string& dir,
                               long long from) {
  WindowGrab g;
  g.first = window.FrameAfter(from, 20) - 1;
  if (g.first < from) return g.why = "the window shows no frame from " + std::to_string(from) + " on", g;
  const std::string shot = dir + "/window.png";
  const CommandResult grab = window.X(import + " -window " + window.Id() + " png24:" + shot);
  if (grab.status != 0) return g.why = "import failed: " + grab.output, g;
  g.last = window.Frame();
  if (window.FrameAfter(g.last, 20) <= g.last)  // so that last's PNG is written
    return g.why = "the window stopped at frame " + std::to_string(g.last), g;
  g.screenshot = Image::ReadPng(shot);
  g.best.max = 2;
  for (long long f = g.first; f <= g.last; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "/frames/frame_%04lld.png", f);
    const Image frame = Image::ReadPng(dir + name);
    if (frame.Width() != g.screenshot.Width() || frame.Height() != g.screenshot.Height())
      return g.why = std::string("frame size differs from the window's: ") + name, g;
    const ImageDiff d = Compare(g.screenshot, frame, 3);
    if (d.max < g.best.max) g.best = d, g.match = f;
  }
  g.ok = true;
  return g;
}

}  // namespace aura::test
