#version 330 core
layout(location = 0) in vec3 aPosition;  // a corner of the box, object space
uniform mat4 uMVP;
void main() { gl_Position = uMVP * vec4(aPosition, 1.0); }
