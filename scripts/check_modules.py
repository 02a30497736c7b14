#!/usr/bin/env python3
"""Checks the module boundaries of vantage (docs/architecture.md, "Checks").

    scripts/check_modules.py [--build DIR] [--source DIR] [--dot FILE]
    scripts/check_modules.py --self-test

Three checks, each violation printed on one line:

(a) target edges: runs `cmake --graphviz=DIR/graph/vantage.dot DIR` on the build tree DIR,
    parses the graph and its per-target files, maps the targets vantage_NAME to modules
    (vantage_cli and vantage to apps; vantage_options, external libraries, tests and
    benchmarks are ignored) and checks every edge between modules against ALLOWED.
    --dot FILE reads an existing graph instead of running cmake.
(b) includes: every #include "vantage/<m>/..." in a module's .h/.cc files names a module that
    module may use, and every private header (one outside include/vantage/, such as
    src/io/yaml_reading.h) is included only from its own module (tests/<m>/ may include the
    private headers of module m; tests and benchmarks may include the CLI's headers, and
    benchmarks the test writers of tests/support/).
(c) include cycles: no cycle in the include graph of the project's own files. "vantage/<m>/x.h"
    resolves to <module dir>/include/vantage/<m>/x.h; other quoted includes resolve relative to
    the including file's folder, then to its parent folders (the tests/ root), then to the one
    project file whose path ends with the include.

It prints `modules: N passed, M failed` at the end, counting the modules, apps, tests and bench;
one fails when a violation is found in its files or its target. Exit 0 when all pass, 1 when a
check fails, 2 when it could not run (bad arguments, cmake failed).
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

# Module name -> its directory, relative to the source root.
MODULES = {
    "core": "src/core",
    "placement": "src/placement",
    "localization": "src/localization",
    "model": "src/model",
    "schedule": "src/schedule",
    "io": "src/io",
    "report": "src/report",
    "loop": "src/loop",
    "team": "src/team",
    "apriltag": "vision/apriltag",
    "vision": "vision",
    "sim": "sim",
    "servo": "servo",
}

# What each module may use directly (besides itself). apps, tests and bench may use any module.
ALLOWED = {
    "core": set(),
    "placement": {"core"},
    "localization": {"core"},
    "model": {"core", "placement"},
    "schedule": {"core", "model", "placement"},
    "io": {"core", "model", "placement", "schedule"},
    "apriltag": set(),
    "sim": {"core", "model", "placement", "apriltag"},
    "vision": {"core", "model", "placement", "apriltag"},
    "servo": {"core", "model", "placement"},
    "loop": {"core", "model", "placement", "localization", "schedule", "sim", "vision", "servo"},
    "report": {"core", "model", "placement", "schedule", "io", "loop"},
    "team": {"core", "model", "placement", "localization", "schedule", "io", "sim", "vision",
             "servo", "loop", "report", "apriltag"},
}

# The other groups of files: their directories, and whether they may use every module.
GROUPS = {"apps": "src/apps", "tests": "tests", "bench": "bench"}
UNRESTRICTED = {"apps", "tests", "bench"}

# CMake targets that belong to a group other than their name says, or to none.
TARGET_OWNERS = {"vantage_cli": "apps", "vantage": "apps", "vantage_test_pch": "tests"}
IGNORED_TARGETS = {"vantage_options"}  # the warning flags, a build-only interface target

SOURCE_EXTENSIONS = (".h", ".hh", ".hpp", ".cc", ".cpp", ".cxx")
INCLUDE_RE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
VANTAGE_INCLUDE_RE = re.compile(r"^vantage/([^/]+)/(.+)$")


def everyone():
    return list(MODULES) + list(GROUPS)


def is_allowed(user, used):
    return user == used or user in UNRESTRICTED or used in ALLOWED.get(user, set())


class Report:
    def __init__(self):
        self.lines = []
        self.failed = set()

    def add(self, owners, line):
        self.lines.append(line)
        self.failed.update(owners)


# ---- (a) target edges ------------------------------------------------------------------------

NODE_RE = re.compile(r'^\s*"([^"]+)"\s*\[\s*label\s*=\s*"((?:[^"\\]|\\.)*)"(?:\s*,\s*shape\s*=\s*(\w+))?')
EDGE_RE = re.compile(r'^\s*"([^"]+)"\s*->\s*"([^"]+)"')


def parse_dot(path):
    """One CMake graphviz file: its targets {name: shape} and edges {(from, to)} by name."""
    names, shapes, edges = {}, {}, []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            m = NODE_RE.match(line)
            if m:
                # "vantage_io\n(vantage::io)": the target, then its alias on a second line.
                names[m.group(1)] = m.group(2).split("\\n")[0]
                shapes[names[m.group(1)]] = m.group(3) or ""
                continue
            m = EDGE_RE.match(line)
            if m:
                edges.append((m.group(1), m.group(2)))
    return shapes, {(names[a], names[b]) for a, b in edges if a in names and b in names}


def fail(message):
    """Could not check at all: exit 2."""
    sys.stderr.write("check_modules: %s\n" % message)
    sys.exit(2)


def run_graphviz(build):
    if not os.path.isfile(os.path.join(build, "CMakeCache.txt")):
        fail("%s is not a configured build tree (no CMakeCache.txt)" % build)
    graph_dir = os.path.join(build, "graph")
    os.makedirs(graph_dir, exist_ok=True)
    for name in os.listdir(graph_dir):  # no stale per-target files of removed targets
        if name == "vantage.dot" or name.startswith("vantage.dot."):
            os.remove(os.path.join(graph_dir, name))
    dot = os.path.join(graph_dir, "vantage.dot")
    try:
        run = subprocess.run(["cmake", "--graphviz=" + dot, build], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, universal_newlines=True)
    except OSError as e:
        fail("cannot run cmake: %s" % e)
    if run.returncode != 0 or not os.path.isfile(dot):
        sys.stderr.write(run.stdout)
        fail("cmake --graphviz=%s %s failed (exit %d)" % (dot, build, run.returncode))
    return dot


def target_owner(target, executables=()):
    if target in IGNORED_TARGETS:
        return None
    if target in TARGET_OWNERS:
        return TARGET_OWNERS[target]
    if target.startswith("vantage_") and target not in executables:
        return target[len("vantage_"):]
    return None  # external libraries, tests, benchmarks, other executables


def check_targets(dot, report, where):
    folder, base = os.path.split(dot)
    shapes, edges = {}, set()
    for name in sorted(os.listdir(folder)):
        if name == base or name.startswith(base + "."):
            more_shapes, more_edges = parse_dot(os.path.join(folder, name))
            shapes.update(more_shapes)
            edges |= more_edges
    targets = set(shapes) | {t for edge in edges for t in edge}
    executables = {t for t, shape in shapes.items() if shape == "egg"}  # CMake's executable shape
    for target in sorted(targets):
        owner = target_owner(target, executables)
        if owner is not None and owner not in MODULES and owner not in GROUPS:
            report.add({owner}, "%s: target %s is no module of scripts/check_modules.py (MODULES)"
                       % (where, target))
    for module in MODULES:
        if "vantage_" + module not in targets:
            report.add({module}, "%s: target vantage_%s missing from the graph" % (where, module))
    for a, b in sorted(edges):
        user, used = target_owner(a, executables), target_owner(b, executables)
        if user is None or used is None or a == b:
            continue
        if user not in MODULES and user not in GROUPS or used not in MODULES and used not in GROUPS:
            continue  # reported above
        if used in GROUPS:
            ok = user in UNRESTRICTED and used == "apps" or user == used
        else:
            ok = is_allowed(user, used)
        if not ok:
            cmake_dir = MODULES.get(user) or GROUPS.get(user)
            report.add({user}, "%s/CMakeLists.txt: target edge %s -> %s not allowed (%s -> %s)"
                       % (cmake_dir, a, b, user, used))
    return edges


# ---- (b) includes and (c) cycles -------------------------------------------------------------

class Tree:
    """The project's source files, who owns each, and what each includes."""

    def __init__(self, source):
        self.source = os.path.abspath(source)
        self.dirs = sorted(((d, name) for name, d in list(MODULES.items()) + list(GROUPS.items())),
                           key=lambda x: -len(x[0]))
        self.files = []
        for root in sorted(set(MODULES.values()) | set(GROUPS.values())):
            top = os.path.join(self.source, root)
            for folder, subdirs, names in os.walk(top):
                subdirs.sort()
                for name in sorted(names):
                    if name.endswith(SOURCE_EXTENSIONS):
                        self.files.append(os.path.relpath(os.path.join(folder, name), self.source))
        self.files = sorted(set(self.files))
        self.file_set = set(self.files)

    def owner(self, rel):
        for d, name in self.dirs:
            if rel == d or rel.startswith(d + "/"):
                return name
        return None

    def public_module(self, rel):
        """The module whose public header rel is, or None for a private file."""
        for name, d in MODULES.items():
            if rel.startswith("%s/include/vantage/%s/" % (d, name)):
                return name
        return None

    def exists(self, rel):
        return rel in self.file_set

    def resolve_local(self, including, text):
        folder = os.path.dirname(including)
        while True:
            candidate = os.path.normpath(os.path.join(folder, text))
            if self.exists(candidate):
                return candidate
            if not folder:
                break
            folder = os.path.dirname(folder)
        suffix = "/" + os.path.normpath(text).lstrip("./")
        matches = [f for f in self.files if ("/" + f).endswith(suffix)]
        return matches[0] if len(matches) == 1 else None

    def includes(self, rel):
        """(line number, delimiter, text) of each #include in rel."""
        out = []
        with open(os.path.join(self.source, rel), encoding="utf-8", errors="replace") as f:
            for number, line in enumerate(f, 1):
                m = INCLUDE_RE.match(line)
                if m:
                    out.append((number, m.group(1), m.group(2)))
        return out


