#include "core/gl/GpuCache.h"

#include <algorithm>
#include <string>
#include <tuple>
#include <vector>

#include "aura/Error.h"
#include "aura/Shape.h"
#include "core/gl/BlockGrid.h"
#include "core/gl/PreIntegration.h"

namespace aura {
namespace {

struct TextureFormat {
  GLenum internal, format, type;
};

TextureFormat glFormat(Texture::Format f) {
  switch (f) {
    case Texture::Format::R8:
      return {GL_R8, GL_RED, GL_UNSIGNED_BYTE};
    case Texture::Format::R16:
      return {GL_R16, GL_RED, GL_UNSIGNED_SHORT};
    case Texture::Format::R32F:
      return {GL_R32F, GL_RED, GL_FLOAT};
    case Texture::Format::RGBA8:
      return {GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE};
    case Texture::Format::RGBA32F:
      return {GL_RGBA32F, GL_RGBA, GL_FLOAT};
  }
  return {GL_R8, GL_RED, GL_UNSIGNED_BYTE};
}

std::string sizeText(const glm::uvec3& size) {
  return std::to_string(size.x) + "x" + std::to_string(size.y) + "x" + std::to_string(size.z);
}

// An entry is gone with its owner, and a block classification also with
// the transfer function it was made for.
template <class Entry>
bool expired(const Entry& e) {
  if constexpr (requires { e.tfOwner; }) return e.owner.expired() || e.tfOwner.expired();
  return e.owner.expired();
}

// Erases the entries that are gone, once release(entry) has freed its GL objects.
template <class Map, class Release>
void pruneExpired(Map& map, Release release) {
  for (auto it = map.begin(); it != map.end();) {
    if (!expired(it->second)) {
      ++it;
      continue;
    }
    release(it->second);
    it = map.erase(it);
  }
}

void setLinearClamped(const GL& gl, GLenum target) {
  gl.TexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(target, GL_TEXTURE_MAX_LEVEL, 0);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T}) gl.TexParameteri(target, wrap, GL_CLAMP_TO_EDGE);
}

}  // namespace

bool GpuCache::BlockKey::operator<(const BlockKey& o) const {
  return std::tie(texture, tf, lo, hi, preIntegrated) < std::tie(o.texture, o.tf, o.lo, o.hi, o.preIntegrated);
}

bool GpuCache::TransferKey::operator<(const TransferKey& o) const {
  return std::tie(tf, lo, hi) < std::tie(o.tf, o.lo, o.hi);
}

GpuCache::GpuCache(const GL& gl) : gl_(gl) { gl_.GetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3DSize_); }

GpuCache::~GpuCache() {
  for (auto& [key, t] : textures_) deleteTexture(t.id);
  for (auto& [key, t] : transfers_) deleteTransfer(t);
  for (auto& [key, b] : blocks_) deleteTexture(b.id);
  for (auto& [key, m] : meshes_) deleteMesh(m);
}

GLuint GpuCache::Texture3D(const std::shared_ptr<Texture>& texture) {
  TextureEntry& cached = textures_[texture.get()];
  const bool sameObject = !cached.owner.expired() && cached.owner.lock() == texture;
  if (sameObject && cached.revision == texture->Revision() && cached.id != 0) return cached.id;

  const glm::uvec3 size = texture->Size();
  if (std::max({size.x, size.y, size.z}) > unsigned(max3DSize_))
    throw RenderError("opengl: a " + sizeText(size) + " 3D texture exceeds GL_MAX_3D_TEXTURE_SIZE " +
                      std::to_string(max3DSize_));
  const TextureFormat f = glFormat(texture->GetFormat());
  const bool reuse = sameObject && cached.id != 0 && cached.size == size && cached.format == texture->GetFormat();
  if (!cached.id) gl_.GenTextures(1, &cached.id);
  gl_.ActiveTexture(GL_TEXTURE0 + kVolumeUnit);
  gl_.BindTexture(GL_TEXTURE_3D, cached.id);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (reuse) {
    gl_.TexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, 0, GLsizei(size.x), GLsizei(size.y), GLsizei(size.z), f.format,
                      f.type, texture->Data().data());
  } else {
    gl_.TexImage3D(GL_TEXTURE_3D, 0, GLint(f.internal), GLsizei(size.x), GLsizei(size.y), GLsizei(size.z), 0,
                   f.format, f.type, texture->Data().data());
    gl_.TexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl_.TexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl_.TexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, 0);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      gl_.TexParameteri(GL_TEXTURE_3D, wrap, GL_CLAMP_TO_EDGE);
  }
  CheckGLError(gl_, "opengl: uploading a " + sizeText(size) + " 3D texture");
  cached.owner = texture;
  cached.revision = texture->Revision();
  cached.size = size;
  cached.format = texture->GetFormat();
  return cached.id;
}

