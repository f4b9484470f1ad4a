// Compiled after volume.glsl. One fragment per pixel of the box's back
// faces; the ray runs through the pixel centre and samples at the global
// ray parameters t_k = (k + j) * uStep, j a fixed offset per pixel, so every
// brick of a volume samples the same points and owns those inside its
// half-open box.
uniform bool uOrthographic;
uniform vec3 uRay0, uRayX, uRayY;  // View: direction (perspective) or plane-0 point (orthographic) of a pixel
uniform vec3 uEye, uViewDirection;
uniform float uEyeDepth;           // dot(uViewDirection, uEye)
uniform vec2 uDepthRange;          // near, far: view depths
uniform float uStep;               // world distance between samples
uniform float uTermination;        // stop at this opacity
uniform bool uSkipping;
uniform bool uJitter;
uniform int uRefinement;            // sub-samples of a segment whose ends show opacity (point samples)
uniform usampler3D uBlocks;        // skip radius r: the blocks within r - 1 are clear (BlockGrid)
uniform vec3 uBlockScale;          // texture coordinates -> block coordinates
uniform bool uMeshDepth;
uniform sampler2D uDepth;          // the meshes' window depth
layout(location = 0) out vec4 fragColor;

// The view depth of window depth d (glm's projections, depth range [0, 1]).
float viewDepth(float d) {
  float n = uDepthRange.x, f = uDepthRange.y;
  if (uOrthographic) return n + d * (f - n);
  return 2.0 * n * f / (f + n - (2.0 * d - 1.0) * (f - n));
}

// v with its zero components made tiny: a ray parallel to a slab then
// meets its planes at +-huge t rather than at NaN.
vec3 nonZero(vec3 v) { return mix(v, vec3(1e-30), equal(v, vec3(0.0))); }

// The pixel's sample offset j in [0, 1): with one t_k for all pixels the
// samples lie on shells around the eye, which cut a surface in rings (wood
// grain); an offset that varies from pixel to pixel turns them into fine
// noise. A hash of the pixel (PCG, Jarzynski and Olano 2020), so the same on
// every rank and in every frame.
float jitter(uvec2 p) {
  uint v = p.x * 1664525u + p.y * 22695477u + 1013904223u;
  v = v * 747796405u + 2891336453u;
  v = ((v >> ((v >> 28u) + 4u)) ^ v) * 277803737u;
  v = (v >> 22u) ^ v;
  return float(v >> 8u) * (1.0 / 16777216.0);
}

