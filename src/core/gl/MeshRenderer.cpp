#include "core/gl/MeshRenderer.h"

#include <glm/gtc/type_ptr.hpp>

#include "core/gl/GpuCache.h"
#include "core/gl/SceneItems.h"
#include "core/gl/View.h"
#include "core/gl/shaders/mesh.frag.h"
#include "core/gl/shaders/mesh.vert.h"

namespace aura {

MeshRenderer::MeshRenderer(const GL& gl) : gl_(gl), program_(gl, shaders::kMeshVert, shaders::kMeshFrag, "mesh") {
  const auto u = [&](const char* name) { return program_.Uniform(name); };
  u_ = {.mvp = u("uMVP"), .model = u("uModel"), .normalMatrix = u("uNormalMatrix"),
        .orthographic = u("uOrthographic"), .eye = u("uEye"), .viewDirection = u("uViewDirection"),
        .diffuse = u("uDiffuse"), .specular = u("uSpecular"), .shininess = u("uShininess"),
        .lightCount = u("uLightCount"), .lightPosition = u("uLightPosition"), .lightColor = u("uLightColor"),
        .lightAmbient = u("uLightAmbient")};
}

void MeshRenderer::Draw(const View& view, const SceneItems& items, GpuCache& cache) {
  if (items.Meshes().empty()) return;
  gl_.DepthMask(GL_TRUE);
  gl_.Disable(GL_DEPTH_CLAMP);
  gl_.UseProgram(program_.Id());
  gl_.Uniform1i(u_.orthographic, view.orthographic);
  gl_.Uniform3fv(u_.eye, 1, glm::value_ptr(view.eye));
  gl_.Uniform3fv(u_.viewDirection, 1, glm::value_ptr(view.direction));
  items.Lights().Upload(gl_, u_.lightCount, u_.lightPosition, u_.lightColor, u_.lightAmbient);
  for (const MeshItem& item : items.Meshes()) {
    const GpuCache::MeshBuffers buffers = cache.Buffers(item.mesh);
    if (buffers.indexCount == 0) continue;
    const glm::mat4 mvp = view.viewProjection * item.model;
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(item.model)));
    gl_.UniformMatrix4fv(u_.mvp, 1, GL_FALSE, glm::value_ptr(mvp));
    gl_.UniformMatrix4fv(u_.model, 1, GL_FALSE, glm::value_ptr(item.model));
    gl_.UniformMatrix3fv(u_.normalMatrix, 1, GL_FALSE, glm::value_ptr(normalMatrix));
    gl_.Uniform3fv(u_.diffuse, 1, glm::value_ptr(item.material.diffuse));
    gl_.Uniform3fv(u_.specular, 1, glm::value_ptr(item.material.specular));
    gl_.Uniform1f(u_.shininess, item.material.shininess);
    gl_.BindVertexArray(buffers.vertexArray);
    gl_.DrawElements(GL_TRIANGLES, buffers.indexCount, GL_UNSIGNED_INT, nullptr);
  }
}

}  // namespace aura
