# CTest step of the consumer test (cmake -P): install the build tree into a fresh prefix, run the
# installed lineloc, configure + build tests/consumer against the prefix and run its programs.
# Inputs: BUILD_DIR, SOURCE_DIR, WORK_DIR, GENERATOR, MAKE_PROGRAM, CXX_COMPILER, LAUNCHER.
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "consumer: ${what} failed (${code}):\n${out}\n${err}")
  endif()
  message(STATUS "consumer: ${what}: ok ${out}")
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${prefix} ${WORK_DIR}/build)
run_step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
run_step("installed lineloc runs" ${prefix}/bin/lineloc info
         ${prefix}/share/lineloc/assets/sample/room_lines.txt)
run_step("configure" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/build
         -G ${GENERATOR} -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
         -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER} -DCMAKE_BUILD_TYPE=Release
         -DCMAKE_PREFIX_PATH=${prefix})
run_step("build" ${CMAKE_COMMAND} --build ${WORK_DIR}/build -j 1)
run_step("run consumer_core" ${WORK_DIR}/build/consumer_core
         ${prefix}/share/lineloc/assets/sample/room_lines.txt)
run_step("run consumer_render" ${WORK_DIR}/build/consumer_render)
