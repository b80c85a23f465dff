#version 450 core
// Text overlay of linea view: quads in window pixels (origin top-left), one colour each.
layout(location = 0) in vec2 pixel;
layout(location = 1) in vec4 color;
uniform vec2 windowSize;
out vec4 vColor;

void main() {
  vec2 ndc = vec2(pixel.x / windowSize.x * 2.0 - 1.0, 1.0 - pixel.y / windowSize.y * 2.0);
  gl_Position = vec4(ndc, 0.0, 1.0);
  vColor = color;
}
