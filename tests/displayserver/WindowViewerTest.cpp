// The display's window end to end under Xvfb: a two-slave session with
// `aura-launch --display --window`, a drag by xdotool on the window, the
// master's camera, a screenshot of the window (ImageMagick's import) against
// the display's PNG of the frame its title names, and the window's closing,
// by the WM_DELETE_WINDOW a window manager sends, ending the session.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "aura/Image.h"
#include "displayserver/WindowViewer.h"
#include "support/TestSupport.h"

#include <X11/Xlib.h>  // last: its macros (None, Success, ...) break the headers above

namespace aura {
namespace {

using Clock = std::chrono::steady_clock;

const char* const kTitle = "AuraWindowTest";

std::string whereIs(const std::string& program) {
  std::string path = test::RunCommand("command -v " + program).output;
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
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < end) {
      std::smatch m;
      const std::string log = process_.Log();
      if (std::regex_search(log, m, number)) return ":" + m[2].str();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return "";
  }
  std::string Log() const { return process_.Log(); }

 private:
  test::Process process_;
};

// A 24x20x16 volume with structure, as MetaImage (as the cluster tests).
std::string writeVolume(const std::string& dir) {
  std::ofstream raw(dir + "/vol.raw", std::ios::binary);
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 24; ++x) raw.put(char((x * 7 + y * 5 + z * 11) % 256));
  std::ofstream(dir + "/vol.mhd") << "ObjectType = Image\nNDims = 3\nDimSize = 24 20 16\nElementType = MET_UCHAR\n"
                                     "ElementSpacing = 1 1 1.5\nElementDataFile = vol.raw\n";
  return dir + "/vol.mhd";
}

std::string writeConfig(const std::string& dir) {
  std::ofstream(dir + "/aura.cfg")
      << "<Aura>\n  <Display width=\"128\" height=\"128\" title=\"" << kTitle << "\"/>\n"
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
bool requestClose(const std::string& display, unsigned long window) {
  Display* x = XOpenDisplay(display.c_str());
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

class ShownWindow {
 public:
  ShownWindow(std::string display, std::string id) : display_(std::move(display)), id_(std::move(id)) {}
  const std::string& Id() const { return id_; }
  test::CommandResult X(const std::string& command) const {
    return test::RunCommand("DISPLAY=" + display_ + " timeout 20 " + command + " 2>&1");
  }
  // The frame its title names, -1 if none; fps, as the title says.
  long long Frame(double* fps = nullptr) const {
    const std::string name = X("xdotool getwindowname " + id_).output;
    std::smatch m;
    if (!std::regex_search(name, m, std::regex(std::string(kTitle) + ": frame ([0-9]+), ([0-9.]+) fps"))) return -1;
    if (fps) *fps = std::stod(m[2].str());
    return std::stoll(m[1].str());
  }
  // Waits up to `seconds` for a title frame above `frame`; the one seen.
  long long FrameAfter(long long frame, double seconds) const {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    long long shown = Frame();
    while (shown <= frame && Clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      shown = Frame();
    }
    return shown;
  }

 private:
  std::string display_, id_;
};

// The last "camera: frame N eye X Y Z" line of the master in `log`.
bool lastCamera(const std::string& log, long long* frame, double eye[3]) {
  const std::regex line("camera: frame ([0-9]+) eye (\\S+) (\\S+) (\\S+)\n");
  bool found = false;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), line); it != std::sregex_iterator(); ++it) {
    *frame = std::stoll((*it)[1].str());
    for (int i = 0; i < 3; ++i) eye[i] = std::stod((*it)[2 + i].str());
    found = true;
  }
  return found;
}

