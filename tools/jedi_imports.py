"""How many of the cross-module imports in app/, renderer/ and localization/ Jedi follows.

    python tools/jedi_imports.py

Jedi is given the checkout alone as its path, so what is installed (visilab's editable
finder, which no editor reads) does not count. An import counts as followed when Jedi's goto
on the imported name lands in a file of this checkout. Prints the ratio and the imports it
could not follow; tests/test_editor_imports.py asserts the ratio.

Jedi does not read an ``__init__.pyi`` beside an ``__init__.py`` (jedi issue 2062), so the
lazy names of ``visilab.localization`` stay unfollowed here; Pyright and mypy read the stub.
"""
import ast
import sys
from pathlib import Path

import jedi

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("app", "renderer", "localization")


def project_imports(path: Path):
    """(line, column, text) of each imported name that comes from this project."""
    source = path.read_text()
    lines = source.splitlines()
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.ImportFrom):
            continue
        module = node.module or ""
        if node.level == 0 and not module.startswith("visilab"):
            continue
        for alias in node.names:
            # find the name on the statement's lines
            for row in range(node.lineno, (node.end_lineno or node.lineno) + 1):
                line = lines[row - 1]
                col = line.find(alias.name, line.find("import") + 6 if row == node.lineno else 0)
                if col >= 0:
                    yield row, col, f"{'.' * node.level}{module} import {alias.name}"
                    break


def unfollowed_imports() -> tuple[int, list[str]]:
    """The number of imports, and ``path:line: import`` for each one Jedi does not follow."""
    project = jedi.Project(ROOT, sys_path=[str(ROOT)], smart_sys_path=False)
    environment = jedi.InterpreterEnvironment()  # in this process: 10 times faster than a subprocess
    total, missed = 0, []
    for folder in FOLDERS:
        for path in sorted((ROOT / folder).rglob("*.py")):
            script = jedi.Script(path=str(path), project=project, environment=environment)
            for row, col, text in project_imports(path):
                total += 1
                names = script.goto(row, col, follow_imports=True)
                if not any(n.module_path and ROOT in Path(n.module_path).parents for n in names):
                    missed.append(f"{path.relative_to(ROOT)}:{row}: {text}")
    return total, missed


def main() -> int:
    total, missed = unfollowed_imports()
    followed = total - len(missed)
    print(f"Jedi followed {followed} of {total} cross-module imports ({followed / total:.0%})")
    for line in missed:
        print("  not followed:", line)
    return 0 if followed >= 0.95 * total else 1


if __name__ == "__main__":
    sys.exit(main())
