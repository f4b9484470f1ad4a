#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uMVP;
uniform mat4 uModel;
uniform mat3 uNormalMatrix;
out vec3 vWorld;
out vec3 vNormal;
void main() {
  vWorld = (uModel * vec4(aPosition, 1.0)).xyz;
  vNormal = uNormalMatrix * aNormal;
  gl_Position = uMVP * vec4(aPosition, 1.0);
}
