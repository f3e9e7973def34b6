# GLSL compiled to SPIR-V at build time and embedded in the engine library.
irad_embed_spirv(TARGET irad_shaders SHADERS
  vpl_setup.comp shadow.vert shadow.frag
  gbuffer.vert gbuffer_plain.frag gbuffer_textured.frag
  gbuffer_plain_specular.frag gbuffer_textured_specular.frag
  fullscreen.vert shade.frag
  resolve.comp part_readback.comp
  INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/engine/src/render)
