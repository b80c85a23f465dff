#version 450 core
// G-buffer pass: geometry is already in world space (the loader bakes it).
layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec2 inUv;

uniform mat4 clipFromWorld;

out vec3 vWorld;
out vec3 vNormal;
out vec2 vUv;

void main() {
  vWorld = inPosition;
  vNormal = inNormal;
  vUv = inUv;
  gl_Position = clipFromWorld * vec4(inPosition, 1.0);
}
