# Helpers shared by every target. Warnings are per target, never global flags.

function(lineloc_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()

# lineloc_add_library(NAME [SHARED] SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# STATIC unless SHARED. A shared library hides its PRIVATE dependencies from whoever links it
# (the installed lineloc::core needs only Eigen from a consumer); a static one passes them on.
# DEFINE_SYMBOL "" keeps the compile line of a shared library's objects the same as a static
# one's, so ccache serves both.
function(lineloc_add_library name)
  cmake_parse_arguments(ARG "SHARED" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(ARG_SHARED)
    add_library(${name} SHARED ${ARG_SOURCES})
    set_target_properties(${name} PROPERTIES DEFINE_SYMBOL "")
  else()
    add_library(${name} STATIC ${ARG_SOURCES})
  endif()
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  lineloc_set_warnings(${name})
endfunction()

# lineloc_add_test(NAME SOURCES ... DEPS ... [LABELS ...])
# One executable per layer keeps link time down on two cores; tests are discovered by CTest.
function(lineloc_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} lineloc_test_support GTest::gtest_main)
  lineloc_set_warnings(${name})
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${ARG_LABELS}" ENVIRONMENT "LINELOC_DATA_DEFAULT=${LINELOC_DATA_DEFAULT}")
endfunction()
