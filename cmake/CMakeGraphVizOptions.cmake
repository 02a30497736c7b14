# Options of `cmake --graphviz` for the module graph (docs/images/modules.png). CMake reads this
# file only from the build tree's root (or the source tree's root), so scripts/module_graph.sh
# copies it into the build tree it draws.
#
# Only vantage's own targets: the modules vantage_<name>, the CLI library vantage_cli and the
# executable vantage. Not the external libraries, the dependencies' imported targets, the tests
# or the benchmarks, nor vantage_options (the warning flags every target links).
set(GRAPHVIZ_GRAPH_NAME "vantage modules")
set(GRAPHVIZ_GRAPH_HEADER
    "graph [ rankdir = \"BT\", ranksep = \"0.55\", nodesep = \"0.3\", fontname = \"Helvetica\", bgcolor = \"white\" ];
node [ fontsize = \"13\", fontname = \"Helvetica\" ];
edge [ color = \"#555555\", arrowsize = \"0.7\" ];")
set(GRAPHVIZ_EXTERNAL_LIBS FALSE)
set(GRAPHVIZ_UNKNOWN_LIBS FALSE)
set(GRAPHVIZ_CUSTOM_TARGETS FALSE)
# Every target whose name does not start with "vantage" (CMake's regular expressions have no
# negative look-ahead, so: a name that differs from "vantage" at one of its first 7 characters,
# or is a prefix of it), then the flags target and the tests' precompiled header.
set(GRAPHVIZ_IGNORE_TARGETS
    "^[^v]" "^v[^a]" "^va[^n]" "^van[^t]" "^vant[^a]" "^vanta[^g]" "^vantag[^e]"
    "^(v|va|van|vant|vanta|vantag)$" "^vantage[^_]" "^vantage_options$" "^vantage_test_pch$")