GpuCache::TransferEntry& GpuCache::transfer(const std::shared_ptr<TransferFunction>& tf, const glm::vec2& range) {
  TransferEntry& cached = transfers_[TransferKey{tf.get(), range.x, range.y}];
  const bool sameObject = !cached.owner.expired() && cached.owner.lock() == tf;
  if (sameObject && cached.id != 0 && cached.revision == tf->Revision() && cached.copy == *tf) return cached;

  const std::vector<Color> table = tf->Table(range.x, range.y, kTransferEntries);
  const bool fresh = cached.id == 0;
  if (fresh) gl_.GenTextures(1, &cached.id);
  gl_.ActiveTexture(GL_TEXTURE0 + kTransferUnit);
  gl_.BindTexture(GL_TEXTURE_1D, cached.id);
  if (fresh) {
    gl_.TexImage1D(GL_TEXTURE_1D, 0, GL_RGBA32F, GLsizei(kTransferEntries), 0, GL_RGBA, GL_FLOAT, table.data());
    setLinearClamped(gl_, GL_TEXTURE_1D);
  } else {
    gl_.TexSubImage1D(GL_TEXTURE_1D, 0, 0, GLsizei(kTransferEntries), GL_RGBA, GL_FLOAT, table.data());
  }
  CheckGLError(gl_, "opengl: uploading a transfer function");
  cached.alphas.resize(table.size());
  std::transform(table.begin(), table.end(), cached.alphas.begin(), [](const Color& c) { return c.a; });
  cached.preIntegratedAlphas.clear();  // made again on demand
  cached.owner = tf;
  cached.revision = tf->Revision();
  cached.copy = *tf;
  ++cached.generation;
  return cached;
}

GLuint GpuCache::TransferTable(const std::shared_ptr<TransferFunction>& tf, const glm::vec2& range) {
  return transfer(tf, range).id;
}

GLuint GpuCache::PreIntegratedTable(const std::shared_ptr<TransferFunction>& tf, const glm::vec2& range) {
  TransferEntry& cached = transfer(tf, range);
  if (!cached.preIntegratedAlphas.empty()) return cached.preIntegratedId;
  const std::vector<glm::vec4> table = PreIntegrate(tf->Table(range.x, range.y, kPreIntegratedEntries));
  const bool fresh = cached.preIntegratedId == 0;
  if (fresh) gl_.GenTextures(1, &cached.preIntegratedId);
  gl_.ActiveTexture(GL_TEXTURE0 + kPreIntegratedUnit);
  gl_.BindTexture(GL_TEXTURE_2D, cached.preIntegratedId);
  const auto n = GLsizei(kPreIntegratedEntries);
  if (fresh) {
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, n, n, 0, GL_RGBA, GL_FLOAT, table.data());
    setLinearClamped(gl_, GL_TEXTURE_2D);
  } else {
    gl_.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, n, n, GL_RGBA, GL_FLOAT, table.data());
  }
  CheckGLError(gl_, "opengl: uploading a pre-integrated transfer function");
  // The diagonal holds each entry's own extinction: zero exactly where the 1D entry is clear.
  cached.preIntegratedAlphas.resize(kPreIntegratedEntries);
  for (unsigned i = 0; i < kPreIntegratedEntries; ++i)
    cached.preIntegratedAlphas[i] = table[std::size_t(i) * kPreIntegratedEntries + i].a;
  ++cached.generation;
  return cached.preIntegratedId;
}

std::shared_ptr<const BlockGrid> GpuCache::grid(const std::shared_ptr<Texture>& texture) {
  // Any block entry of this texture revision already holds its grid.
  for (const auto& [key, entry] : blocks_)
    if (key.texture == texture.get() && entry.grid && entry.owner.lock() == texture &&
        entry.revision == texture->Revision())
      return entry.grid;
  return std::make_shared<const BlockGrid>(*texture);
}