def check_includes(tree, report):
    """(b); returns the include graph {file: [(line, included file)]} for (c)."""
    graph = {}
    for rel in tree.files:
        user = tree.owner(rel)
        edges = graph.setdefault(rel, [])
        for number, delimiter, text in tree.includes(rel):
            where = "%s:%d" % (rel, number)
            m = VANTAGE_INCLUDE_RE.match(text)
            if m:
                used = m.group(1)
                if used not in MODULES:
                    report.add({user}, "%s: %s includes %s, but there is no module %s"
                               % (where, describe(user), text, used))
                    continue
                target = "%s/include/%s" % (MODULES[used], text)
                if not tree.exists(target):
                    report.add({user}, "%s: %s includes %s, no such header (%s)"
                               % (where, describe(user), text, target))
                    continue
                if not is_allowed(user, used):
                    report.add({user}, "%s: module %s includes vantage/%s/..., not allowed"
                               % (where, user, used))
                edges.append((number, target))
                continue
            if delimiter != '"':
                continue  # a system or dependency header
            target = tree.resolve_local(rel, text)
            if target is None:
                continue  # not one of ours
            edges.append((number, target))
            used = tree.public_module(target)
            if used is not None:  # a public header reached by a path: still a dependency
                if not is_allowed(user, used):
                    report.add({user}, "%s: module %s includes %s (module %s), not allowed"
                               % (where, user, target, used))
                continue
            owner = tree.owner(target)
            if owner == user:
                continue
            if user == "tests" and rel.startswith("tests/%s/" % owner):
                continue  # a module's own tests may see its insides
            if owner == "apps" and user in ("tests", "bench"):
                continue  # the CLI's headers are public to the tests and benchmarks
            if owner == "tests" and user == "bench" and target.startswith("tests/support/"):
                continue  # the test writers make the benchmarks' inputs too
            report.add({user}, "%s: %s includes private header %s of %s, not allowed"
                       % (where, describe(user), target, owner))
    return graph


