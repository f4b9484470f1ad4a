// Compiled after volume.glsl. One fragment per pixel of a slice polygon on
// the global plane dot(view direction, p) = vPlane; the sample point is
// rebuilt from the pixel's ray, not interpolated from the polygon, so every
// brick computes the same point and the half-open box decides its owner.
flat in float vPlane;
uniform bool uOrthographic;
uniform vec3 uRay0, uRayX, uRayY;  // View: direction (perspective) or plane-0 point (orthographic) of a pixel
uniform vec3 uEye, uViewDirection;
uniform float uEyeDepth;           // dot(uViewDirection, uEye)
uniform float uSpacing;            // world distance between slice planes
layout(location = 0) out vec4 fragColor;
void main() {
  vec3 r = uRay0 + gl_FragCoord.x * uRayX + gl_FragCoord.y * uRayY;
  vec3 p, dir;
  if (uOrthographic) {
    p = r + vPlane * uViewDirection;
    dir = uViewDirection;
  } else {
    dir = normalize(r);
    p = uEye + ((vPlane - uEyeDepth) / dot(uViewDirection, dir)) * dir;
  }
  vec3 q = (uWorldToObject * vec4(p, 1.0)).xyz;
  if (!owns(q)) discard;
  // Along this ray the next plane lies uSpacing / cos further.
  float along = uSpacing / dot(uViewDirection, dir);
  vec3 dO = mat3(uWorldToObject) * dir;
  vec3 tc = texCoordOf(q);
  float sf = valueAt(tc);
#if AURA_PRE_INTEGRATION
  float sb = valueAt(texCoordOf(q + along * dO));
#else
  float sb = sf;
#endif
  vec4 c = segment(classify(sf), sf, sb, along * length(dO) * uInverseUnit);
  if (c.a <= 0.0) discard;
  fragColor = shade(c, tc, p, -dir);
}