GLuint GpuCache::BlockTexture(const std::shared_ptr<Texture>& texture, const std::shared_ptr<TransferFunction>& tf,
                              const glm::vec2& range, bool preIntegrated) {
  if (preIntegrated) PreIntegratedTable(tf, range);
  TransferEntry& table = transfer(tf, range);
  BlockEntry& cached = blocks_[BlockKey{texture.get(), tf.get(), range.x, range.y, preIntegrated}];
  const bool sameTexture = !cached.owner.expired() && cached.owner.lock() == texture &&
                           cached.revision == texture->Revision();
  const bool sameTransfer = !cached.tfOwner.expired() && cached.tfOwner.lock() == tf &&
                            cached.generation == table.generation;
  if (cached.id != 0 && sameTexture && sameTransfer) return cached.id;
  if (!sameTexture || !cached.grid) cached.grid = grid(texture);
  const std::vector<std::uint8_t> radius =
      cached.grid->Classify(preIntegrated ? table.preIntegratedAlphas : table.alphas);
  const glm::uvec3 size = cached.grid->Size();
  if (cached.id) deleteTexture(cached.id);  // the grid's size may have changed
  gl_.GenTextures(1, &cached.id);
  gl_.ActiveTexture(GL_TEXTURE0 + kBlockUnit);
  gl_.BindTexture(GL_TEXTURE_3D, cached.id);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl_.TexImage3D(GL_TEXTURE_3D, 0, GL_R8UI, GLsizei(size.x), GLsizei(size.y), GLsizei(size.z), 0, GL_RED_INTEGER,
                 GL_UNSIGNED_BYTE, radius.data());
  gl_.TexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl_.TexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl_.TexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, 0);
  CheckGLError(gl_, "opengl: uploading the empty-space blocks of a " + sizeText(texture->Size()) + " texture");
  cached.owner = texture;
  cached.tfOwner = tf;
  cached.revision = texture->Revision();
  cached.generation = table.generation;
  return cached.id;
}

GpuCache::MeshBuffers GpuCache::Buffers(const std::shared_ptr<Shape>& shape) {
  MeshEntry& cached = meshes_[shape.get()];
  if (cached.buffers.vertexArray != 0 && cached.owner.lock() == shape) return cached.buffers;
  deleteMesh(cached);
  const auto& mesh = static_cast<const Mesh&>(*shape);
  std::vector<float> interleaved;
  interleaved.reserve(mesh.Positions().size() * 6);
  for (std::size_t i = 0; i < mesh.Positions().size(); ++i) {
    const glm::vec3 &p = mesh.Positions()[i], &n = mesh.Normals()[i];
    interleaved.insert(interleaved.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
  }
  gl_.GenVertexArrays(1, &cached.buffers.vertexArray);
  gl_.GenBuffers(1, &cached.vertices);
  gl_.GenBuffers(1, &cached.indices);
  gl_.BindVertexArray(cached.buffers.vertexArray);
  gl_.BindBuffer(GL_ARRAY_BUFFER, cached.vertices);
  gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(interleaved.size() * sizeof(float)), interleaved.data(),
                 GL_STATIC_DRAW);
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, cached.indices);
  gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.Indices().size() * sizeof(std::uint32_t)),
                 mesh.Indices().data(), GL_STATIC_DRAW);
  CheckGLError(gl_, "opengl: uploading a mesh");
  cached.owner = shape;
  cached.buffers.indexCount = GLsizei(mesh.Indices().size());
  return cached.buffers;
}

void GpuCache::Prune() {
  pruneExpired(textures_, [&](TextureEntry& t) { deleteTexture(t.id); });
  pruneExpired(transfers_, [&](TransferEntry& t) { deleteTransfer(t); });
  pruneExpired(blocks_, [&](BlockEntry& b) { deleteTexture(b.id); });
  pruneExpired(meshes_, [&](MeshEntry& m) { deleteMesh(m); });
}

void GpuCache::deleteTexture(GLuint& id) const {
  gl_.DeleteTextures(1, &id);
  id = 0;
}

void GpuCache::deleteTransfer(TransferEntry& t) const {
  deleteTexture(t.id);
  if (t.preIntegratedId) deleteTexture(t.preIntegratedId);
}

void GpuCache::deleteMesh(MeshEntry& m) const {
  if (m.buffers.vertexArray) gl_.DeleteVertexArrays(1, &m.buffers.vertexArray);
  if (m.vertices) gl_.DeleteBuffers(1, &m.vertices);
  if (m.indices) gl_.DeleteBuffers(1, &m.indices);
  m = MeshEntry{};
}

}  // namespace aura
