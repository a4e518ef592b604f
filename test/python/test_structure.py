"""Structure checks of the source tree (issue 15): files that fit in a head, dependencies that point down, one
definition per unified concept, and docs whose file tables name files that exist.

Allow-lists name today's known offenders with the issue that removes them; they can only shrink: a file not on a
list that breaks a rule fails, and an entry that no longer offends is reported (skip) so it can be deleted.
"""
import ast
import os
import re
import sys

import pytest

from conftest import REPO

MAX_LINES = 600
MAX_COLS = 120
CODE_DIRS = ("src", "include", "scripts", "tools", "bench")
CODE_EXT = (".py", ".cpp", ".h", ".hpp", ".c", ".cc", ".sh", ".cmake")
SKIP_DIRS = {"__pycache__", ".git", "node_modules"}

# Known offenders: path -> the issue that splits / rewraps it.
OVER_600_ALLOWED = {}
LONG_LINES_ALLOWED = {}  # type: dict


def _is_code(path):
    if path.endswith(CODE_EXT):
        return True
    if "." in os.path.basename(path):
        return False
    try:
        with open(path, "rb") as f:
            return f.read(2) == b"#!"          # an extension-less script
    except OSError:
        return False


def _code_files():
    for d in CODE_DIRS:
        for dp, dn, fn in os.walk(os.path.join(REPO, d)):
            dn[:] = sorted(x for x in dn if x not in SKIP_DIRS)
            for f in sorted(fn):
                p = os.path.join(dp, f)
                if _is_code(p):
                    yield os.path.relpath(p, REPO).replace(os.sep, "/"), p


def _measure():
    long_files, wide_files = {}, {}
    for rel, p in _code_files():
        with open(p, encoding="utf-8", errors="replace") as f:
            lines = f.read().split("\n")
        if lines and lines[-1] == "":
            lines.pop()
        if len(lines) > MAX_LINES:
            long_files[rel] = len(lines)
        wide = [i + 1 for i, line in enumerate(lines) if len(line) > MAX_COLS]
        if wide:
            wide_files[rel] = wide
    return long_files, wide_files


@pytest.fixture(scope="module")
def measured():
    return _measure()


def test_no_new_file_over_600_lines(measured):
    new = {p: n for p, n in measured[0].items() if p not in OVER_600_ALLOWED}
    assert not new, "files over %d lines (split them by concept): %s" % (MAX_LINES, new)


def test_no_new_file_with_lines_over_120_columns(measured):
    new = {p: ln[:5] for p, ln in measured[1].items() if p not in LONG_LINES_ALLOWED}
    assert not new, "lines over %d characters (file: first line numbers): %s" % (MAX_COLS, new)


def test_allow_lists_only_shrink(measured):
    stale = sorted(set(OVER_600_ALLOWED) - set(measured[0])) + sorted(set(LONG_LINES_ALLOWED) - set(measured[1]))
    if stale:
        pytest.skip("no longer offending, delete from the allow-lists in test_structure.py: %s" % stale)


def test_the_checks_see_an_offender(tmp_path, monkeypatch):
    """The measurement itself, on a tree with a 601-line tool, a 121-column script and a long data file."""
    (tmp_path / "tools").mkdir()
    (tmp_path / "tools" / "big.py").write_text("x = 1\n" * 601)
    (tmp_path / "tools" / "wide").write_text("#!/bin/sh\n" + "#" * 121 + "\n")
    (tmp_path / "tools" / "data.json").write_text("[" + "1, " * 400 + "1]\n")
    monkeypatch.setattr(sys.modules[__name__], "REPO", str(tmp_path))
    long_files, wide_files = _measure()
    assert long_files == {"tools/big.py": 601}
    assert wide_files == {"tools/wide": [2]}


# ---- Python dependencies point down ------------------------------------------------------------------------------
PKG_DIR = os.path.join(REPO, "src", "osmag_llm")
ROS_MODULES = {"rospy", "roslib", "rosgraph", "rosbag", "rostest", "rosunit", "rosservice", "roslaunch",
               "actionlib", "tf", "tf2_ros", "tf2_py", "tf2_geometry_msgs", "genpy", "cv_bridge", "message_filters",
               "image_geometry", "dynamic_reconfigure", "rospkg"}
# rospkg: only the resource locator asks ROS where the package is (lazily; never required).
ROS_ALLOWED = {"osmag_llm.resources": {"rospkg"}}
# Cores that may still import ROS, with the issue that settles them.
CORE_ROS_ALLOWED = {}  # type: dict


def _module_name(path):
    rel = os.path.relpath(path, os.path.join(REPO, "src"))[:-3].replace(os.sep, ".")
    return rel[:-len(".__init__")] if rel.endswith(".__init__") else rel


