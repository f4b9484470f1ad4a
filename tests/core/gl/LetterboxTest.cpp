// Where the window puts a frame of another aspect, and where the pointer
// lands in it.
#include "core/gl/Letterbox.h"

#include <gtest/gtest.h>

namespace aura {
namespace {

TEST(Letterbox, aWideFrameGetsBarsAboveAndBelowATallOneBeside) {
  const Letterbox wide = Letterbox::Fit(64, 32, 128, 128);
  EXPECT_EQ(wide.x, 0);
  EXPECT_EQ(wide.y, 32);
  EXPECT_EQ(wide.width, 128);
  EXPECT_EQ(wide.height, 64);
  const Letterbox tall = Letterbox::Fit(100, 200, 400, 300);
  EXPECT_EQ(tall.x, 125);
  EXPECT_EQ(tall.y, 0);
  EXPECT_EQ(tall.width, 150);
  EXPECT_EQ(tall.height, 300);
  const Letterbox same = Letterbox::Fit(64, 64, 128, 128);  // only scaled
  EXPECT_EQ(same.x, 0);
  EXPECT_EQ(same.y, 0);
  EXPECT_EQ(same.width, 128);
  EXPECT_EQ(same.height, 128);
  const Letterbox none = Letterbox::Fit(0, 0, 128, 96);  // no frame yet: the window
  EXPECT_EQ(none.width, 128);
  EXPECT_EQ(none.height, 96);
}

TEST(Letterbox, thePointerMapsIntoTheImageAndOverABarToItsEdge) {
  const Letterbox box = Letterbox::Fit(64, 32, 128, 128);  // the image at rows 32..96
  double x = 64, y = 80;
  box.ToImage(64, 32, x, y);
  EXPECT_EQ(x, 32);
  EXPECT_EQ(y, 24);
  x = 10, y = 5;  // over the top bar: the image's top edge
  box.ToImage(64, 32, x, y);
  EXPECT_EQ(x, 5);
  EXPECT_EQ(y, 0);
  x = 127, y = 120;  // over the bottom bar: its bottom edge
  box.ToImage(64, 32, x, y);
  EXPECT_EQ(x, 63.5);
  EXPECT_EQ(y, 32);
  x = -20, y = 64;  // left of the window (a drag that left it): the left edge
  box.ToImage(64, 32, x, y);
  EXPECT_EQ(x, 0);
  EXPECT_EQ(y, 16);
}

}  // namespace
}  // namespace aura
