#version 330 core
// Shared by raycast.frag and slice.frag, which are compiled after it: how a
// volume is sampled, classified and shaded (docs/rendering.md).
// VolumeProgram defines AURA_SHADING and AURA_PRE_INTEGRATION (0 or 1)
// after the #version line: switches that remove code, not uniforms.
uniform mat4 uWorldToObject;
uniform vec3 uBoxMin, uBoxMax;      // the half-open box this shape owns, object space
uniform vec3 uTexMin, uTexScale;    // object -> texture coordinates
uniform sampler3D uVolume;
uniform sampler1D uTransfer;        // premultiplied RGBA per opacity unit
uniform sampler2D uPreIntegrated;   // PreIntegrate(): straight rgb, mean extinction per opacity unit
uniform vec2 uTransferMap;          // value -> uTransfer coordinate: scale, offset
uniform vec2 uPreMap;               // value -> uPreIntegrated coordinate: scale, offset
uniform float uInverseUnit;         // 1 / opacity unit, object units
uniform vec3 uVoxel;                // one voxel in texture coordinates
uniform vec3 uGradientScale;        // central difference -> object-space gradient
uniform mat3 uNormalMatrix;         // object -> world, for gradients
uniform float uShadingGradient;     // value change per voxel that is fully shaded
uniform int uLightCount;
uniform vec4 uLightPosition[8];     // world; w = 0: directional
uniform vec3 uLightColor[8];
uniform float uLightAmbient[8];

vec3 texCoordOf(vec3 q) { return uTexMin + (q - uBoxMin) * uTexScale; }
bool owns(vec3 q) { return all(greaterThanEqual(q, uBoxMin)) && all(lessThan(q, uBoxMax)); }
float valueAt(vec3 t) { return textureLod(uVolume, t, 0.0).r; }

// The transfer function at value s: premultiplied RGBA per opacity unit.
// Pre-integration classifies whole segments instead (segment()): here every
// value may show something.
vec4 classify(float s) {
#if AURA_PRE_INTEGRATION
  return vec4(1.0);
#else
  return textureLod(uTransfer, s * uTransferMap.x + uTransferMap.y, 0.0);
#endif
}

// The premultiplied colour of a ray segment `units` opacity units long
// along which the value runs from sf, classified c, to sb.
vec4 segment(vec4 c, float sf, float sb, float units) {
#if AURA_PRE_INTEGRATION
  vec4 e = textureLod(uPreIntegrated, vec2(sf, sb) * uPreMap.x + uPreMap.y, 0.0);
  float a = 1.0 - exp(-e.a * units);
  return vec4(e.rgb * a, a);
#else
  if (c.a <= 0.0) return vec4(0.0);
  float a = 1.0 - pow(max(1.0 - c.a, 0.0), units);
  return c * (a / c.a);
#endif
}

// Where along a segment (0 front, 1 back) its opacity lies, for the
// lighting: the extinction-weighted centre of its two halves. Lit at the
// front sample instead, a segment that meets a surface in its back half
// takes the normal of the material before it, and the shading then changes
// with where the samples fall. Without pre-integration a sample stands for
// the segment's front.
float deposit(float sf, float sb) {
#if !AURA_PRE_INTEGRATION
  return 0.0;
#else
  float sm = 0.5 * (sf + sb);
  float front = textureLod(uPreIntegrated, vec2(sf, sm) * uPreMap.x + uPreMap.y, 0.0).a;
  float back = textureLod(uPreIntegrated, vec2(sm, sb) * uPreMap.x + uPreMap.y, 0.0).a;
  return front + back > 0.0 ? (0.25 * front + 0.75 * back) / (front + back) : 0.0;
#endif
}

// Blinn-Phong lighting of the premultiplied colour c at texture coordinate
// t (world point p, unit vector v towards the eye), two-sided, with the
// gradient from central differences as the normal. Without a gradient
// (uniform data) the colour stays as it is.
vec4 shade(vec4 c, vec3 t, vec3 p, vec3 v) {
#if !AURA_SHADING
  return c;
#else
  if (c.a <= 0.0) return c;
  vec3 dx = vec3(uVoxel.x, 0.0, 0.0), dy = vec3(0.0, uVoxel.y, 0.0), dz = vec3(0.0, 0.0, uVoxel.z);
  vec3 g = vec3(valueAt(t + dx) - valueAt(t - dx), valueAt(t + dy) - valueAt(t - dy),
                valueAt(t + dz) - valueAt(t - dz)) * uGradientScale;
  vec3 w = uNormalMatrix * g;
  float len = length(w);
  if (len <= 0.0) return c;
  vec3 n = w / len;
  // How much of the lit colour to take: full where the value changes by
  // uShadingGradient or more per voxel (a surface), less in nearly uniform
  // material, whose noise gives random normals that would make the shading
  // depend on where the samples fall.
  float weight = clamp(length(g / uGradientScale) * 0.5 / uShadingGradient, 0.0, 1.0);
  if (dot(n, v) < 0.0) n = -n;
  vec3 lit = vec3(0.0);
  for (int i = 0; i < uLightCount; ++i) {
    vec4 lp = uLightPosition[i];
    vec3 l = normalize(lp.w == 0.0 ? lp.xyz : lp.xyz / lp.w - p);
    float diffuse = max(dot(n, l), 0.0);
    lit += uLightColor[i] * c.rgb * (uLightAmbient[i] + diffuse);
    if (diffuse > 0.0) lit += uLightColor[i] * (0.25 * c.a) * pow(max(dot(n, normalize(l + v)), 0.0), 32.0);
  }
  return vec4(mix(c.rgb, min(lit, vec3(c.a)), weight), c.a);
#endif
}
