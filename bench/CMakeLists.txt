# lineloc-bench: one executable, one subcommand per benchmark (bench/*_bench.cpp registers itself).
file(GLOB LINELOC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(lineloc-bench ${LINELOC_BENCH_SOURCES})
target_link_libraries(lineloc-bench PRIVATE lineloc_app CLI11::CLI11 nlohmann_json::nlohmann_json)
lineloc_set_warnings(lineloc-bench)
set_target_properties(lineloc-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
