"""The package's shape, as the table of modules in docs/code.md states it."""

import ast
import re

from ..conftest import ROOT

PACKAGE = ROOT / "lsyspipe"


def _table_order():
    """The modules of the table of docs/code.md, top to bottom."""
    text = (ROOT / "docs" / "code.md").read_text()
    table = text[text.index("| module | what it does |") :].split("\n\n", 1)[0]
    return [
        m
        for row in table.splitlines()[2:]
        for m in re.findall(r"`([\w/]+)\.py`", row.split("|")[1])
    ]


def _imports(module):
    """The package's modules that ``module`` (``gallery/entry`` for a subpackage's) imports
    at run time, not for types alone, named as the table names them."""
    tree = ast.parse((PACKAGE / f"{module}.py").read_text())
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            node.body = []  # imports for annotations only: never run
    package = module.split("/")[:-1]
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level >= 1:
            base = package[: len(package) - (node.level - 1)]
            if node.module:
                named = "/".join([*base, *node.module.split(".")])
                found.add(named)
                # `from .gallery import entry`: the module entry of the subpackage
                found |= {
                    f"{named}/{alias.name}"
                    for alias in node.names
                    if (PACKAGE / named / f"{alias.name}.py").is_file()
                }
            else:
                found |= {"/".join([*base, alias.name]) for alias in node.names}
    # A subpackage is its __init__ as the table names it.
    return {f"{name}/__init__" if (PACKAGE / name).is_dir() else name for name in found}


def _has_code(module):
    """Whether ``module`` does more than document and re-export."""
    tree = ast.parse((PACKAGE / f"{module}.py").read_text())
    return any(isinstance(n, (ast.FunctionDef, ast.ClassDef)) for n in tree.body)


def test_every_module_of_the_package_is_in_the_readme_table():
    modules = {
        str(p.relative_to(PACKAGE).with_suffix(""))
        for p in PACKAGE.rglob("*.py")
        if p.parent.name != "cli"  # the CLI stands above every module: it is none of them
    }
    # Subpackages whose __init__ holds only a docstring, or re-exports, are none of them.
    modules -= {"__init__", "__main__"}
    modules -= {m for m in modules if m.endswith("/__init__") and not _has_code(m)}
    assert set(_table_order()) == modules


def test_no_module_imports_one_that_stands_after_it_in_the_readme_table():
    order = _table_order()
    late = {
        (module, imported)
        for module in order
        for imported in _imports(module)
        if imported in order and order.index(imported) > order.index(module)
    }
    assert late == set()
