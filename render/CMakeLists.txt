# lineloc_render: GL loader, contexts, programs, painters, cameras, picking, read-back, ImGui
# renderer. Knows nothing of tracking: it takes plain draw lists.
file(GLOB_RECURSE LINELOC_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
lineloc_add_library(lineloc_render
  SOURCES ${LINELOC_RENDER_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS lineloc_shaders ${CMAKE_DL_LIBS})
