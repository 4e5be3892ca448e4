"""The layers of ARCHITECTURE.md hold: dimerbase <- sim <- dimerviz, one way.

Read from the source (ast), so a new import anywhere in a module, at the top or inside a
function, is seen; and checked by importing, so ``import dimerviz`` stays free of LAMMPS.
"""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def imported_packages(path: Path) -> dict[str, list[tuple[int, bool]]]:
    """Top-level package -> [(line, at module level?)] of every import in ``path``."""
    tree = ast.parse(path.read_text(), str(path))
    top_level = {id(n) for n in tree.body}
    for n in tree.body:  # imports under `if TYPE_CHECKING:` or try/except at module level count as top level
        if isinstance(n, (ast.If, ast.Try)):
            top_level |= {id(m) for m in ast.walk(n)}
    found: dict[str, list[tuple[int, bool]]] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            names = [node.module]
        else:
            continue
        for name in names:
            found.setdefault(name.split(".")[0], []).append((node.lineno, id(node) in top_level))
    return found


def modules(package: str) -> list[Path]:
    """Every module of ``package``, its subpackages' too (``dimerviz/readers/``)."""
    return sorted((ROOT / package).rglob("*.py"))


@pytest.mark.parametrize("package, forbidden", [("dimerbase", {"dimerviz", "sim", "lammps"}), ("sim", {"dimerviz"})])
def test_lower_layers_never_import_upper_ones(package, forbidden):
    bad = [
        f"{path.relative_to(ROOT)}:{line} imports {name}"
        for path in modules(package)
        for name, where in imported_packages(path).items()
        if name in forbidden
        for line, _ in where
    ]
    assert modules(package) and not bad, bad


def test_dimerviz_calls_sim_only_inside_functions_and_never_lammps():
    bad = []
    for path in modules("dimerviz"):
        found = imported_packages(path)
        bad += [f"{path.name}:{line} imports sim at module level" for line, top in found.get("sim", []) if top]
        bad += [f"{path.name}:{line} imports lammps" for line, _ in found.get("lammps", [])]
    assert not bad, bad
    assert any(p.parent.name == "readers" for p in modules("dimerviz"))  # subpackages are read too


DRAWING = {"scene", "render", "viewer", "animate", "images", "panels"}


@pytest.mark.parametrize("module", ["export.py", "exchange.py", "analysis.py", "voronoi.py", "packing.py"])
def test_exporters_and_kernels_import_no_drawing_module(module):
    tree = ast.parse((ROOT / "dimerviz" / module).read_text())
    rel = [
        (n.lineno, n.module)
        for n in ast.walk(tree)
        if isinstance(n, ast.ImportFrom) and n.level == 1 and (n.module or "").split(".")[0] in DRAWING
    ]
    assert not rel, rel


def test_importing_dimerviz_loads_neither_sim_nor_lammps_nor_mpi():
    code = (
        "import sys, dimerviz, dimerviz.analysis, dimerviz.readers, dimerviz.export, dimerviz.scene\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('sim', 'lammps', 'mpi4py')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_importing_dimerviz_and_building_the_cli_loads_nothing_heavy():
    code = (
        "import sys; sys.modules['lammps'] = None\n"  # and needs no LAMMPS installed
        "import dimerviz, dimerviz.cli; dimerviz.cli.build_parser()\n"
        "heavy = ('pyvista', 'vtk', 'scipy.spatial', 'dask', 'lammps', 'matplotlib', 'sim.driver', 'numpy')\n"
        "print(sorted(m for m in heavy if sys.modules.get(m) is not None))"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "[]", r.stdout + r.stderr


def module_imports(path: Path, package: str) -> set[str]:
    """The modules of ``package`` that ``path`` imports, anywhere in it (functions, TYPE_CHECKING too)."""
    here = ".".join(path.relative_to(ROOT).with_suffix("").parts)
    pkg = here.rsplit(".", 1)[0] if path.name != "__init__.py" else here.removesuffix(".__init__")
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            names = [mod] + [f"{mod}.{a.name}" for a in node.names]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            continue
        out |= {n for n in names if n.split(".")[0] == package}
    return out


@pytest.mark.parametrize("package", ["dimerviz", "sim", "dimerbase"])
def test_no_import_circles_inside_a_package(package):
    mods = {".".join(p.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__"): p for p in modules(package)}
    graph = {m: {t for t in module_imports(p, package) if t in mods and t != m and not mods[t].name == "__init__.py"}
             for m, p in mods.items() if p.name != "__init__.py"}  # fmt: skip
    state, cycles = {}, []

    def visit(m, stack):
        state[m] = "open"
        for t in sorted(graph.get(m, ())):
            if state.get(t) == "open":
                cycles.append(stack[stack.index(t) :] + [t] if t in stack else [m, t])
            elif t not in state:
                visit(t, stack + [t])
        state[m] = "done"

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    assert not cycles, cycles


def test_every_package_is_installed():
    # pyproject.toml lists the packages a wheel holds; one left out installs a CLI that cannot import it
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {
        ".".join(p.parent.relative_to(ROOT).parts)
        for top in ("dimerbase", "dimerviz", "sim")
        for p in (ROOT / top).rglob("__init__.py")
    }
    assert found == listed, f"in the source but not pyproject.toml: {sorted(found - listed)}"