def _imports(path):
    mod = _module_name(path)
    pkg = mod if path.endswith("__init__.py") else mod.rsplit(".", 1)[0]
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read(), path)
    out = set()
    for n in ast.walk(tree):
        if isinstance(n, ast.Import):
            out.update(a.name for a in n.names)
        elif isinstance(n, ast.ImportFrom):
            if n.level:
                base = pkg.split(".")[:len(pkg.split(".")) - (n.level - 1)]
                target = ".".join(base + ([n.module] if n.module else []))
            else:
                target = n.module or ""
            out.add(target)
            out.update(target + "." + a.name for a in n.names)   # from osmag_llm import msg
    return mod, out


def _is_wrapper(mod):
    """ROS wrappers: modules of a ``*_ros`` package, ``ros_node.py`` / ``ros_*.py`` modules, the CLI, test
    helpers."""
    parts = mod.split(".")
    return (any(p.endswith("_ros") for p in parts) or parts[-1] == "ros_node" or parts[-1].startswith("ros_")
            or "cli" in parts[1:2] or "testing" in parts[1:2])


def _is_entry(mod):
    """Command-line entry modules (``cli.py``, ``*_cli.py``): the application layer, which may use the simulator's
    world files and the CLI helpers (but not ROS)."""
    last = mod.split(".")[-1]
    return last == "cli" or last.endswith("_cli")


def _is_ros(name):
    top = name.split(".")[0]
    return (top in ROS_MODULES or top.endswith("_msgs") or top.endswith("_srvs")
            or re.match(r"osmag_llm\.(msg|srv)(\.|$)", name) is not None)


def _in(name, pkg):
    return name == pkg or name.startswith(pkg + ".")


@pytest.fixture(scope="module")
def graph():
    g = {}
    for dp, dn, fn in os.walk(PKG_DIR):
        dn[:] = [x for x in dn if x not in SKIP_DIRS]
        for f in fn:
            if f.endswith(".py"):
                mod, imps = _imports(os.path.join(dp, f))
                g[mod] = imps
    return g


def test_cores_import_no_ros(graph):
    bad = {}
    for mod, imps in graph.items():
        if _is_wrapper(mod) or mod in CORE_ROS_ALLOWED:
            continue
        ros = sorted(i for i in imps if _is_ros(i) and i.split(".")[0] not in ROS_ALLOWED.get(mod, ()))
        if ros:
            bad[mod] = ros
    assert not bad, "ROS-free cores import ROS (move it into a *_ros/ or ros_node.py wrapper): %s" % bad


def test_cores_import_neither_sim_nor_cli(graph):
    bad = {}
    for mod, imps in graph.items():
        if _is_wrapper(mod) or _is_entry(mod):
            continue
        up = sorted(i for i in imps if (_in(i, "osmag_llm.cli") or
                                        (_in(i, "osmag_llm.sim") and not _in(mod, "osmag_llm.sim"))))
        if up:
            bad[mod] = up
    assert not bad, "cores depend on the simulator or the CLI: %s" % bad


def test_map_model_is_the_bottom(graph):
    """osmag_llm.map imports no other part (only the shared resources / pose helpers)."""
    bad = {}
    for mod, imps in graph.items():
        if not _in(mod, "osmag_llm.map"):
            continue
        up = sorted(i for i in imps if _in(i, "osmag_llm") and not _in(i, "osmag_llm.map")
                    and i not in ("osmag_llm", "osmag_llm.resources", "osmag_llm.pose"))
        if up:
            bad[mod] = up
    assert not bad, bad


def test_the_import_check_sees_a_violation(tmp_path, monkeypatch):
    d = tmp_path / "src" / "osmag_llm" / "executive"
    d.mkdir(parents=True)
    (d / "bad.py").write_text("import rospy\nfrom ..sim import walls\nfrom osmag_llm import msg\n")
    monkeypatch.setattr(sys.modules[__name__], "REPO", str(tmp_path))
    mod, imps = _imports(str(d / "bad.py"))
    assert mod == "osmag_llm.executive.bad" and not _is_wrapper(mod)
    assert {"rospy", "osmag_llm.sim", "osmag_llm.msg"} <= imps
    assert _is_ros("rospy") and _is_ros("osmag_llm.msg") and _is_ros("nav_msgs.msg") and not _is_ros("numpy")


# ---- C++: the ROS-free headers include no ROS --------------------------------------------------------------------
ROS_FREE_HEADER_DIRS = ("include/osmag_llm/map", "include/osmag_llm/render", "include/osmag_llm/planner")
ROS_INCLUDE = re.compile(r'^\s*#\s*include\s*[<"](ros/|xmlrpcpp/|tf2_ros/|tf2/|costmap_2d/|nav_core/|pluginlib/|'
                         r'actionlib/|\w+_msgs/|\w+_srvs/|osmag_llm/[A-Z]\w*\.h|osmag_llm/ros/)', re.M)
