// Example processor plugin: multiplies the frame's colour by a tint, e.g.
//   <Plugin path="build/libaura_tint.so"/>
//   <Viewport type="default"> <Processor name="opengl"/> <Processor name="tint" color="1 0.5 0.5"/>
//                             <Processor name="present"/> </Viewport>
// It reads the render target back into Frame::image (once per frame, as
// present would) and scales the premultiplied RGB, which stays premultiplied.
#include <sstream>

#include "aura/sdk/Frame.h"
#include "aura/sdk/Plugin.h"
#include "aura/sdk/RenderTarget.h"

namespace {

class TintProcessor : public aura::Processor {
 private:
  void doConfigure(aura::ProcessorParams& params, aura::Environment&) override {
    const std::string text = params.String("color", "1 1 1");
    std::istringstream in(text);
    float extra = 0;
    if (!(in >> tint_.r >> tint_.g >> tint_.b) || (in >> extra) || glm::any(glm::lessThan(tint_, glm::vec3(0))) ||
        glm::any(glm::greaterThan(tint_, glm::vec3(1))))
      params.Fail("color", text, "three numbers in [0, 1]");
  }

  void doProcess(aura::Frame& frame) override {
    if (!frame.image) frame.image = frame.target.ReadColor();
    aura::Image& img = *frame.image;
    for (unsigned y = 0; y < img.Height(); ++y)
      for (unsigned x = 0; x < img.Width(); ++x) {
        const aura::Color c = img.At(x, y);
        img.Set(x, y, aura::Color(glm::vec3(c) * tint_, c.a));
      }
  }

  glm::vec3 tint_{1.0f};
};

}  // namespace

AURA_PLUGIN(registry) { registry.add<TintProcessor>("tint"); }
