// The issue's own command under Xvfb: `aura-launch -n 4 --display --set
// Display.mode=window`, the window on the display alone, a drag by xdotool
// that orbits the master's camera, a grab of the window that shows the
// composited frame, and the S key, whose screenshot the display writes from it.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <thread>

#include "aura/Image.h"
#include "support/XvfbSupport.h"  // last: Xlib's macros

namespace aura {
namespace {

using test::ShownWindow;
using test::WhereIs;

const char* const kTitle = "AuraWindowSession";

// The frame of the display's first "aura-display: screenshot: PATH" line
// within `seconds`, -1 if none; its path.
long long screenshotLine(const test::Process& launch, double seconds, std::string* path) {
  const std::regex line("aura-display: screenshot: (\\S*screenshot_([0-9]+)\\.png)\n");
  const auto end = test::XClock::now() + std::chrono::duration<double>(seconds);
  do {
    std::smatch m;
    const std::string log = launch.Log();
    if (std::regex_search(log, m, line)) {
      *path = m[1].str();
      return std::stoll(m[2].str());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } while (test::XClock::now() < end);
  return -1;
}

TEST(WindowSession, theIssuesCommandWithFourSlavesOrbitsAndTheDisplayTakesTheScreenshot) {
  const std::string xvfb = WhereIs("Xvfb"), xdotool = WhereIs("xdotool"), import = WhereIs("import");
  if (xvfb.empty() || xdotool.empty() || import.empty())
    GTEST_SKIP() << "needs Xvfb, xdotool and ImageMagick's import (scripts/setup.sh installs them)";
  const std::string dir = test::TempDir("WindowSession");
  test::Xvfb server(xvfb, dir);
  const std::string display = server.DisplayName(15);
  ASSERT_FALSE(display.empty()) << "Xvfb did not report a display within 15 s:\n" << server.Log();

  test::Process launch({test::Program("aura-launch"), "-n", "4", "--display", "--set", "Display.mode=window", "--out",
                        dir + "/frames", "--config", test::WriteWindowConfig(dir, kTitle), "--", "aura-volume",
                        "--volume", test::WriteWindowVolume(dir), "--tf", "grayscale", "--frames", "1000000", "--eye",
                        "0", "-3.6", "1", "--print-camera", "--quiet"},
                       dir + "/launch.log", {"DISPLAY=" + display});
  const test::StopOnExit stop{launch};

  test::CommandResult found;
  const ShownWindow window = ShownWindow::Find(display, kTitle, ":", &found);
  ASSERT_EQ(found.status, 0) << "no window within 20 s: " << found.output << "\n" << launch.Log();
  ASSERT_GE(window.FrameAfter(2, 60), 3) << "the window's title names no frame after 2:\n" << launch.Log();
  // One window: the master and the slaves ignore Display.mode.
  const test::CommandResult all = window.X("xdotool search --name '^" + std::string(kTitle) + "'");
  EXPECT_EQ(std::count(all.output.begin(), all.output.end(), '\n'), 1) << all.output;

  // 40 pixels left at 0.01 rad per pixel: the eye turns by +0.4 rad about z.
  const std::string at = "mousemove --window " + window.Id();
  ASSERT_EQ(window.X("xdotool " + at + " 84 64 mousedown 1 " + at + " 74 64 " + at + " 59 64 " + at +
                     " 44 64 mouseup 1")
                .status,
            0);
  const double expected[3] = {3.6 * std::sin(0.4), -3.6 * std::cos(0.4), 1};
  long long moved = -1;
  ASSERT_TRUE(test::CameraReaches(launch, expected, 30, &moved))
      << "the master's camera is not at " << expected[0] << " " << expected[1] << " " << expected[2] << ":\n"
      << launch.Log();

  // The window shows the four slaves' composite of the turned camera: a grab
  // of it is one of the display's PNGs from frame `moved` on.
  const test::WindowGrab g = test::GrabAndMatch(window, import, dir, moved);
  ASSERT_TRUE(g.ok) << g.why << "\n" << launch.Log();
  EXPECT_LE(g.best.max, 1.5 / 255) << "frames " << g.first << ".." << g.last << ": " << g.best.Where();
  std::printf("window (4 slaves): camera turned in frame %lld, grab = frame %lld (max diff %.4f)\n", moved, g.match,
              g.best.max);

  // S through the display: the KeyReactor asks, the display writes its frame.
  ASSERT_EQ(window.X("xdotool key --window " + window.Id() + " s").status, 0);
  std::string path;
  const long long shot = screenshotLine(launch, 30, &path);
  ASSERT_GT(shot, moved) << "no screenshot of a frame after the drag:\n" << launch.Log();
  EXPECT_EQ(std::filesystem::path(path).parent_path(), std::filesystem::path(dir + "/frames")) << path;
  char name[32];
  std::snprintf(name, sizeof name, "/frames/frame_%04lld.png", shot);
  ASSERT_GT(window.FrameAfter(shot, 20), shot) << launch.Log();  // its frame's PNG is written
  const Image screenshot = Image::ReadPng(path), composited = Image::ReadPng(dir + name);
  ASSERT_EQ(screenshot.Width(), 128u);
  ASSERT_EQ(screenshot.Height(), 128u);
  EXPECT_EQ(test::Compare(screenshot, composited).max, 0) << "the screenshot is not the display's frame " << shot;
  EXPECT_EQ(launch.Log().find("has no image"), std::string::npos) << launch.Log();

  ASSERT_TRUE(test::RequestClose(display, std::stoul(window.Id())));
  ASSERT_EQ(launch.Wait(30), 0) << launch.Log();
  EXPECT_NE(launch.Log().find("aura-display: the window was closed; ending the session"), std::string::npos)
      << launch.Log();
}

}  // namespace
}  // namespace aura
