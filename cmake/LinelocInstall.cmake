# `cmake --install build --prefix P`: headers, libraries, the two executables, the shader sources,
# the bundled sample and a CMake config package, so that a project gets
#   find_package(lineloc CONFIG REQUIRED)                  # lineloc::core and lineloc::render
#   find_package(lineloc CONFIG REQUIRED COMPONENTS core)  # lineloc::core only (no GL, no GLFW)
# lineloc::core is a shared library: a consumer needs Eigen and nothing else (Ceres, OpenCV, PCL
# and yaml-cpp stay private to it). lineloc::render is a static archive (Debian's ImGui is one,
# and an ImGui in two binaries would be two ImGui contexts), so its link-only dependencies (GLFW,
# ImGui through pkg-config, the embedded shaders) are found by the config file when the render
# component is asked for.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(LINELOC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/lineloc)

add_library(lineloc::core ALIAS lineloc_core)
add_library(lineloc::render ALIAS lineloc_render)
set_target_properties(lineloc_core PROPERTIES EXPORT_NAME core VERSION ${PROJECT_VERSION}
                                              SOVERSION ${PROJECT_VERSION_MAJOR})
set_target_properties(lineloc_render PROPERTIES EXPORT_NAME render)
set_target_properties(lineloc_shaders PROPERTIES EXPORT_NAME shaders)

install(DIRECTORY core/include/ render/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS lineloc_core EXPORT linelocCoreTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS lineloc_render lineloc_shaders EXPORT linelocRenderTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT linelocCoreTargets NAMESPACE lineloc:: DESTINATION ${LINELOC_INSTALL_CMAKEDIR})
install(EXPORT linelocRenderTargets NAMESPACE lineloc:: DESTINATION ${LINELOC_INSTALL_CMAKEDIR})

# The executables find lineloc_core beside them in lib/.
set(LINELOC_EXECUTABLES lineloc)
if(TARGET lineloc-bench)
  list(APPEND LINELOC_EXECUTABLES lineloc-bench)
endif()
file(RELATIVE_PATH LINELOC_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(${LINELOC_EXECUTABLES} PROPERTIES INSTALL_RPATH "$ORIGIN/${LINELOC_BIN_TO_LIB}")
install(TARGETS ${LINELOC_EXECUTABLES} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The shaders are embedded in the binaries; the sources are installed for reading and reuse.
file(GLOB LINELOC_SHADER_SOURCES ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.geom
     ${PROJECT_SOURCE_DIR}/shaders/*.frag ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
install(FILES ${LINELOC_SHADER_SOURCES} DESTINATION ${CMAKE_INSTALL_DATADIR}/lineloc/shaders)
install(DIRECTORY assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lineloc/assets)

configure_package_config_file(cmake/linelocConfig.cmake.in
  ${PROJECT_BINARY_DIR}/linelocConfig.cmake INSTALL_DESTINATION ${LINELOC_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/linelocConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/linelocConfig.cmake
              ${PROJECT_BINARY_DIR}/linelocConfigVersion.cmake
        DESTINATION ${LINELOC_INSTALL_CMAKEDIR})