TEST(WindowViewer, aDragOrbitsTheCameraTheWindowShowsTheFrameAndClosingEndsTheSession) {
  const std::string xvfb = whereIs("Xvfb"), xdotool = whereIs("xdotool"), import = whereIs("import");
  if (xvfb.empty() || xdotool.empty() || import.empty())
    GTEST_SKIP() << "needs Xvfb, xdotool and ImageMagick's import (scripts/setup.sh installs them)";
  const std::string dir = test::TempDir("WindowViewer");
  Xvfb server(xvfb, dir);
  const std::string display = server.DisplayName(15);
  ASSERT_FALSE(display.empty()) << "Xvfb did not report a display within 15 s:\n" << server.Log();

  test::Process launch({test::Program("aura-launch"), "-n", "2", "--display", "--window", "--out", dir + "/frames",
                        "--config", writeConfig(dir), "--", "aura-volume", "--volume", writeVolume(dir), "--tf",
                        "grayscale", "--frames", "1000000", "--eye", "0", "-3.6", "1", "--print-camera", "--quiet"},
                       dir + "/launch.log", {"DISPLAY=" + display});
  struct Stop {  // a failed check leaves no session behind
    test::Process& p;
    ~Stop() {
      p.Kill(SIGTERM);
      p.Wait(15);
    }
  } stop{launch};

  const ShownWindow probe(display, "");
  const test::CommandResult found = probe.X("xdotool search --sync --name '^" + std::string(kTitle) + ":'");
  ASSERT_EQ(found.status, 0) << "no window within 20 s: " << found.output << "\n" << launch.Log();
  const ShownWindow window(display, found.output.substr(0, found.output.find('\n')));
  ASSERT_GE(window.FrameAfter(2, 30), 3) << "the window's title names no frame after 2:\n" << launch.Log();

  // 40 pixels right at 0.01 rad per pixel: the eye turns by -0.4 rad about z.
  const test::CommandResult drag =
      window.X("xdotool mousemove --window " + window.Id() + " 44 64 mousedown 1 mousemove --window " + window.Id() +
               " 54 64 mousemove --window " + window.Id() + " 69 64 mousemove --window " + window.Id() +
               " 84 64 mouseup 1");
  ASSERT_EQ(drag.status, 0) << drag.output;
  const double expected[3] = {3.6 * std::sin(-0.4), -3.6 * std::cos(-0.4), 1};
  long long moved = -1;
  double eye[3] = {0, 0, 0};
  const auto end = Clock::now() + std::chrono::seconds(20);
  auto close = [&] {
    return std::abs(eye[0] - expected[0]) < 1e-3 && std::abs(eye[1] - expected[1]) < 1e-3 &&
           std::abs(eye[2] - expected[2]) < 1e-3;
  };
  while (!(lastCamera(launch.Log(), &moved, eye) && close()) && Clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(close()) << "the master's camera is not at " << expected[0] << " " << expected[1] << " "
                       << expected[2] << ":\n" << launch.Log();

  // A frame the turned camera rendered (frame `moved` on), in the window and
  // in the display's PNG. The title names a frame just before its swap: the
  // window may still show the one before.
  const long long first = window.FrameAfter(moved, 20) - 1;
  ASSERT_GE(first, moved) << launch.Log();
  const std::string shot = dir + "/window.png";
  const test::CommandResult grab = window.X(import + " -window " + window.Id() + " png24:" + shot);
  ASSERT_EQ(grab.status, 0) << grab.output;
  const long long last = window.Frame();
  ASSERT_GT(window.FrameAfter(last, 20), last) << "the window stopped at frame " << last;  // last's PNG is written
  const Image screenshot = Image::ReadPng(shot);
  test::ImageDiff best;
  best.max = 2;
  long long match = -1;
  for (long long f = first; f <= last; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "/frames/frame_%04lld.png", f);
    const Image frame = Image::ReadPng(dir + name);
    ASSERT_EQ(screenshot.Width(), frame.Width());
    ASSERT_EQ(screenshot.Height(), frame.Height());
    const test::ImageDiff d = test::Compare(screenshot, frame, 3);
    if (d.max < best.max) best = d, match = f;
  }
  // A plain copy of 8-bit pixels: at most one step of rounding apart.
  EXPECT_LE(best.max, 1.5 / 255) << "frames " << first << ".." << last << ": " << best.Where() << ", mean "
                                 << best.mean;
  Color brightest;
  for (unsigned y = 0; y < screenshot.Height(); ++y)
    for (unsigned x = 0; x < screenshot.Width(); ++x)
      if (screenshot.At(x, y).r > brightest.r) brightest = screenshot.At(x, y);
  EXPECT_GT(brightest.r, 0.2f) << "the window shows a black frame";
  double fps = 0;
  EXPECT_GE(window.Frame(&fps), last);
  EXPECT_GT(fps, 0) << "the title says no frame rate";
  std::printf("window: camera turned in frame %lld, screenshot = frame %lld (max diff %.4f), %.1f fps\n", moved,
              match, best.max, fps);

  ASSERT_TRUE(requestClose(display, std::stoul(window.Id())));
  ASSERT_EQ(launch.Wait(30), 0) << launch.Log();
  const std::string log = launch.Log();
  EXPECT_NE(log.find("aura-display: the window was closed; ending the session"), std::string::npos) << log;
  EXPECT_NE(log.find("aura-display: input-to-display latency over"), std::string::npos) << log;
  EXPECT_EQ(log.find("still connected"), std::string::npos) << log;
}

