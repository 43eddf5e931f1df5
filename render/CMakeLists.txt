# lineloc_render: GL loader, contexts, programs, painters, cameras, picking, read-back, ImGui
# renderer. Knows nothing of tracking: it takes plain draw lists.
# No target links libGL or libOSMesa: GL comes through one function table loaded from the active
# context, and osmesa_context.cpp dlopens libOSMesa.so.8.
pkg_check_modules(LINELOC_IMGUI REQUIRED IMPORTED_TARGET GLOBAL imgui)
file(GLOB_RECURSE LINELOC_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
lineloc_add_library(lineloc_render
  SOURCES ${LINELOC_RENDER_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS lineloc_shaders glfw PkgConfig::LINELOC_IMGUI Threads::Threads ${CMAKE_DL_LIBS})
