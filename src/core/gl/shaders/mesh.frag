#version 330 core
in vec3 vWorld;
in vec3 vNormal;
uniform bool uOrthographic;
uniform vec3 uEye;
uniform vec3 uViewDirection;
uniform vec3 uDiffuse, uSpecular;
uniform float uShininess;
uniform int uLightCount;
uniform vec4 uLightPosition[8];
uniform vec3 uLightColor[8];
uniform float uLightAmbient[8];
layout(location = 0) out vec4 fragColor;
void main() {
  vec3 v = uOrthographic ? -uViewDirection : normalize(uEye - vWorld);
  vec3 n = normalize(vNormal);
  if (dot(n, v) < 0.0) n = -n;  // two-sided
  vec3 c = vec3(0.0);
  for (int i = 0; i < uLightCount; ++i) {
    vec4 lp = uLightPosition[i];
    vec3 l = normalize(lp.w == 0.0 ? lp.xyz : lp.xyz / lp.w - vWorld);
    float diffuse = max(dot(n, l), 0.0);
    c += uLightColor[i] * uDiffuse * (uLightAmbient[i] + diffuse);
    if (diffuse > 0.0)
      c += uLightColor[i] * uSpecular * pow(max(dot(n, normalize(l + v)), 0.0), uShininess);
  }
  fragColor = vec4(clamp(c, 0.0, 1.0), 1.0);
}