// Closed before any master came: the display ends at once, with status 0.
TEST(WindowViewer, closingTheWindowOfADisplayWithoutAMasterEndsIt) {
  const std::string xvfb = whereIs("Xvfb"), xdotool = whereIs("xdotool");
  if (xvfb.empty() || xdotool.empty()) GTEST_SKIP() << "needs Xvfb and xdotool (scripts/setup.sh installs them)";
  const std::string dir = test::TempDir("WindowViewerAlone");
  Xvfb server(xvfb, dir);
  const std::string display = server.DisplayName(15);
  ASSERT_FALSE(display.empty()) << server.Log();
  test::Process aura({test::Program("aura-display"), "--config", writeConfig(dir), "--set", "Display.mode=window",
                      "--set", "Renderer.context=glfw"},
                     dir + "/display.log", {"DISPLAY=" + display});
  const test::CommandResult found = ShownWindow(display, "").X("xdotool search --sync --name '^" +
                                                              std::string(kTitle) + ": waiting for the first frame'");
  ASSERT_EQ(found.status, 0) << found.output << aura.Log();
  ASSERT_TRUE(requestClose(display, std::stoul(found.output)));
  EXPECT_EQ(aura.Wait(10), 0) << aura.Log();
  EXPECT_NE(aura.Log().find("aura-display: the window was closed; ending the session"), std::string::npos)
      << aura.Log();
}

