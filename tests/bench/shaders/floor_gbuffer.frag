#version 450
// The floor's G-buffer: position + coverage, normal on the camera's side, albedo.
layout(location = 0) in vec3 worldPosition;
layout(location = 1) in vec3 worldNormal;
layout(location = 2) in vec3 albedo;
layout(location = 0) out vec4 outPosition;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outAlbedo;
void main() {
    vec3 n = normalize(worldNormal);
    outPosition = vec4(worldPosition, 1.0);
    outNormal = vec4(gl_FrontFacing ? n : -n, 0.0);
    outAlbedo = vec4(albedo, 0.0);
}
