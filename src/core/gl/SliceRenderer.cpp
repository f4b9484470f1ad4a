#include "core/gl/SliceRenderer.h"

#include <algorithm>
#include <cstddef>
#include <glm/gtc/type_ptr.hpp>
#include <string>

#include "aura/Error.h"
#include "aura/Shape.h"
#include "core/gl/SceneItems.h"
#include "core/gl/View.h"
#include "core/gl/VolumeSlicer.h"
#include "core/gl/shaders/slice.frag.h"
#include "core/gl/shaders/slice.vert.h"

namespace aura {
namespace {

constexpr long long kMaxSlices = 1 << 20;
// Slice polygons are cut from the box grown by this fraction of its largest
// side, so rasterisation never misses a pixel whose sample lies on the box
// boundary; the fragment shader's half-open test decides ownership exactly.
constexpr float kPolygonMargin = 1e-3f;

}  // namespace

SliceRenderer::Uniforms SliceRenderer::locate(const VolumeProgram& program) {
  return {.mvp = program.Uniform("uMVP"), .spacing = program.Uniform("uSpacing")};
}

SliceRenderer::SliceRenderer(const GL& gl)
    : gl_(gl), programs_(gl, shaders::kSliceVert, shaders::kSliceFrag, "slicing", &locate) {
  gl_.GenVertexArrays(1, &array_);
  gl_.GenBuffers(1, &buffer_);
  gl_.BindVertexArray(array_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, buffer_);
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(SliceVertex),
                          reinterpret_cast<const void*>(offsetof(SliceVertex, position)));
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, sizeof(SliceVertex),
                          reinterpret_cast<const void*>(offsetof(SliceVertex, plane)));
}

SliceRenderer::~SliceRenderer() {
  gl_.DeleteVertexArrays(1, &array_);
  gl_.DeleteBuffers(1, &buffer_);
}

void SliceRenderer::Draw(const View& view, const SceneItems& items, const Config::Renderer& settings) {
  const std::vector<VolumeItem>& volumes = items.Volumes();
  if (volumes.empty()) return;

  // All slices of all volumes go into one buffer, uploaded once.
  vertices_.clear();
  ranges_.clear();
  const double eyeDepth = glm::dot(glm::dvec3(view.direction), glm::dvec3(view.eye));
  for (const VolumeItem& item : volumes) {
    const VolumeCube& cube = *item.cube;
    const Box& box = cube.GetBox();
    const float margin = kPolygonMargin * std::max({box.Size().x, box.Size().y, box.Size().z});
    const VolumeSlicer slicer(Box(box.min - margin, box.max + margin), item.model, view.direction, item.step);
    if (slicer.Count() > kMaxSlices)
      throw RenderError("opengl: a volume needs " + std::to_string(slicer.Count()) + " slices at spacing " +
                        std::to_string(item.step) + ", more than " + std::to_string(kMaxSlices));
    Range range{GLint(vertices_.size())};
    for (int k = slicer.Back(); k >= slicer.Front(); --k) {
      const float plane = VolumeSlicer::PlaneOffset(k, item.step);
      // Whole planes lie before the near or beyond the far plane: dropped
      // here by the same test in every brick, never clipped differently.
      const double depth = double(plane) - eyeDepth;
      if (depth <= view.nearPlane || depth >= view.farPlane) continue;
      const SlicePolygon polygon = slicer.Slice(k);
      for (unsigned i = 1; i + 1 < polygon.count; ++i) {
        vertices_.push_back({polygon.vertices[0], plane});
        vertices_.push_back({polygon.vertices[i], plane});
        vertices_.push_back({polygon.vertices[i + 1], plane});
      }
    }
    range.count = GLsizei(vertices_.size()) - range.first;
    ranges_.push_back(range);
  }
  if (vertices_.empty()) return;
  gl_.BindBuffer(GL_ARRAY_BUFFER, buffer_);
  gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices_.size() * sizeof(SliceVertex)), vertices_.data(),
                 GL_STREAM_DRAW);

  const auto& [program, u] = programs_.For(settings);
  program.SetFrame(view, items.Lights());
  gl_.BindVertexArray(array_);
  gl_.Enable(GL_BLEND);
  gl_.BlendEquationSeparate(GL_FUNC_ADD, GL_FUNC_ADD);
  gl_.BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl_.DepthMask(GL_FALSE);
  // Planes outside near..far were dropped above; clamping keeps the rest whole.
  gl_.Enable(GL_DEPTH_CLAMP);
  // shaders/slice.frag rebuilds the sample point from the pixel centre and
  // the slice's global plane instead of taking the interpolated polygon
  // position: then every brick of a volume computes the same point, bit for
  // bit, for every pixel and plane, and the half-open box test gives each
  // sample to exactly one brick. (Rasterised positions depend on the
  // polygon, which differs per brick.)
  for (std::size_t i = 0; i < volumes.size(); ++i) {
    if (ranges_[i].count == 0) continue;
    const VolumeItem& item = volumes[i];
    program.SetVolume(item);
    const glm::mat4 mvp = view.viewProjection * item.model;
    gl_.UniformMatrix4fv(u.mvp, 1, GL_FALSE, glm::value_ptr(mvp));
    gl_.Uniform1f(u.spacing, item.step);
    gl_.DrawArrays(GL_TRIANGLES, ranges_[i].first, ranges_[i].count);
  }
}

}  // namespace aura
