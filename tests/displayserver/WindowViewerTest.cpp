// The display's window end to end under Xvfb: a two-slave session with
// `aura-launch --display --window`, a drag by xdotool on the window, the
// master's camera, a screenshot of the window (ImageMagick's import) against
// the display's PNG of the frame its title names, and the window's closing,
// by the WM_DELETE_WINDOW a window manager sends, ending the session.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include "aura/Image.h"
#include "displayserver/WindowViewer.h"
#include "support/XvfbSupport.h"  // last: Xlib's macros

namespace aura {
namespace {

using Clock = std::chrono::steady_clock;
using test::ShownWindow;
using test::WhereIs;
using test::Xvfb;

const char* const kTitle = "AuraWindowTest";

TEST(WindowViewer, aDragOrbitsTheCameraTheWindowShowsTheFrameAndClosingEndsTheSession) {
  const std::string xvfb = WhereIs("Xvfb"), xdotool = WhereIs("xdotool"), import = WhereIs("import");
  if (xvfb.empty() || xdotool.empty() || import.empty())
    GTEST_SKIP() << "needs Xvfb, xdotool and ImageMagick's import (scripts/setup.sh installs them)";
  const std::string dir = test::TempDir("WindowViewer");
  Xvfb server(xvfb, dir);
  const std::string display = server.DisplayName(15);
  ASSERT_FALSE(display.empty()) << "Xvfb did not report a display within 15 s:\n" << server.Log();

  test::Process launch({test::Program("aura-launch"), "-n", "2", "--display", "--window", "--out", dir + "/frames",
                        "--config", test::WriteWindowConfig(dir, kTitle), "--", "aura-volume", "--volume", test::WriteWindowVolume(dir), "--tf",
                        "grayscale", "--frames", "1000000", "--eye", "0", "-3.6", "1", "--print-camera", "--quiet"},
                       dir + "/launch.log", {"DISPLAY=" + display});
  const test::StopOnExit stop{launch};

  test::CommandResult found;
  const ShownWindow window = ShownWindow::Find(display, kTitle, ":", &found);
  ASSERT_EQ(found.status, 0) << "no window within 20 s: " << found.output << "\n" << launch.Log();
  ASSERT_GE(window.FrameAfter(2, 30), 3) << "the window's title names no frame after 2:\n" << launch.Log();

  // 40 pixels right at 0.01 rad per pixel: the eye turns by -0.4 rad about z.
  const test::CommandResult drag =
      window.X("xdotool mousemove --window " + window.Id() + " 44 64 mousedown 1 mousemove --window " + window.Id() +
               " 54 64 mousemove --window " + window.Id() + " 69 64 mousemove --window " + window.Id() +
               " 84 64 mouseup 1");
  ASSERT_EQ(drag.status, 0) << drag.output;
  const double expected[3] = {3.6 * std::sin(-0.4), -3.6 * std::cos(-0.4), 1};
  long long moved = -1;
  ASSERT_TRUE(test::CameraReaches(launch, expected, 20, &moved))
      << "the master's camera is not at " << expected[0] << " " << expected[1] << " " << expected[2] << ":\n"
      << launch.Log();

  // A frame the turned camera rendered (frame `moved` on), in the window and
  // in the display's PNG.
  const test::WindowGrab g = test::GrabAndMatch(window, import, dir, moved);
  ASSERT_TRUE(g.ok) << g.why << "\n" << launch.Log();
  const Image& screenshot = g.screenshot;
  // A plain copy of 8-bit pixels: at most one step of rounding apart.
  EXPECT_LE(g.best.max, 1.5 / 255) << "frames " << g.first << ".." << g.last << ": " << g.best.Where() << ", mean "
                                   << g.best.mean;
  Color brightest;
  for (unsigned y = 0; y < screenshot.Height(); ++y)
    for (unsigned x = 0; x < screenshot.Width(); ++x)
      if (screenshot.At(x, y).r > brightest.r) brightest = screenshot.At(x, y);
  EXPECT_GT(brightest.r, 0.2f) << "the window shows a black frame";
  double fps = 0;
  EXPECT_GE(window.Frame(&fps), g.last);
  EXPECT_GT(fps, 0) << "the title says no frame rate";
  std::printf("window: camera turned in frame %lld, screenshot = frame %lld (max diff %.4f), %.1f fps\n", moved,
              g.match, g.best.max, fps);

  ASSERT_TRUE(test::RequestClose(display, std::stoul(window.Id())));
  ASSERT_EQ(launch.Wait(30), 0) << launch.Log();
  const std::string log = launch.Log();
  EXPECT_NE(log.find("aura-display: the window was closed; ending the session"), std::string::npos) << log;
  EXPECT_NE(log.find("aura-display: input-to-display latency over"), std::string::npos) << log;
  EXPECT_EQ(log.find("still connected"), std::string::npos) << log;
}

// Closed before any master came: the display ends at once, with status 0.
TEST(WindowViewer, closingTheWindowOfADisplayWithoutAMasterEndsIt) {
  const std::string xvfb = WhereIs("Xvfb"), xdotool = WhereIs("xdotool");
  if (xvfb.empty() || xdotool.empty()) GTEST_SKIP() << "needs Xvfb and xdotool (scripts/setup.sh installs them)";
  const std::string dir = test::TempDir("WindowViewerAlone");
  Xvfb server(xvfb, dir);
  const std::string display = server.DisplayName(15);
  ASSERT_FALSE(display.empty()) << server.Log();
  test::Process aura({test::Program("aura-display"), "--config", test::WriteWindowConfig(dir, kTitle), "--set",
                      "Display.mode=window", "--set", "Renderer.context=glfw"},
                     dir + "/display.log", {"DISPLAY=" + display});
  test::CommandResult found;
  ShownWindow::Find(display, kTitle, ": waiting for the first frame", &found);
  ASSERT_EQ(found.status, 0) << found.output << aura.Log();
  ASSERT_TRUE(test::RequestClose(display, std::stoul(found.output)));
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

// The viewer alone, in this process: a 64x32 frame letterboxed in the
// 128x128 window (scaled by 2, black bars of 32 rows above and below), the
// pointer in image pixels (over a bar: at the image's edge), the last frame
// again after the window was unmapped and mapped, and the close, which
// releases the button still held.
TEST(WindowViewer, letterboxesTheFrameMapsThePointerRedrawsAndReleasesOnClose) {
  const std::string xvfb = WhereIs("Xvfb"), xdotool = WhereIs("xdotool"), import = WhereIs("import");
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
  test::CommandResult found;
  const ShownWindow window = ShownWindow::Find(display, "AuraViewerUnit", ": frame 5, 0.0 fps$", &found);
  ASSERT_EQ(found.status, 0) << found.output;
  const std::string shot = dir + "/window.png";
  auto grab = [&] {
    const test::CommandResult r = window.X(import + " -window " + window.Id() + " png24:" + shot);
    EXPECT_EQ(r.status, 0) << r.output;
    return Image::ReadPng(shot);
  };
  auto shownRight = [](const Image& s) {  // rows bottom-up, away from the blended ones
    const Color black(0, 0, 0, 1), red(1, 0, 0, 1), blue(0, 0, 1, 1);
    return s.Width() == 128 && s.Height() == 128 && s.At(10, 10) == black && s.At(120, 28) == black &&
           s.At(10, 36) == red && s.At(120, 58) == red && s.At(10, 70) == blue && s.At(120, 92) == blue &&
           s.At(10, 100) == black && s.At(64, 127) == black;
  };
  EXPECT_TRUE(shownRight(grab()));

  ASSERT_EQ(window.X("xdotool mousemove --window " + window.Id() + " 64 80").status, 0);
  const std::vector<InputEvent> moved = pollFor(viewer, InputEvent::Kind::MouseMove);
  ASSERT_FALSE(moved.empty());
  EXPECT_EQ(moved.back().kind, InputEvent::Kind::MouseMove);
  EXPECT_EQ(moved.back().x, 32);  // 64 of 128 window pixels: 32 of 64 image pixels
  EXPECT_EQ(moved.back().y, 24);  // 80 - 32 of the bar above, halved
  for (const InputEvent& e : moved) EXPECT_NE(e.kind, InputEvent::Kind::Resize);
  ASSERT_EQ(window.X("xdotool mousemove --window " + window.Id() + " 10 5").status, 0);
  const std::vector<InputEvent> overBar = pollFor(viewer, InputEvent::Kind::MouseMove);
  ASSERT_FALSE(overBar.empty());
  EXPECT_EQ(overBar.back().x, 5);
  EXPECT_EQ(overBar.back().y, 0);  // over the bar above: the image's top row

  ASSERT_EQ(window.X("xdotool windowunmap --sync " + window.Id() + " windowmap --sync " + window.Id()).status, 0);
  bool redrawn = false;
  for (int i = 0; i < 25 && !redrawn; ++i) {
    viewer.Poll();
    redrawn = shownRight(grab());
  }
  EXPECT_TRUE(redrawn) << "the remapped window did not show the frame again";

  // A drag in progress when the window closes: the release comes first.
  ASSERT_EQ(window.X("xdotool mousedown 1").status, 0);
  const std::vector<InputEvent> pressed = pollFor(viewer, InputEvent::Kind::MouseButton);
  ASSERT_FALSE(pressed.empty());
  EXPECT_EQ(pressed.back().action, 1);
  ASSERT_TRUE(test::RequestClose(display, std::stoul(window.Id())));
  const std::vector<InputEvent> closing = pollFor(viewer, InputEvent::Kind::Close);
  ASSERT_GE(closing.size(), 2u);
  EXPECT_EQ(closing.back().kind, InputEvent::Kind::Close);
  const InputEvent& release = closing[closing.size() - 2];
  EXPECT_EQ(release.kind, InputEvent::Kind::MouseButton);
  EXPECT_EQ(release.key, 0);  // GLFW's left button
  EXPECT_EQ(release.action, 0);
  EXPECT_EQ(release.x, 5);  // where the pointer was
  EXPECT_EQ(release.y, 0);
  EXPECT_GE(release.time, pressed.back().time);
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