void main() {
  vec3 r = uRay0 + gl_FragCoord.x * uRayX + gl_FragCoord.y * uRayY;
  vec3 origin = uOrthographic ? r : uEye;
  vec3 dir = uOrthographic ? uViewDirection : normalize(r);
  float along = dot(uViewDirection, dir);                        // view depth per unit of t
  float depth0 = uOrthographic ? dot(uViewDirection, r) - uEyeDepth : 0.0;  // view depth at t = 0
  float tNear = (uDepthRange.x - depth0) / along, tFar = (uDepthRange.y - depth0) / along;
  if (uMeshDepth) {
    float d = texelFetch(uDepth, ivec2(gl_FragCoord.xy), 0).r;
    if (d < 1.0) tFar = min(tFar, (viewDepth(d) - depth0) / along);
  }

  vec3 o = (uWorldToObject * vec4(origin, 1.0)).xyz;
  vec3 dO = mat3(uWorldToObject) * dir;
  vec3 t1 = (uBoxMin - o) / nonZero(dO), t2 = (uBoxMax - o) / nonZero(dO);
  vec3 tMin = min(t1, t2), tMax = max(t1, t2);
  float tLo = max(max(max(tMin.x, tMin.y), tMin.z), tNear);
  float tHi = min(min(min(tMax.x, tMax.y), tMax.z), tFar);
  if (!(tHi >= tLo)) discard;

  float units = uStep * length(dO) * uInverseUnit;  // opacity units per step
  vec3 tcO = texCoordOf(o), tcD = dO * uTexScale;    // the ray in texture coordinates
  vec3 inverseTcD = 1.0 / nonZero(tcD);
  vec3 ahead = step(vec3(0.0), tcD);                  // 1 on the axes the ray runs up
  ivec3 lastBlock = textureSize(uBlocks, 0) - 1;
  vec4 acc = vec4(0.0);
  float blockEnd = -1e30;
  float j = uJitter ? jitter(uvec2(gl_FragCoord.xy)) : 0.0;
  // Segment k runs from t_k to t_k+1. Each step takes one sample: while
  // priming, segment k's front value; at sub-sample 0, segment k+1's front
  // value, which also decides how many sub-samples (1 or uRefinement)
  // segment k gets: more where either end shows opacity; after that, the
  // segment's inner sub-samples. Every sub-sample lies at a global ray
  // parameter and counts only in the brick whose half-open box holds it, so
  // the bricks still share the samples out exactly, segments that start
  // before the box included.
  int kEnd = int(ceil(tHi / uStep - j));
  int k = int(floor(tLo / uStep - j));
  int i = 0, m = 1;
  bool primed = false;
  float sK = 0.0, sN = 0.0;          // the values at t_k and t_k+1
  vec4 cK = vec4(0.0), cN = vec4(0.0);  // their classification, per opacity unit
  while (k <= kEnd) {
    float t = (float(k) + j + float(i) / float(m)) * uStep;
    // A block is looked up once, where the ray enters it: the samples
    // before blockEnd lie in one that may show something.
    if (uSkipping && i == 0 && t >= blockEnd) {
      vec3 tc = tcO + t * tcD;
      ivec3 b = clamp(ivec3(floor(tc * uBlockScale)), ivec3(0), lastBlock);
      float r = float(texelFetch(uBlocks, b, 0).r);
      // Where the ray leaves the cube of blocks within r - 1 of b (b alone
      // when r is 0 or 1).
      float reach = max(r, 1.0);
      vec3 exits = (vec3(b) + mix(vec3(1.0 - reach), vec3(reach), ahead)) / uBlockScale;
      vec3 te = (exits - tcO) * inverseTcD;
      float tExit = min(min(te.x, te.y), te.z);
      if (r > 0.0) {
        // Jump to the last segment that may leave the clear cube: the ones
        // before it start and end inside, and add exactly nothing.
        int next = int(floor(tExit / uStep - j)) - 1;
        if (next > k) {
          k = next;
          primed = false;
          continue;
        }
      } else {
        blockEnd = tExit;
      }
    }
    float v = valueAt(tcO + (primed && i == 0 ? t + uStep : t) * tcD);
    vec4 c = classify(v);
    if (!primed) {
      sK = v;
      cK = c;
      primed = true;
      continue;
    }
    float sf = v;
    if (i == 0) {
      sN = v;
      cN = c;
#if !AURA_PRE_INTEGRATION
      m = uRefinement > 1 && (cK.a > 0.0 || cN.a > 0.0) ? uRefinement : 1;
#endif
      sf = sK;
      c = cK;
    }
    vec3 q = o + t * dO;
    if (c.a > 0.0 && t >= tNear && t < tFar && owns(q)) {
      c = segment(c, sf, sN, units / float(m));
#if AURA_SHADING
      float tS = t + deposit(sf, sN) * uStep;  // lit where the segment's opacity lies
      c = shade(c, tcO + tS * tcD, origin + tS * dir, -dir);
#endif
      acc += (1.0 - acc.a) * c;
      if (acc.a >= uTermination) break;
    }
    if (++i == m) {
      i = 0;
      m = 1;
      ++k;
      sK = sN;
      cK = cN;
    }
  }
  if (acc.a <= 0.0) discard;
  fragColor = acc;
}
