#version 330 core
flat in float vPlane;
uniform bool uOrthographic;
uniform vec3 uRay0, uRayX, uRayY;  // ray direction (perspective) or plane-0 point (orthographic) at a pixel
uniform vec3 uEye;
uniform vec3 uViewDirection;
uniform float uEyeDepth;           // dot(uViewDirection, uEye)
uniform mat4 uWorldToObject;
uniform vec3 uBoxMin, uBoxMax;
uniform vec3 uTexMin, uTexScale;
uniform sampler3D uVolume;
uniform sampler1D uTransfer;
uniform vec2 uTransferMap;         // value -> texture coordinate: scale, offset
uniform float uExponent;           // slice spacing / opacity unit
layout(location = 0) out vec4 fragColor;
void main() {
  vec3 r = uRay0 + gl_FragCoord.x * uRayX + gl_FragCoord.y * uRayY;
  vec3 p;
  float cosine;
  if (uOrthographic) {
    p = r + vPlane * uViewDirection;
    cosine = 1.0;
  } else {
    float along = dot(uViewDirection, r);
    p = uEye + ((vPlane - uEyeDepth) / along) * r;
    cosine = along / length(r);
  }
  vec3 q = (uWorldToObject * vec4(p, 1.0)).xyz;
  if (any(lessThan(q, uBoxMin)) || any(greaterThanEqual(q, uBoxMax))) discard;
  float value = textureLod(uVolume, uTexMin + (q - uBoxMin) * uTexScale, 0.0).r;
  vec4 c = textureLod(uTransfer, value * uTransferMap.x + uTransferMap.y, 0.0);
  if (c.a <= 0.0) discard;
  // Opacity correction for the distance between samples along this ray.
  float alpha = 1.0 - pow(max(1.0 - c.a, 0.0), uExponent / cosine);
  fragColor = c * (alpha / c.a);
}