# [A-Z]: generated message headers; osmag_llm/ros/: the ROS-side helper headers
# ROS-free headers that may still include ROS (none: the roscpp helpers are in include/osmag_llm/ros/)
ROS_HEADER_ALLOWED = {}  # type: dict


def test_ros_free_headers_include_no_ros():
    bad = {}
    for d in ROS_FREE_HEADER_DIRS:
        for dp, dn, fn in os.walk(os.path.join(REPO, d)):
            for f in fn:
                p = os.path.join(dp, f)
                rel = os.path.relpath(p, REPO).replace(os.sep, "/")
                if rel in ROS_HEADER_ALLOWED:
                    continue
                with open(p, encoding="utf-8") as fh:
                    text = fh.read()
                hits = [m.group(1) for m in ROS_INCLUDE.finditer(text)]
                if hits:
                    bad[rel] = hits
    assert not bad, "ROS includes in ROS-free headers: %s" % bad


# ---- one definition per unified concept ---------------------------------------------------------------------------
def _py_sources():
    for rel, p in _code_files():
        if rel.startswith(("src/", "scripts/", "tools/", "bench/")) and (rel.endswith(".py") or "." not in
                                                                         os.path.basename(rel)):
            with open(p, encoding="utf-8", errors="replace") as f:
                yield rel, f.read()


def _defs(text, names):
    return {n for n in names if re.search(r"^\s*def %s\(" % n, text, re.M)}


# concept -> (its home, a pattern only the home may contain, allowed elsewhere: path -> issue)
CONCEPTS = {
    "walls with door gaps": ("src/osmag_llm/map/walls.py",
                             re.compile(r"^\s*def (level_walls|raycast|segment_blocked|distance_to_walls|box_edges)\(",
                                        re.M), {}),
    "package resource lookup": ("src/osmag_llm/resources.py",
                                re.compile(r"rospkg\.RosPack|^\s*def find_binary\(|\"share\", \"osmag_llm\"", re.M),
                                {}),
    "yaw of a quaternion": ("src/osmag_llm/pose.py",
                            re.compile(r"atan2\(2\.0 \* \((\w+\.)?w \* (\w+\.)?z"),
                            {"src/osmag_llm/executive/ros_steps.py": 11, "src/osmag_llm/executive/ros_node.py": 11,
                             "scripts/osmag_kinematic_base": 14}),
    "quaternion of a yaw": ("src/osmag_llm/pose.py",
                            re.compile(r"math\.sin\([\w.]*yaw / 2"),
                            {"src/osmag_llm/executive/ros_steps.py": 11, "src/osmag_llm/executive/ros_node.py": 11}),
    "angle wrapping": ("src/osmag_llm/pose.py",
                       re.compile(r"atan2\(math\.sin\("),
                       {"src/osmag_llm/executive/ros_steps.py": 11, "src/osmag_llm/executive/search.py": 11,
                        "src/osmag_llm/executive/approach.py": 11, "src/osmag_llm/benchmark/content.py": 10,
                        "src/osmag_llm/evaluation/sim_detector.py": 10,
                        "scripts/osmag_kinematic_base": 14}),
    "polygon geometry": ("src/osmag_llm/map/geometry.py",
                         re.compile(r"^\s*def (point_in_polygon|polygon_area|signed_area|polygon_centroid|"
                                    r"dist_to_boundary|boundary_distance|point_segment_distance)\(", re.M), {}),
}


@pytest.fixture(scope="module")
def py_sources():
    return dict(_py_sources())


@pytest.mark.parametrize("concept", sorted(CONCEPTS))
def test_one_definition(concept, py_sources):
    home, pattern, allowed = CONCEPTS[concept]
    assert home in py_sources and pattern.search(py_sources[home]), "%s: its home %s lost it" % (concept, home)
    elsewhere = sorted(p for p, text in py_sources.items() if p != home and p not in allowed and pattern.search(text))
    assert not elsewhere, "%s is defined again outside %s: %s" % (concept, home, elsewhere)


# package paths from __file__ inside the package: only the resource locator (scripts and tools may find the checkout)
FILE_PATHS_ALLOWED = {}  # type: dict


def test_package_paths_only_from_the_locator(py_sources):
    bad = sorted(p for p, text in py_sources.items()
                 if p.startswith("src/osmag_llm/") and p != "src/osmag_llm/resources.py"
                 and p not in FILE_PATHS_ALLOWED and re.search(r"\b__file__\b", text))
    assert not bad, "package paths computed from __file__ (use osmag_llm.resources): %s" % bad


