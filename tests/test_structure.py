"""The layout rules a newcomer relies on: no import circle in the Python package (imports inside
functions count: they hide circles, they do not remove them), no file of logic over 450 lines,
and no function over 80 lines (Python or C++)."""

from __future__ import annotations

import ast
import os
import sys
import textwrap

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "scripts"))
import check_function_lengths  # noqa: E402
import check_includes  # noqa: E402  (the C++ include check's circle finder)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PACKAGE = os.path.join(ROOT, "addon", "coremorph")
MAX_FILE_LINES = 450
MAX_FUNCTION_LINES = 80


def _modules(package_dir: str, name: str) -> dict:
    """{dotted module name: path} of every .py file below package_dir."""
    out = {}
    for folder, dirs, files in os.walk(package_dir):
        dirs[:] = sorted(d for d in dirs if d not in ("__pycache__", "node_modules"))
        rel = os.path.relpath(folder, package_dir)
        prefix = name if rel == "." else name + "." + rel.replace(os.sep, ".")
        for f in sorted(files):
            if f.endswith(".py"):
                out[prefix if f == "__init__.py" else f"{prefix}.{f[:-3]}"] = os.path.join(folder, f)
            elif f.endswith(".pyi") and not os.path.exists(os.path.join(folder, f[:-1])):  # a native module's stub
                out[f"{prefix}.{f[:-4]}"] = os.path.join(folder, f)
    return out


def _imports(modules: dict, mod: str):
    """(line, imported parent module, [names]) of every import statement in mod, at any depth."""
    path = modules[mod]
    here = mod if path.endswith("__init__.py") else mod.rpartition(".")[0]
    with open(path, encoding="utf-8") as fh:
        tree = ast.parse(fh.read(), path)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name, []
        elif isinstance(node, ast.ImportFrom):
            parent = node.module or ""
            if node.level:
                base = here.split(".")[:len(here.split(".")) - (node.level - 1)]
                parent = ".".join(base + ([node.module] if node.module else []))
            yield node.lineno, parent, [a.name for a in node.names]


def import_graph(package_dir: str, name: str) -> dict:
    """{module: set of package modules it imports}, from every import statement, at any depth."""
    modules = _modules(package_dir, name)
    graph = {}
    for mod in modules:
        edges = set()
        for _, parent, names in _imports(modules, mod):
            targets = [f"{parent}.{n}" if f"{parent}.{n}" in modules else parent for n in names] or [parent]
            edges.update(t for t in targets if t in modules and t != mod)
        graph[mod] = edges
    return graph


def test_every_import_inside_the_package_names_a_module_that_exists():
    """Imports inside functions run late; one that names a moved module would fail only then."""
    modules = _modules(PACKAGE, "coremorph")
    broken = [f"{os.path.relpath(modules[mod], ROOT)}:{line}: {parent}"
              for mod in modules for line, parent, _ in _imports(modules, mod)
              if parent.split(".")[0] == "coremorph" and parent not in modules]
    assert broken == []


def cycles(graph: dict) -> list:
    """One circle through each set of modules that import one another (check_includes' Tarjan)."""
    return check_includes.cycles({m: sorted(e) for m, e in graph.items()})


def test_the_package_has_no_import_circle():
    graph = import_graph(PACKAGE, "coremorph")
    assert "coremorph.faces.stream" in graph and graph["coremorph.faces.stream"], "the graph is empty: the walk is broken"
    assert cycles(graph) == []


def test_a_circle_behind_a_function_level_import_is_found(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from .sub import b\n")
    (pkg / "sub" / "b.py").write_text(textwrap.dedent("""\
        def late():
            from .. import a
            return a
        """))
    (pkg / "c.py").write_text("from . import a\n")
    assert cycles(import_graph(str(pkg), "pkg")) == [["pkg.a", "pkg.sub.b", "pkg.a"]]


def _logic_files():
    for top in ("addon", "native", "scripts", "tests", "blender_tests", "tools"):
        for folder, dirs, files in os.walk(os.path.join(ROOT, top)):
            dirs[:] = [d for d in dirs if d not in ("node_modules", "__pycache__", "third_party")]
            for f in files:
                if f.endswith((".py", ".cpp", ".hpp", ".h", ".js", ".sh")):
                    yield os.path.join(folder, f)


def test_no_file_of_logic_is_over_450_lines():
    sizes = {}
    for path in _logic_files():
        with open(path, encoding="utf-8", errors="replace") as fh:
            sizes[os.path.relpath(path, ROOT)] = sum(1 for _ in fh)
    assert len(sizes) > 100, "too few files found: the walk is broken"
    assert {p: n for p, n in sizes.items() if n > MAX_FILE_LINES} == {}


def test_no_python_function_is_over_80_lines():
    long = {}
    for path in _logic_files():
        if not path.endswith(".py"):
            continue
        with open(path, encoding="utf-8") as fh:
            tree = ast.parse(fh.read(), path)
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.end_lineno - node.lineno >= MAX_FUNCTION_LINES:
                long[f"{os.path.relpath(path, ROOT)}:{node.name}"] = node.end_lineno - node.lineno + 1
    assert long == {}


def test_no_cpp_function_is_over_80_lines():
    sources = [p for p in _logic_files() if p.endswith((".cpp", ".hpp", ".h"))]
    assert len(sources) > 100, "too few C++ files found: the walk is broken"
    long = {}
    for path in sources:
        with open(path, encoding="utf-8") as fh:
            for n, first, name in check_function_lengths.function_lengths(fh.read()):
                if n > MAX_FUNCTION_LINES:
                    long[f"{os.path.relpath(path, ROOT)}:{first}:{name}"] = n
    assert long == {}


def test_the_cpp_function_counter_sees_bodies_not_namespaces_or_classes():
    body = "\n".join(f"  x += {k};  // a {{ brace in a comment" for k in range(90))
    text = f"""#include "a.hpp"
namespace n {{
struct S {{
  int f() const {{ return '{{'; }}
}};
int long_one(int x,
             int y) {{
{body}
  const char* s = "}}";
  return x + y;
}}
}}  // namespace n
"""
    lengths = {name: n for n, _, name in check_function_lengths.function_lengths(text)}
    assert lengths == {"f": 1, "long_one": 95}  # from its signature to its closing brace


@pytest.mark.parametrize("name", ["morph", "regions", "face_composite", "face_stream", "face_space", "api", "facespace"])
def test_old_flat_module_names_are_gone(name):
    assert not os.path.exists(os.path.join(PACKAGE, name + ".py"))
    with pytest.raises(ImportError):
        __import__(f"coremorph.{name}")
