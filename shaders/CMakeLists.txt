# GLSL files are embedded into the binary at build time: each shaders/*.glsl (or .vert/.geom/.frag)
# becomes a string in the generated lineloc_shaders library, looked up by file name.
file(GLOB LINELOC_SHADER_FILES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/*.geom
  ${CMAKE_CURRENT_SOURCE_DIR}/*.frag ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl)
# A ";" would split the custom command, so the list travels joined by "|".
string(REPLACE ";" "|" LINELOC_SHADER_FILE_LIST "${LINELOC_SHADER_FILES}")
set(LINELOC_SHADERS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${LINELOC_SHADERS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${LINELOC_SHADERS_CPP} "-DFILES=${LINELOC_SHADER_FILE_LIST}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  DEPENDS ${LINELOC_SHADER_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  COMMENT "Embedding shaders"
  VERBATIM)
add_library(lineloc_shaders STATIC ${LINELOC_SHADERS_CPP})
target_include_directories(lineloc_shaders
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(lineloc_shaders PROPERTIES POSITION_INDEPENDENT_CODE ON)