# C++: function -> its home; other .cpp files defining a function of that name are listed with their issue.
CPP_HOMES = {
    "sameLevel": "src/lib/map/levels.cpp",
    "levelsOverlap": "src/lib/map/levels.cpp",
    "pointInPolygon": "src/lib/map/geometry.cpp",
    "polygonArea": "src/lib/map/geometry.cpp",
    "polygonCentroid": "src/lib/map/geometry.cpp",
    "pointSegmentDistance": "src/lib/map/geometry.cpp",
}
# the polygon formulas themselves are header-only templates (include/osmag_llm/map/polygon_ops.h) that the map's
# functions above and the planner (on its Vec2) both call; level matching is in osmag_core, linked by both
CPP_DEFS_ALLOWED = {}  # type: dict
CPP_DEF = re.compile(r"^[A-Za-z][\w:<>,&* ]*\b(%s)\([^;]*$" % "|".join(CPP_HOMES), re.M)


def test_one_definition_cpp():
    found = {}
    for rel, p in _code_files():
        if rel.endswith(".cpp") and rel.startswith(("src/", "bench/")):
            with open(p, encoding="utf-8", errors="replace") as f:
                for m in CPP_DEF.finditer(f.read()):
                    found.setdefault(m.group(1), set()).add(rel)
    for name, home in CPP_HOMES.items():
        assert home in found.get(name, ()), "%s: its home %s lost it" % (name, home)
    again = {n: sorted(f - {CPP_HOMES[n]} - set(CPP_DEFS_ALLOWED)) for n, f in found.items()}
    again = {n: f for n, f in again.items() if f}
    assert not again, "defined again outside its home (use the map library's): %s" % again


# ---- docs: the file tables name files that exist ------------------------------------------------------------------
def _table_rows(text, header_re):
    """Rows (lists of cells) of the first Markdown table whose header line matches ``header_re``."""
    lines = text.split("\n")
    for i, line in enumerate(lines):
        if re.match(header_re, line):
            rows = []
            for row in lines[i + 2:]:
                if not row.startswith("|"):
                    break
                rows.append([c.strip() for c in row.strip().strip("|").split("|")])
            return rows
    return []


FILE_EXT = re.compile(r"\.(py|cpp|h|md|txt|yaml|json|osm|launch|cmake|sh|xml|rviz)$")


def _paths(cell):
    """Backticked tokens that name repository paths: a file name with an extension, or a path whose first part is
    a top-level entry of the repository (so topics like `osmag/closed_passages` are not taken for paths)."""
    top = set(os.listdir(REPO))
    out = []
    for tok in re.findall(r"`([^`]+)`", cell):
        tok = tok.split("::")[0].split(" ")[0].rstrip(",").split("#")[0]
        if "*" in tok or "{" in tok:
            continue
        if FILE_EXT.search(tok) or ("/" in tok and tok.split("/")[0] in top):
            out.append(tok)
    return out


def test_readme_layout_table_names_existing_paths():
    with open(os.path.join(REPO, "README.md"), encoding="utf-8") as f:
        rows = _table_rows(f.read(), r"\| path \| what \|")
    assert rows, "README.md has no layout table (| path | what |)"
    missing = []
    for cells in rows:
        bases = [t for t in re.findall(r"`([^`]+)`", cells[0]) if "*" not in t]   # every one names a path
        missing += [p for p in bases if not os.path.exists(os.path.join(REPO, p))]
        for sub in re.findall(r"`([^`*\s]+/)`", cells[1]):
            if not any(os.path.exists(os.path.join(REPO, b, sub)) for b in bases + [""]):
                missing.append("%s (under %s)" % (sub, ", ".join(bases)))
    assert not missing, "README layout table names paths that do not exist: %s" % missing


def test_where_is_table_names_existing_files():
    with open(os.path.join(REPO, "docs", "architecture.md"), encoding="utf-8") as f:
        rows = _table_rows(f.read(), r"\| where is")
    assert len(rows) >= 8, "docs/architecture.md needs its 'where is' table"
    missing = []
    for cells in rows:
        paths = _paths(" ".join(cells[1:]))
        assert paths, "row %r names no file" % cells[0]
        missing += [p for p in paths if not os.path.exists(os.path.join(REPO, p))]
    assert not missing, "docs/architecture.md 'where is' table names files that do not exist: %s" % missing


def test_doc_file_maps_name_existing_files():
    """The file maps (``| file | what it holds |``) at the top of the parts' docs."""
    docs = os.path.join(REPO, "docs")
    seen = 0
    missing = []
    for name in sorted(os.listdir(docs)):
        if not name.endswith(".md"):
            continue
        with open(os.path.join(docs, name), encoding="utf-8") as f:
            rows = _table_rows(f.read(), r"\| file \| what it holds \|")
        seen += bool(rows)
        for cells in rows:
            missing += ["%s: %s" % (name, p) for p in _paths(cells[0]) if not os.path.exists(os.path.join(REPO, p))]
    assert seen >= 4, "the file maps of the parts' docs are gone"
    assert not missing, "file maps name files that do not exist: %s" % missing
