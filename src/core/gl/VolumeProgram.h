// The part of a volume renderer's program that both methods share: the
// fragment shader is shaders/volume.glsl followed by the method's own, and
// the uniforms that volume.glsl declares are set here (docs/rendering.md).
#pragma once

#include "aura/Config.h"
#include "core/gl/GL.h"
#include "core/gl/ShaderProgram.h"

namespace aura {

struct LightList;
struct VolumeItem;
struct View;

// Needs its context current for every call, the destructor included.
class VolumeProgram {
 public:
  // Links vertexSource with volume.glsl + fragmentBody; sets the samplers'
  // units (GpuCache's) and leaves the program bound.
  VolumeProgram(const GL& gl, const char* vertexSource, const char* fragmentBody, const char* what);

  GLuint Id() const { return program_.Id(); }
  GLint Uniform(const char* name) const { return program_.Uniform(name); }

  // Binds the program and sets what holds for every volume of a frame: the
  // view's rays, the lights and the renderer's switches.
  void SetFrame(const View& view, const LightList& lights, const Config::Renderer& settings) const;
  // Sets item's box, texture mapping, gradient and opacity unit, and binds
  // its textures on their units.
  void SetVolume(const VolumeItem& item) const;

 private:
  const GL& gl_;
  ShaderProgram program_;
  struct Uniforms {  // locations
    GLint orthographic, ray0, rayX, rayY, eye, viewDirection, eyeDepth, worldToObject, boxMin, boxMax, texMin,
        texScale, transferMap, preMap, preIntegration, inverseUnit, shading, voxel, gradientScale, normalMatrix,
        lightCount, lightPosition, lightColor, lightAmbient, shadingGradient;
  } u_{};
};

}  // namespace aura
