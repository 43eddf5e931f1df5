# lineloc_app: GUI, headless runner and helpers the command line shares. The only layer that
# knows both core and render.
file(GLOB_RECURSE LINELOC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
lineloc_add_library(lineloc_app
  SOURCES ${LINELOC_APP_SOURCES}
  PUBLIC_DEPS lineloc_core lineloc_render nlohmann_json::nlohmann_json
  PRIVATE_DEPS CLI11::CLI11 PkgConfig::LINELOC_IMGUI)
if(LINELOC_WITH_ROSBAG)
  # Bags for --bag / --prior-topic (app/src/frame_images.cpp) and `lineloc info X.bag`.
  target_link_libraries(lineloc_app PUBLIC lineloc_bag)
endif()

# Each subcommand lives in its own file under commands/ and registers itself; they are compiled
# into the executable (not a static library) so the registrations are never dropped.
file(GLOB LINELOC_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(lineloc main.cpp ${LINELOC_COMMAND_SOURCES})
target_link_libraries(lineloc PRIVATE lineloc_app CLI11::CLI11)
# Where `lineloc gui` finds the bundled sample when run without arguments (LINELOC_ASSETS
# overrides it at run time). On the one file that needs it, so that the other command files'
# compile lines carry no path of this checkout (ccache hits across checkouts and worktrees).
set_source_files_properties(commands/assets_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "LINELOC_ASSETS_DIR=\"${PROJECT_SOURCE_DIR}/assets\"")
lineloc_set_warnings(lineloc)
set_target_properties(lineloc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

if(LINELOC_BUILD_PYTHON)
  add_subdirectory(python)
endif()
