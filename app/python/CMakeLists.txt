# The Python module `lineloc` (pybind11, numpy in and out), built by the normal build into
# build/python/: `PYTHONPATH=build/python python3 -c "import lineloc"`. It links lineloc_core
# only (no GL). See docs/python.md.
pybind11_add_module(lineloc_python MODULE module.cpp tracking.cpp algorithms.cpp convert.cpp)
target_link_libraries(lineloc_python PRIVATE lineloc_core)
set_target_properties(lineloc_python PROPERTIES OUTPUT_NAME lineloc
                                                LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
lineloc_set_warnings(lineloc_python)
