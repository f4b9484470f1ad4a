// The GL copies of a scene's 3D textures, transfer functions and meshes.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <map>
#include <memory>
#include <vector>

#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "core/gl/GL.h"

namespace aura {

class BlockGrid;
class Shape;

// Each object is uploaded on first use and again only when it changes; its
// copy is dropped by Prune() once the object is destroyed, so a freed
// address cannot alias a new object's entry. Uploads bind textures on the
// units below, where the volume renderers read them, and a new mesh's
// vertex array.
// Needs its context current for every call, the destructor included.
class GpuCache {
 public:
  // Texture units: the volume, its 1D transfer table, its empty-space
  // blocks, its pre-integrated table; kDepthUnit is the renderers' own.
  static constexpr unsigned kVolumeUnit = 0, kTransferUnit = 1, kBlockUnit = 2, kPreIntegratedUnit = 3,
                            kDepthUnit = 4, kUnits = 5;
  static constexpr unsigned kTransferEntries = 4096;  // of every 1D transfer table
  static constexpr unsigned kPreIntegratedEntries = 512;  // per side of every pre-integrated table

  struct MeshBuffers {
    GLuint vertexArray = 0;  // positions at attribute 0, normals at 1, and the indices
    GLsizei indexCount = 0;  // GL_UNSIGNED_INT triangles
  };

  explicit GpuCache(const GL& gl);
  ~GpuCache();
  GpuCache(const GpuCache&) = delete;
  GpuCache& operator=(const GpuCache&) = delete;

  // The 3D texture of texture, linear and clamped to edge, again when its
  // Revision() changes. RenderError beyond GL_MAX_3D_TEXTURE_SIZE.
  GLuint Texture3D(const std::shared_ptr<Texture>& texture);
  // The 1D RGBA32F table of tf over values range.x..range.y (tf->Table),
  // again when the function's revision or contents change.
  GLuint TransferTable(const std::shared_ptr<TransferFunction>& tf, const glm::vec2& range);
  // The 2D RGBA32F table of PreIntegrate(tf->Table(range, kPreIntegratedEntries)).
  GLuint PreIntegratedTable(const std::shared_ptr<TransferFunction>& tf, const glm::vec2& range);
  // The R8UI 3D texture of BlockGrid(*texture).Classify() under the alphas
  // of tf's 1D table, or of its pre-integrated one: each block's skip
  // radius, 0 where the transfer function may show something. Reclassified
  // when either changes.
  GLuint BlockTexture(const std::shared_ptr<Texture>& texture, const std::shared_ptr<TransferFunction>& tf,
                      const glm::vec2& range, bool preIntegrated);
  // The buffers of a Mesh shape, made once per shape.
  MeshBuffers Buffers(const std::shared_ptr<Shape>& shape);
  // Deletes the copies of the objects that no longer exist.
  void Prune();

 private:
  struct TextureEntry {
    std::weak_ptr<Texture> owner;
    std::uint64_t revision = 0;
    glm::uvec3 size{0};
    Texture::Format format = Texture::Format::R8;
    GLuint id = 0;
  };
  struct TransferKey {
    const TransferFunction* tf;
    float lo, hi;
    bool operator<(const TransferKey& o) const;
  };
  struct TransferEntry {
    std::weak_ptr<TransferFunction> owner;
    std::uint64_t revision = 0;
    TransferFunction copy;  // revisions can repeat after an assignment; contents cannot lie
    GLuint id = 0, preIntegratedId = 0;
    std::vector<float> alphas, preIntegratedAlphas;  // what block classification reads
    std::uint64_t generation = 0;                    // bumped whenever the tables change
  };
  struct BlockKey {
    const Texture* texture;
    const TransferFunction* tf;
    float lo, hi;
    bool preIntegrated;
    bool operator<(const BlockKey& o) const;
  };
  struct BlockEntry {
    std::weak_ptr<Texture> owner;
    std::weak_ptr<TransferFunction> tfOwner;  // a classification outlives neither
    std::uint64_t revision = 0, generation = ~std::uint64_t(0);
    std::shared_ptr<const BlockGrid> grid;  // shared by the entries of one texture revision
    GLuint id = 0;
  };
  struct MeshEntry {
    std::weak_ptr<Shape> owner;
    GLuint vertices = 0, indices = 0;
    MeshBuffers buffers;
  };

  TransferEntry& transfer(const std::shared_ptr<TransferFunction>& tf, const glm::vec2& range);
  std::shared_ptr<const BlockGrid> grid(const std::shared_ptr<Texture>& texture);
  void deleteTexture(GLuint& id) const;
  void deleteTransfer(TransferEntry& t) const;
  void deleteMesh(MeshEntry& m) const;

  const GL& gl_;
  GLint max3DSize_ = 0;
  std::map<const Texture*, TextureEntry> textures_;
  std::map<TransferKey, TransferEntry> transfers_;
  std::map<BlockKey, BlockEntry> blocks_;
  std::map<const Shape*, MeshEntry> meshes_;
};

}  // namespace aura
