"""The packages' import graph (read from the source): no cycles, no import
from a layer above, each package's public names importable."""

import importlib
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "docs"))
import import_graph  # noqa: E402


@pytest.fixture(scope="module")
def graph():
    return import_graph.graph(ROOT)


def test_no_import_cycles(graph):
    mods, edges, _ = graph
    assert import_graph.cycles(mods, edges) == []


def test_imports_only_from_own_package_or_below(graph):
    _, edges, _ = graph
    layer = import_graph.LAYER
    bad = [(a, b) for a, b in edges if a.split(".")[0] != b.split(".")[0]
           and layer[b.split(".")[0]] >= layer[a.split(".")[0]]]
    assert bad == []


def test_cycle_detection_finds_a_planted_cycle():
    mods = {"a": None, "b": None, "c": None}
    assert import_graph.cycles(mods, {("a", "b"), ("b", "c"), ("c", "a")}) == [["a", "b", "c"]]
    assert import_graph.cycles(mods, {("a", "b"), ("b", "c")}) == []


@pytest.mark.parametrize("package", ["surfacing", "surfacing.exchange", "landmarks", "landmarks.measurements",
                                     "patterns", "scanblock"])
def test_public_names_exist(package):
    mod = importlib.import_module(package)
    missing = [n for n in mod.__all__ if not hasattr(mod, n)]
    assert missing == []


def test_patterns_knows_nothing_of_scans(graph):
    _, edges, _ = graph
    used = {b for a, b in edges if a.startswith("patterns") and not b.startswith("patterns")}
    assert used <= {"surfacing.errors", "surfacing"}, used


def test_scanblock_import_is_light():
    """``import scanblock`` (the CLI's --version) loads no package of the method."""
    import subprocess

    code = "import sys, scanblock; print(sorted(m for m in ('surfacing', 'landmarks', 'patterns', 'numpy') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


@pytest.mark.parametrize("argv, shown, loaded", [
    (["--version"], "scanblock ", []),
    (["sections", "--help"], "(default 2)", ["numpy", "scipy", "surfacing"]),
    (["validate", "--help"], "(default 4: ISO heights)", None)])
def test_the_command_line_parser_is_light(argv, shown, loaded):
    """``scanblock --version`` loads no package of the method, and a command's help
    only what holds the defaults it shows (read when shown, not to build the parser)."""
    import subprocess

    code = ("import sys, runpy\nsys.argv = ['scanblock', *sys.argv[1:]]\ntry:\n"
            "    runpy.run_module('scanblock', run_name='__main__')\nexcept SystemExit:\n    pass\n"
            "print(sorted(m for m in ('surfacing', 'landmarks', 'patterns', 'numpy', 'scipy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, check=True).stdout
    assert shown in " ".join(out.split())
    if loaded is not None:
        assert out.strip().splitlines()[-1] == str(loaded)
