#include "core/gl/VolumeProgram.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <string>

#include "aura/Shape.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "core/gl/GpuCache.h"
#include "core/gl/SceneItems.h"
#include "core/gl/View.h"
#include "core/gl/shaders/volume.glsl.h"

namespace aura {
namespace {

// A sample is fully shaded where the value changes by this fraction of the
// transfer function's span per voxel: at a surface the function shows.
constexpr float kShadedChange = 0.05f;

// The values between the transfer function's first and last point, as a
// part of the texture's normalized range; the whole range without points.
float transferSpan(const TransferFunction& tf, const glm::vec2& range) {
  if (tf.Points().size() < 2) return 1.0f;
  float span = tf.Points().back().value - tf.Points().front().value;
  if (!tf.Normalized()) span /= range.y - range.x;
  return span > 0.0f && span < INFINITY ? std::min(span, 1.0f) : 1.0f;
}

// volume.glsl + body with the features' macros after its #version line.
std::string fragmentSource(const char* body, VolumeFeatures features) {
  std::string source = shaders::kVolumeGlsl;
  const std::size_t line = source.find('\n') + 1;
  source.insert(line, std::string("#define AURA_SHADING ") + (features.shading ? "1" : "0") +
                          "\n#define AURA_PRE_INTEGRATION " + (features.preIntegration ? "1" : "0") + "\n");
  return source + body;
}

}  // namespace

VolumeProgram::VolumeProgram(const GL& gl, const char* vertexSource, const char* fragmentBody, const char* what,
                             VolumeFeatures features)
    : gl_(gl), program_(gl, vertexSource, fragmentSource(fragmentBody, features).c_str(), what) {
  const auto u = [&](const char* name) { return program_.Uniform(name); };
  u_ = {.orthographic = u("uOrthographic"), .ray0 = u("uRay0"), .rayX = u("uRayX"), .rayY = u("uRayY"),
        .eye = u("uEye"), .viewDirection = u("uViewDirection"), .eyeDepth = u("uEyeDepth"),
        .worldToObject = u("uWorldToObject"), .boxMin = u("uBoxMin"), .boxMax = u("uBoxMax"),
        .texMin = u("uTexMin"), .texScale = u("uTexScale"), .transferMap = u("uTransferMap"),
        .preMap = u("uPreMap"), .inverseUnit = u("uInverseUnit"), .voxel = u("uVoxel"),
        .gradientScale = u("uGradientScale"),
        .normalMatrix = u("uNormalMatrix"), .lightCount = u("uLightCount"), .lightPosition = u("uLightPosition"),
        .lightColor = u("uLightColor"), .lightAmbient = u("uLightAmbient"),
        .shadingGradient = u("uShadingGradient")};
  gl_.UseProgram(program_.Id());
  gl_.Uniform1i(u("uVolume"), GpuCache::kVolumeUnit);
  gl_.Uniform1i(u("uTransfer"), GpuCache::kTransferUnit);
  gl_.Uniform1i(u("uBlocks"), GpuCache::kBlockUnit);
  gl_.Uniform1i(u("uPreIntegrated"), GpuCache::kPreIntegratedUnit);
  gl_.Uniform1i(u("uDepth"), GpuCache::kDepthUnit);
  // Value v sits at entry v (n - 1) of an n-entry table: at texel centres.
  const float n = float(GpuCache::kTransferEntries), m = float(GpuCache::kPreIntegratedEntries);
  gl_.Uniform2f(u_.transferMap, (n - 1.0f) / n, 0.5f / n);
  gl_.Uniform2f(u_.preMap, (m - 1.0f) / m, 0.5f / m);
}

void VolumeProgram::SetFrame(const View& view, const LightList& lights) const {
  gl_.UseProgram(program_.Id());
  gl_.Uniform1i(u_.orthographic, view.orthographic);
  gl_.Uniform3fv(u_.ray0, 1, glm::value_ptr(view.ray0));
  gl_.Uniform3fv(u_.rayX, 1, glm::value_ptr(view.rayX));
  gl_.Uniform3fv(u_.rayY, 1, glm::value_ptr(view.rayY));
  gl_.Uniform3fv(u_.eye, 1, glm::value_ptr(view.eye));
  gl_.Uniform3fv(u_.viewDirection, 1, glm::value_ptr(view.direction));
  gl_.Uniform1f(u_.eyeDepth, float(glm::dot(glm::dvec3(view.direction), glm::dvec3(view.eye))));
  lights.Upload(gl_, u_.lightCount, u_.lightPosition, u_.lightColor, u_.lightAmbient);
}

void VolumeProgram::SetVolume(const VolumeItem& item) const {
  const VolumeCube& cube = *item.cube;
  const Box& box = cube.GetBox();
  const Box& texBox = cube.TextureBox();
  const glm::mat4 worldToObject = glm::mat4(glm::inverse(glm::dmat4(item.model)));
  const glm::vec3 texScale = (texBox.max - texBox.min) / (box.max - box.min);
  const glm::vec3 size = glm::vec3(item.texture->Size());
  // A central difference spans two voxels, 2 / (size x texScale) object
  // units (signed: a reversed TextureBox axis flips the gradient).
  const glm::vec3 gradientScale = size * texScale * 0.5f;
  const glm::mat3 normalMatrix = glm::transpose(glm::mat3(worldToObject));
  gl_.UniformMatrix4fv(u_.worldToObject, 1, GL_FALSE, glm::value_ptr(worldToObject));
  gl_.Uniform3fv(u_.boxMin, 1, glm::value_ptr(box.min));
  gl_.Uniform3fv(u_.boxMax, 1, glm::value_ptr(box.max));
  gl_.Uniform3fv(u_.texMin, 1, glm::value_ptr(texBox.min));
  gl_.Uniform3fv(u_.texScale, 1, glm::value_ptr(texScale));
  gl_.Uniform1f(u_.inverseUnit, 1.0f / item.opacityUnit);
  const glm::vec3 voxel = 1.0f / size;
  gl_.Uniform3fv(u_.voxel, 1, glm::value_ptr(voxel));
  gl_.Uniform3fv(u_.gradientScale, 1, glm::value_ptr(gradientScale));
  gl_.UniformMatrix3fv(u_.normalMatrix, 1, GL_FALSE, glm::value_ptr(normalMatrix));
  gl_.Uniform1f(u_.shadingGradient, kShadedChange * transferSpan(*item.transfer, item.texture->ValueRange()));
  gl_.ActiveTexture(GL_TEXTURE0 + GpuCache::kVolumeUnit);
  gl_.BindTexture(GL_TEXTURE_3D, item.textureId);
  gl_.ActiveTexture(GL_TEXTURE0 + GpuCache::kTransferUnit);
  gl_.BindTexture(GL_TEXTURE_1D, item.transferId);
  gl_.ActiveTexture(GL_TEXTURE0 + GpuCache::kBlockUnit);
  gl_.BindTexture(GL_TEXTURE_3D, item.blockId);
  gl_.ActiveTexture(GL_TEXTURE0 + GpuCache::kPreIntegratedUnit);
  gl_.BindTexture(GL_TEXTURE_2D, item.preIntegratedId);
}

}  // namespace aura
