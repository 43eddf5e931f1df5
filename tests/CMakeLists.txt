add_library(lineloc_test_support STATIC support/test_support.cpp)
target_include_directories(lineloc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(lineloc_test_support PRIVATE
  LINELOC_DATA_DEFAULT_DIR="${LINELOC_DATA_DEFAULT}")
target_link_libraries(lineloc_test_support PUBLIC GTest::gtest)

# One test executable per layer (link time on two cores); files are globbed per folder so
# parallel work on separate components never edits one list.
file(GLOB LINELOC_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp)
lineloc_add_test(lineloc_core_tests SOURCES ${LINELOC_CORE_TESTS} DEPS lineloc_core LABELS core)
target_link_libraries(lineloc_core_tests PRIVATE ${OpenCV_LIBS})

file(GLOB LINELOC_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*_test.cpp)
# The paths of this checkout are compiled into run_lineloc.cpp alone (its own library): on the
# test files' compile lines they would make every file of a second checkout miss ccache.
add_library(lineloc_run_support STATIC support/run_lineloc.cpp)
target_include_directories(lineloc_run_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(lineloc_run_support PRIVATE
  LINELOC_BINARY="$<TARGET_FILE:lineloc>" LINELOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lineloc_add_test(lineloc_app_tests SOURCES ${LINELOC_APP_TESTS}
  DEPS lineloc_app lineloc_run_support LABELS app)
add_dependencies(lineloc_app_tests lineloc)

file(GLOB LINELOC_RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*_test.cpp)
if(LINELOC_RENDER_TESTS)
  lineloc_add_test(lineloc_render_tests SOURCES ${LINELOC_RENDER_TESTS} DEPS lineloc_render LABELS render)
  # Golden images live in the source tree; the window test re-runs itself under xvfb-run -a
  # when there is no display (and skips with a message when xvfb-run is missing).
  find_program(LINELOC_XVFB_RUN xvfb-run)
  target_compile_definitions(lineloc_render_tests PRIVATE
    LINELOC_RENDER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/render/golden"
    LINELOC_XVFB_RUN="${LINELOC_XVFB_RUN}")
  target_link_libraries(lineloc_render_tests PRIVATE lineloc_shaders PkgConfig::LINELOC_IMGUI)
endif()

# The installed CMake package, used by a project outside the tree (tests/consumer).
add_test(NAME consumer_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -DGENERATOR=${CMAKE_GENERATOR}
          -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          "-DLAUNCHER=${CCACHE_PROGRAM}" -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(consumer_package PROPERTIES LABELS package TIMEOUT 300)

# ROS 1 bags (lineloc_bag), when built.
if(LINELOC_WITH_ROSBAG)
  file(GLOB LINELOC_BAG_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bag/*_test.cpp)
  lineloc_add_test(lineloc_bag_tests SOURCES ${LINELOC_BAG_TESTS} DEPS lineloc_bag LABELS bag)
endif()

# The Python module through pytest (tests/python); run_pytest.py turns "no tests collected" into
# a failure.
if(LINELOC_BUILD_PYTHON)
  add_test(NAME python_module
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.py)
  set_tests_properties(python_module PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LINELOC_BINARY=$<TARGET_FILE:lineloc>;LINELOC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
