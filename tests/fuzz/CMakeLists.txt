# libFuzzer harnesses, one per reader (-DLINELOC_FUZZ=ON with clang; scripts/fuzz.sh builds and
# runs them). Only the core sources the readers need are compiled, instrumented for coverage and
# with ASan + UBSan; the third-party libraries (yaml-cpp, PCL, Eigen headers) are used as built.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "LINELOC_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()

set(LINELOC_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
set(core_src ${PROJECT_SOURCE_DIR}/core/src)
set(LINELOC_FUZZ_CORE_SOURCES
  ${core_src}/camera.cpp ${core_src}/dataset.cpp ${core_src}/io.cpp ${core_src}/lines.cpp
  ${core_src}/options.cpp ${core_src}/rigid3.cpp ${core_src}/sensor_yaml.cpp
  ${core_src}/status.cpp ${core_src}/text_parse.cpp ${core_src}/trajectory.cpp
  ${core_src}/yaml_util.cpp
  ${core_src}/detection/line_detector_options.cpp
  ${core_src}/extraction/line_extraction_options.cpp ${core_src}/extraction/pcd_header.cpp
  ${core_src}/extraction/ply_reader.cpp ${core_src}/extraction/point_cloud_io.cpp
  ${core_src}/pnp/pair_io.cpp)
# Files other work adds to the readers' code (kept optional so this list builds on either side).
foreach(optional limits.cpp atomic_io.cpp option_text.cpp)
  if(EXISTS ${core_src}/${optional})
    list(APPEND LINELOC_FUZZ_CORE_SOURCES ${core_src}/${optional})
  endif()
endforeach()

add_library(lineloc_fuzz_core STATIC ${LINELOC_FUZZ_CORE_SOURCES} fuzz_support.cpp readers.cpp)
target_include_directories(lineloc_fuzz_core PUBLIC ${PROJECT_SOURCE_DIR}/core/include
                                             PRIVATE ${core_src})
target_include_directories(lineloc_fuzz_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(lineloc_fuzz_core PRIVATE LINELOC_HAVE_PCL=1)
target_compile_options(lineloc_fuzz_core PRIVATE ${LINELOC_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
target_link_libraries(lineloc_fuzz_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  ${PCL_COMMON_LIBRARY} ${PCL_IO_LIBRARY})
lineloc_set_warnings(lineloc_fuzz_core)

add_custom_target(lineloc_fuzzers)
foreach(reader line_map lines2d tum euroc_csv kitti kalibr_yaml paper_yaml config pairs_text
               pairs_json pcd ply dataset_euroc dataset_simulated)
  add_executable(fuzz_${reader} fuzz_main.cpp)
  target_compile_definitions(fuzz_${reader} PRIVATE LINELOC_FUZZ_READER="${reader}")
  target_compile_options(fuzz_${reader} PRIVATE ${LINELOC_FUZZ_FLAGS})
  target_link_options(fuzz_${reader} PRIVATE ${LINELOC_FUZZ_FLAGS} -fsanitize=fuzzer)
  target_link_libraries(fuzz_${reader} PRIVATE lineloc_fuzz_core)
  set_target_properties(fuzz_${reader} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(lineloc_fuzzers fuzz_${reader})
endforeach()
