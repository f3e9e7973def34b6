#version 450
// Probe: irad's depth encoding (radial distance * 1/far written to gl_FragDepth).
layout(location = 0) in vec3 worldPosition;
layout(location = 1) flat in uint cube;
layout(std430, set = 0, binding = 1) readonly buffer Cubes { vec4 centre[]; };  // w: 1/far
void main() { gl_FragDepth = clamp(distance(worldPosition, centre[cube].xyz) * centre[cube].w, 0.0, 1.0); }
