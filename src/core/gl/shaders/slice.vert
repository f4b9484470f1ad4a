#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in float aPlane;
uniform mat4 uMVP;
flat out float vPlane;
void main() {
  vPlane = aPlane;
  gl_Position = uMVP * vec4(aPosition, 1.0);
}