def describe(owner):
    return "module " + owner if owner in MODULES else owner


def check_cycles(tree, graph, report):
    """(c): one line per strongly connected component of the include graph (Tarjan)."""
    succ = {f: sorted({t for _, t in edges}) for f, edges in graph.items()}
    index, low, on_stack, stack, comps = {}, {}, set(), [], []
    counter = [0]

    def strongconnect(v):  # iterative, so deep include chains cannot overflow the stack
        work = [(v, iter(succ.get(v, ())))]
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        while work:
            node, children = work[-1]
            advanced = False
            for w in children:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(succ.get(w, ()))))
                    advanced = True
                    break
                if w in on_stack:
                    low[node] = min(low[node], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index[node]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == node:
                        break
                comps.append(comp)

    for v in sorted(succ):
        if v not in index:
            strongconnect(v)
    for comp in comps:
        members = set(comp)
        if len(comp) == 1 and comp[0] not in succ.get(comp[0], ()):
            continue
        start = min(comp)
        # The shortest cycle through start inside the component (breadth first).
        previous, frontier, found = {start: None}, [start], None
        while frontier and found is None:
            nxt = []
            for v in frontier:
                for w in succ.get(v, ()):
                    if w == start:
                        found = v
                        break
                    if w in members and w not in previous:
                        previous[w] = v
                        nxt.append(w)
                if found is not None:
                    break
            frontier = nxt
        path = [start]
        v = found
        while v is not None and v != start:
            path.append(v)
            v = previous[v]
        path = [start] + list(reversed(path[1:])) + [start]
        extra = "" if len(comp) <= len(path) - 1 else " (%d files in the cycle's component)" % len(comp)
        report.add({tree.owner(f) for f in comp},
                   "include cycle: %s%s" % ("->".join(path), extra))


# ---- driver ----------------------------------------------------------------------------------

def run(source, build=None, dot=None, out=sys.stdout):
    report = Report()
    if dot is None and build is not None:
        dot = run_graphviz(os.path.abspath(build))
    if dot is not None:
        if not os.path.isfile(dot):
            fail("no graph %s" % dot)
        shown = os.path.abspath(dot)
        if shown.startswith(os.path.abspath(source) + os.sep):
            shown = os.path.relpath(shown, source)
        check_targets(dot, report, shown)
    else:
        sys.stderr.write("check_modules: no --build: target edges not checked\n")
    tree = Tree(source)
    graph = check_includes(tree, report)
    check_cycles(tree, graph, report)
    for line in report.lines:
        out.write(line + "\n")
    names = everyone()
    failed = len(report.failed)
    passed = len([n for n in names if n not in report.failed])
    out.write("modules: %d passed, %d failed\n" % (passed, failed))
    return 1 if report.lines else 0


def write(root, rel, text):
    path = os.path.join(root, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def self_test():
    """The checker on a small synthetic tree: one forbidden include, one cycle, one forbidden
    target edge, and clean code that must not be reported."""
    root = tempfile.mkdtemp(prefix="check_modules_")
    try:
        for name, d in MODULES.items():
            write(root, "%s/include/vantage/%s/%s.h" % (d, name, name), "#pragma once\n")
        # core may use no module: a forbidden include.
        write(root, "src/core/geometry.cc",
              '#include "vantage/core/core.h"\n#include <vector>\n'
              '#include "vantage/placement/placement.h"\n')
        # An allowed include, a private header used inside its own module and from its tests.
        write(root, "src/io/yaml_reading.h", '#pragma once\n#include "vantage/model/model.h"\n')
        write(root, "src/io/scenario_io.cc", '#include "yaml_reading.h"\n')
        # ... but not from another module.
        write(root, "src/loop/step.cc", '#include "vantage/sim/sim.h"\n#include "../io/yaml_reading.h"\n')
        write(root, "tests/io/scenario_test.cc", '#include "../src/io/yaml_reading.h"\n'
              '#include "support/helper.h"\n')
        write(root, "tests/support/helper.h", "#pragma once\n")
        # A cycle between two private headers of sim, through local includes.
        write(root, "sim/scene_mesh.h", '#pragma once\n#include "tag_pattern.h"\n')
        write(root, "sim/tag_pattern.h", '#pragma once\n#include "scene_mesh.h"\n')
        # The CLI may use everything.
        write(root, "src/apps/main.cc", "".join('#include "vantage/%s/%s.h"\n' % (m, m)
                                                for m in MODULES))
        # A graph: every module, an external library, and one forbidden edge (core -> loop).
        lines = ['digraph "vantage" {', "subgraph clusterLegend {",
                 '  legendNode0 [ label = "Executable", shape = egg ];', "}"]
        targets = ["vantage_" + m for m in MODULES] + ["vantage_cli", "vantage_options",
                                                        "Eigen3::Eigen", "geometry_test"]
        ids = {t: "node%d" % i for i, t in enumerate(targets)}
        for t in targets:
            label = t + ("\\n(vantage::%s)" % t[8:] if t.startswith("vantage_") else "")
            lines.append('    "%s" [ label = "%s", shape = octagon ];' % (ids[t], label))
        # An executable named like a module is no module (e.g. an install test's consumer).
        ids["vantage_consumer"] = "node%d" % len(ids)
        lines.append('    "%s" [ label = "vantage_consumer", shape = egg ];' % ids["vantage_consumer"])
        edges = [("vantage_" + m, "vantage_" + d) for m in MODULES for d in ALLOWED[m]]
        edges += [("vantage_core", "Eigen3::Eigen"), ("vantage_core", "vantage_options"),
                  ("vantage_cli", "vantage_loop"), ("geometry_test", "vantage_cli"),
                  ("vantage_consumer", "vantage_report"), ("vantage_core", "vantage_loop")]
        for a, b in edges:
            lines.append('    "%s" -> "%s" [ style = dotted ] // %s -> %s' % (ids[a], ids[b], a, b))
        lines.append("}")
        write(root, "graph/vantage.dot", "\n".join(lines) + "\n")
        write(root, "graph/vantage.dot.vantage_core",
              'digraph "vantage_core" {\n    "node0" [ label = "vantage_core\\n(vantage::core)" ];\n'
              '    "node1" [ label = "vantage_report\\n(vantage::report)" ];\n'
              '    "node0" -> "node1"  // vantage_core -> vantage_report\n}\n')

        run_ = subprocess.run([sys.executable, os.path.abspath(__file__), "--source", root,
                               "--dot", os.path.join(root, "graph", "vantage.dot")],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              universal_newlines=True, cwd=root)
        lines = run_.stdout.splitlines()
        expected = [
            "src/core/CMakeLists.txt: target edge vantage_core -> vantage_loop not allowed"
            " (core -> loop)",
            "src/core/CMakeLists.txt: target edge vantage_core -> vantage_report not allowed"
            " (core -> report)",
            "src/core/geometry.cc:3: module core includes vantage/placement/..., not allowed",
            "src/loop/step.cc:2: module loop includes private header src/io/yaml_reading.h of io,"
            " not allowed",
            "include cycle: sim/scene_mesh.h->sim/tag_pattern.h->sim/scene_mesh.h",
            "modules: %d passed, 3 failed" % (len(everyone()) - 3),
        ]
        problems = []
        if run_.returncode != 1:
            problems.append("exit code %d, expected 1" % run_.returncode)
        for line in expected:
            if line not in lines:
                problems.append("missing: " + line)
        if len(lines) != len(expected):
            problems.append("%d lines, expected %d" % (len(lines), len(expected)))
        if problems:
            sys.stdout.write(run_.stdout)
            for p in problems:
                print("self-test: " + p)
            return 1
        print("self-test: passed (%d violations found as expected)" % (len(expected) - 1))
        return 0
    finally:
        shutil.rmtree(root, ignore_errors=True)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", help="a configured build tree (runs cmake --graphviz on it)")
    parser.add_argument("--source", default=os.path.dirname(here), help="the source tree")
    parser.add_argument("--dot", help="an existing cmake --graphviz output instead of --build")
    parser.add_argument("--self-test", action="store_true",
                        help="check the checker on a synthetic tree")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    if not os.path.isdir(args.source):
        parser.error("no source tree %s" % args.source)
    return run(args.source, args.build, args.dot)


if __name__ == "__main__":
    sys.exit(main())
