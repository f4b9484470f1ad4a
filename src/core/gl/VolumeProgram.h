// The part of a volume renderer's program that both methods share: the
// fragment shader is shaders/volume.glsl followed by the method's own, and
// the uniforms that volume.glsl declares are set here (docs/rendering.md).
#pragma once

#include <array>
#include <memory>

#include "aura/Config.h"
#include "core/gl/GL.h"
#include "core/gl/ShaderProgram.h"

namespace aura {

struct LightList;
struct VolumeItem;
struct View;

// The <Renderer> switches that select the fragment shader's code (the
// macros AURA_SHADING and AURA_PRE_INTEGRATION, 0 or 1) rather than a
// uniform. llvmpipe runs both sides of every branch in a shader, so code
// that a uniform turns off still costs every sample: the CT head unshaded
// took 260 ms a frame with the shading behind a uniform and 84 ms without.
struct VolumeFeatures {
  bool shading = false;
  bool preIntegration = false;

  static VolumeFeatures Of(const Config::Renderer& settings) { return {settings.shading, settings.preIntegration}; }
  unsigned Index() const { return (shading ? 1u : 0u) | (preIntegration ? 2u : 0u); }  // 0 to 3
};

// Needs its context current for every call, the destructor included.
class VolumeProgram {
 public:
  // Links vertexSource with volume.glsl + fragmentBody for `features`; sets
  // the samplers' units (GpuCache's) and leaves the program bound.
  VolumeProgram(const GL& gl, const char* vertexSource, const char* fragmentBody, const char* what,
                VolumeFeatures features);

  GLuint Id() const { return program_.Id(); }
  GLint Uniform(const char* name) const { return program_.Uniform(name); }

  // Binds the program and sets what holds for every volume of a frame: the
  // view's rays and the lights.
  void SetFrame(const View& view, const LightList& lights) const;
  // Sets item's box, texture mapping, gradient and opacity unit, and binds
  // its textures on their units.
  void SetVolume(const VolumeItem& item) const;

 private:
  const GL& gl_;
  ShaderProgram program_;
  struct Uniforms {  // locations
    GLint orthographic, ray0, rayX, rayY, eye, viewDirection, eyeDepth, worldToObject, boxMin, boxMax, texMin,
        texScale, transferMap, preMap, inverseUnit, voxel, gradientScale, normalMatrix, lightCount, lightPosition,
        lightColor, lightAmbient, shadingGradient;
  } u_{};
};

// A renderer's programs, one per VolumeFeatures, each compiled on first use
// and kept beside the renderer's own uniform locations (Locations, found by
// `locate`).
template <class Locations>
class VolumePrograms {
 public:
  struct Entry {
    Entry(const GL& gl, const char* vertex, const char* fragment, const char* what, VolumeFeatures features,
          Locations (*locate)(const VolumeProgram&))
        : program(gl, vertex, fragment, what, features), u(locate(program)) {}
    VolumeProgram program;
    Locations u;
  };

  VolumePrograms(const GL& gl, const char* vertexSource, const char* fragmentBody, const char* what,
                 Locations (*locate)(const VolumeProgram&))
      : gl_(gl), vertex_(vertexSource), fragment_(fragmentBody), what_(what), locate_(locate) {}

  // The program for these settings; its SetFrame() binds it.
  const Entry& For(const Config::Renderer& settings) {
    const VolumeFeatures features = VolumeFeatures::Of(settings);
    std::unique_ptr<Entry>& entry = entries_[features.Index()];
    if (!entry) entry = std::make_unique<Entry>(gl_, vertex_, fragment_, what_, features, locate_);
    return *entry;
  }

 private:
  const GL& gl_;
  const char *vertex_, *fragment_, *what_;
  Locations (*locate_)(const VolumeProgram&);
  std::array<std::unique_ptr<Entry>, 4> entries_;
};

}  // namespace aura
