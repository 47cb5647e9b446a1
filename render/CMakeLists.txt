# shellforge_render: OpenGL 3.3 core drawing with GLM; functions through libepoxy. No Qt at all.
# libepoxy is PRIVATE on purpose: no public header includes a GL header, and keeping epoxy's
# include path away from the Qt code stops <epoxy/gl.h> from meeting Qt's GL headers in one
# file. shellforge_core is PRIVATE too: render_scene.h only forward-declares Evaluation, so the
# ui does not get OpenMesh through render's headers.

# The GLSL lives in resources/shaders as plain files (editable, diffable, checkable with
# glslangValidator) and is compiled into the library as string literals.
set(SHELLFORGE_SHADER_DIR ${PROJECT_SOURCE_DIR}/resources/shaders)
set(SHELLFORGE_SHADERS
  mesh.vert mesh.geom mesh.frag
  line.vert line.geom line.frag
  handle.vert handle.geom handle.frag
  pick.vert pick.frag
  marker.vert marker.geom marker.frag
  flat.vert flat.frag)
list(TRANSFORM SHELLFORGE_SHADERS PREPEND ${SHELLFORGE_SHADER_DIR}/ OUTPUT_VARIABLE shader_files)
string(REPLACE ";" "," shader_names "${SHELLFORGE_SHADERS}")
set(shader_cpp ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp)
add_custom_command(OUTPUT ${shader_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${shader_cpp} -DSHADER_DIR=${SHELLFORGE_SHADER_DIR}
          -DSHADERS=${shader_names} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${shader_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)

add_library(shellforge_render STATIC
  analysis_overlay.cpp analysis_overlay.h
  camera.cpp camera.h
  colors.cpp colors.h
  gl_program.cpp gl_program.h
  render_scene.cpp render_scene.h
  renderer.cpp renderer.h
  scene_renderer.cpp scene_renderer.h
  shader_sources.h ${shader_cpp}
  ${shader_files})
target_include_directories(shellforge_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(shellforge_render PUBLIC cxx_std_20)
target_link_libraries(shellforge_render
  PUBLIC glm::glm
  PRIVATE PkgConfig::EPOXY shellforge_core shellforge_warnings)
