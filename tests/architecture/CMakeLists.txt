# The module boundaries (docs/architecture.md, "Checks"): target edges from cmake --graphviz,
# the includes of every module and the include graph's cycles, by scripts/check_modules.py.
# `ctest -L architecture`. Python 3's standard library only; nothing to build.
add_test(NAME module_graph
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_modules.py
                 --build ${CMAKE_BINARY_DIR} --source ${PROJECT_SOURCE_DIR})
set_tests_properties(module_graph PROPERTIES LABELS architecture TIMEOUT 120)

# The checker itself, on a synthetic tree with one forbidden include, one private header used
# from another module, one include cycle and forbidden target edges.
add_test(NAME module_graph_self_test
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_modules.py --self-test)
set_tests_properties(module_graph_self_test PROPERTIES LABELS architecture TIMEOUT 120)
