#version 450 core
// Text overlay of linea view: flat colour, blended over the picture.
in vec4 vColor;
layout(location = 0) out vec4 outColor;

void main() { outColor = vColor; }