// Polls until an event of `kind` comes (up to 5 s); the events seen.
std::vector<InputEvent> pollFor(WindowViewer& viewer, InputEvent::Kind kind) {
  std::vector<InputEvent> seen;
  for (int i = 0; i < 250; ++i) {
    for (const InputEvent& e : viewer.Poll()) seen.push_back(e);
    for (const InputEvent& e : seen)
      if (e.kind == kind) return seen;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return seen;
}

// The viewer alone, in this process: a 64x32 frame scaled to the 128x128
// window, the pointer in image pixels, the last frame again after the window
// was unmapped and mapped, and the close.
TEST(WindowViewer, scalesTheFrameAndThePointerRedrawsAndCloses) {
  const std::string xvfb = whereIs("Xvfb"), xdotool = whereIs("xdotool"), import = whereIs("import");
  if (xvfb.empty() || xdotool.empty() || import.empty())
    GTEST_SKIP() << "needs Xvfb, xdotool and ImageMagick's import (scripts/setup.sh installs them)";
  const std::string dir = test::TempDir("WindowViewerUnit");
  Xvfb server(xvfb, dir);
  const std::string display = server.DisplayName(15);
  ASSERT_FALSE(display.empty()) << server.Log();
  const char* before = std::getenv("DISPLAY");
  const std::string previous = before ? before : "";
  ::setenv("DISPLAY", display.c_str(), 1);  // glfwInit reads it
  struct Restore {
    const std::string& value;
    bool had;
    ~Restore() { had ? ::setenv("DISPLAY", value.c_str(), 1) : ::unsetenv("DISPLAY"); }
  } restore{previous, before != nullptr};

  Config config;
  config.display.width = config.display.height = 128;
  config.display.title = "AuraViewerUnit";
  WindowViewer viewer(config);
  Image frame(Image::Format::RGBA8, 64, 32);
  for (unsigned y = 0; y < 32; ++y)  // rows bottom-up: the top half blue, the bottom red
    for (unsigned x = 0; x < 64; ++x) frame.Set(x, y, y >= 16 ? Color(0, 0, 1, 1) : Color(1, 0, 0, 1));
  viewer.Show(5, frame);
  const test::CommandResult found =
      ShownWindow(display, "").X("xdotool search --sync --name '^AuraViewerUnit: frame 5, 0.0 fps$'");
  ASSERT_EQ(found.status, 0) << found.output;
  const ShownWindow window(display, found.output.substr(0, found.output.find('\n')));
  const std::string shot = dir + "/window.png";
  auto grab = [&] {
    const test::CommandResult r = window.X(import + " -window " + window.Id() + " png24:" + shot);
    EXPECT_EQ(r.status, 0) << r.output;
    return Image::ReadPng(shot);
  };
  auto shownRight = [](const Image& s) {  // away from the blended middle rows
    return s.Width() == 128 && s.Height() == 128 && s.At(10, 10) == Color(1, 0, 0, 1) &&
           s.At(120, 50) == Color(1, 0, 0, 1) && s.At(10, 120) == Color(0, 0, 1, 1) &&
           s.At(120, 80) == Color(0, 0, 1, 1);
  };
  EXPECT_TRUE(shownRight(grab()));

  ASSERT_EQ(window.X("xdotool mousemove --window " + window.Id() + " 64 96").status, 0);
  const std::vector<InputEvent> moved = pollFor(viewer, InputEvent::Kind::MouseMove);
  ASSERT_FALSE(moved.empty());
  EXPECT_EQ(moved.back().kind, InputEvent::Kind::MouseMove);
  EXPECT_EQ(moved.back().x, 32);  // 64 of 128 window pixels: 32 of 64 image pixels
  EXPECT_EQ(moved.back().y, 24);  // 96 of 128: 24 of 32
  for (const InputEvent& e : moved) EXPECT_NE(e.kind, InputEvent::Kind::Resize);

  ASSERT_EQ(window.X("xdotool windowunmap --sync " + window.Id() + " windowmap --sync " + window.Id()).status, 0);
  bool redrawn = false;
  for (int i = 0; i < 25 && !redrawn; ++i) {
    viewer.Poll();
    redrawn = shownRight(grab());
  }
  EXPECT_TRUE(redrawn) << "the remapped window did not show the frame again";

  ASSERT_TRUE(requestClose(display, std::stoul(window.Id())));
  const std::vector<InputEvent> closing = pollFor(viewer, InputEvent::Kind::Close);
  ASSERT_FALSE(closing.empty());
  EXPECT_EQ(closing.back().kind, InputEvent::Kind::Close);
  EXPECT_TRUE(viewer.Closed());
  EXPECT_TRUE(viewer.Poll().empty());
}

TEST(WindowViewer, withoutAnXServerTheDisplaySaysSo) {
  test::Process aura({test::Program("aura-display"), "--set", "Display.mode=window", "--set", "Renderer.context=glfw"},
                     test::TempDir("WindowViewerNoX") + "/display.log", {"DISPLAY=", "WAYLAND_DISPLAY="});
  EXPECT_EQ(aura.Wait(20), 1) << aura.Log();
  EXPECT_NE(aura.Log().find("aura-display: error: glfw: cannot create a window (no DISPLAY?)"), std::string::npos)
      << aura.Log();
}

}  // namespace
}  // namespace aura
