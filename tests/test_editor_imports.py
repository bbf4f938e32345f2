"""An editor on a checkout with nothing installed follows the imports between the packages."""
import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def load_tool():
    spec = importlib.util.spec_from_file_location("jedi_imports", ROOT / "tools" / "jedi_imports.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_jedi_follows_the_cross_module_imports():
    total, missed = load_tool().unfollowed_imports()
    assert len(missed) <= 0.05 * total, "\n".join(missed)
    # What it misses are the lazy names of visilab.localization (Jedi does not read the
    # __init__.pyi beside an __init__.py, jedi issue 2062); any other miss is an import an
    # editor cannot follow, such as an absolute ``visilab.renderer`` one.
    assert all(line.split(": ", 1)[1].startswith(("..localization import", "...localization import"))
               for line in missed), "\n".join(missed)
