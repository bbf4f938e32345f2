"""How many of the cross-module imports in app/, renderer/ and localization/ Jedi follows.

Run it with a Python that has Jedi and NOT visilab installed, from anywhere:

    python tools/jedi_imports.py

An import counts as followed when Jedi's goto on the imported name lands in a file of this
checkout. Prints the ratio and the imports it could not follow.
"""
import ast
import sys
from pathlib import Path

import jedi

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("app", "renderer", "localization")


def project_imports(path: Path):
    """(line, column, text) of each imported name that comes from this project."""
    tree = ast.parse(path.read_text())
    lines = path.read_text().splitlines()
    for node in ast.walk(tree):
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


def main() -> int:
    project = jedi.Project(ROOT, added_sys_path=(), smart_sys_path=True)
    followed, missed = 0, []
    for folder in FOLDERS:
        for path in sorted((ROOT / folder).rglob("*.py")):
            for row, col, text in project_imports(path):
                script = jedi.Script(path=str(path), project=project)
                names = script.goto(row, col, follow_imports=True)
                if any(n.module_path and ROOT in Path(n.module_path).parents for n in names):
                    followed += 1
                else:
                    missed.append(f"{path.relative_to(ROOT)}:{row}: {text}")
    total = followed + len(missed)
    print(f"Jedi followed {followed} of {total} cross-module imports ({followed / total:.0%})")
    for line in missed:
        print("  not followed:", line)
    return 0 if followed >= 0.95 * total else 1


if __name__ == "__main__":
    sys.exit(main())
