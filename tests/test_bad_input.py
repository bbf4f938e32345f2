"""The bad input a hostile try found (issue 15), one case a row: the command, the exit status,
the line it must print, and that no file it was not asked to write has changed.

Devices are private copies made with ``mknod`` when the tests run as root, so that a
regression replaces a copy, never the machine's own ``/dev/full`` or ``/dev/null``.
"""
from __future__ import annotations

import hashlib
import os
import stat
import struct
import threading
import warnings
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np
import pytest

from visilab.app.cli import main

DEVICES = {"full": (1, 7), "null": (1, 3)}


def device(tmp: Path, name: str) -> str:
    """A character device that behaves as /dev/NAME: a private copy when we may make one."""
    if os.geteuid() != 0:
        return f"/dev/{name}"  # not ours to replace, and the old code could not (no write access to /dev)
    path = tmp / name
    try:
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(*DEVICES[name]))
    except PermissionError:  # a container without CAP_MKNOD: the real one (the writer only writes into it)
        return f"/dev/{name}"
    return str(path)


def textured(seed: int) -> np.ndarray:
    """A 160x120 image of random rectangles: plenty of SIFT keypoints."""
    rng = np.random.default_rng(seed)
    image = np.full((120, 160, 3), 128, np.uint8)
    for _ in range(40):
        x, y, w, h = (int(v) for v in rng.integers([0, 0, 5, 5], [160, 120, 30, 30]))
        cv2.rectangle(image, (x, y), (x + w, y + h), tuple(int(c) for c in rng.integers(0, 256, 3)), -1)
    return image


def images(folder: Path, seeds, names=None) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    for name, seed in zip(names or [f"{i}.png" for i in range(len(seeds))], seeds):
        cv2.imwrite(str(folder / name), textured(seed))
    return folder


def huge_png(path: Path, width: int = 40000, height: int = 30000) -> None:
    """A grey PNG over OpenCV's 2^30-pixel limit (and visilab's 2^26): a real header, one row of data (a tiny file)."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(b"\0" * (width + 1)))
                     + chunk(b"IEND", b""))


def snapshot(root: Path) -> dict:
    """Every path under ``root`` with its kind, and the bytes and mode of regular files."""
    state = {}
    for path in sorted(root.rglob("*")):
        info = os.lstat(path)
        if stat.S_ISLNK(info.st_mode):
            state[path] = ("link", os.readlink(path))
        elif stat.S_ISREG(info.st_mode):
            state[path] = ("file", stat.S_IMODE(info.st_mode), hashlib.sha256(path.read_bytes()).hexdigest())
        elif stat.S_ISDIR(info.st_mode):
            state[path] = ("dir",)
        else:
            state[path] = ("special", stat.S_IFMT(info.st_mode), info.st_rdev)
    return state


@pytest.fixture(scope="module")
def shared(tmp_path_factory):
    """A map folder and a model trained on it, for the localisation rows."""
    root = tmp_path_factory.mktemp("shared")
    map_dir = images(root / "map", range(8))
    model = root / "model.npz"
    assert main(["train", str(map_dir), "--out", str(model), "--method", "fabmap", "--words", "40", "--no-progress"]) == 0
    return {"map": str(map_dir), "model": str(model), "root": root}


@dataclass
class Row:
    name: str
    argv: list[str]
    status: int
    stderr: str  # a distinctive part of the line visilab must print ("" when it must print nothing)
    setup: object = None  # setup(tmp, monkeypatch) -> dict of extra {placeholders}
    changes: tuple = ()  # paths under tmp that the command is asked to write
    check: object = None  # check(tmp) after the run: what the row is about, beyond the snapshot
    cwd: str | None = None  # run inside tmp/cwd
    marks: list = field(default_factory=list)


# -- setups and checks -------------------------------------------------------------------

def _full(tmp, mp):
    return {"full": device(tmp, "full")}


def _null(tmp, mp):
    return {"null": device(tmp, "null")}


def _is_device(name):
    def check(tmp):
        path = tmp / name if (tmp / name).exists() else Path(f"/dev/{name}")
        assert stat.S_ISCHR(os.lstat(path).st_mode), f"{path} is no longer a device"
    return check


def _symlink(tmp, mp):
    (tmp / "real.png").write_bytes(b"old")
    (tmp / "link.png").symlink_to("real.png")


def _link_kept(tmp):
    assert os.readlink(tmp / "link.png") == "real.png"
    assert cv2.imread(str(tmp / "real.png")).shape == (48, 64, 3)


def _fifo(tmp, mp):
    os.mkfifo(tmp / "out.png")
    received = []

    def read():
        with open(tmp / "out.png", "rb") as pipe:
            received.append(pipe.read())
    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    mp.setattr(Row, "reader", (reader, received), raising=False)


def _fifo_got_png(tmp):
    reader, received = Row.reader
    reader.join(10)
    assert stat.S_ISFIFO(os.lstat(tmp / "out.png").st_mode)
    assert received and received[0].startswith(b"\x89PNG")


def _read_only(tmp, mp):
    (tmp / "out.png").write_bytes(b"keep me")
    (tmp / "out.png").chmod(0o444)


def _stale_temporary(tmp, mp):
    (tmp / ".out.png.k1ll3d.tmp").write_bytes(b"left by a SIGKILL")


def _no_stale_temporary(tmp):
    assert sorted(p.name for p in tmp.iterdir()) == ["out.png"]


def _mesh(text: str, encoding="utf-8"):
    def setup(tmp, mp):
        (tmp / "mesh.obj").write_text(text, encoding=encoding)
    return setup


CUBE = ("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
        "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n")


def _tiny_mesh_limit(tmp, mp):
    from visilab.renderer import obj

    mp.setattr(obj, "MAX_TRIANGLES", 10)  # the cube has 12
    (tmp / "mesh.obj").write_text(CUBE)


def _huge_in_map(tmp, mp):
    images(tmp / "map", range(8))
    huge_png(tmp / "map" / "huge.png")


def _huge_in_queries(tmp, mp):
    images(tmp / "q", [2, 5])
    huge_png(tmp / "q" / "huge.png")


def _broken_link_in_queries(tmp, mp):
    images(tmp / "q", [2, 5])
    (tmp / "q" / "gone.png").symlink_to("nowhere.png")


def _flat_map(tmp, mp):
    (tmp / "map").mkdir()
    for i in range(6):
        cv2.imwrite(str(tmp / "map" / f"{i}.png"), np.full((120, 160, 3), 128, np.uint8))


def _dataset_folder(tmp, mp):
    (tmp / "d").mkdir()
    (tmp / "d" / "notes.txt").write_text("mine")


TINY_LIBRARY = {"seed": 5, "frames": 12, "size": (96, 72)}


def _tiny_cache(tmp, mp):
    from visilab.localization import study
    from visilab.localization.synthetic import SynthConfig, cache

    mp.setenv("VISILAB_CACHE_DIR", str(tmp / "cache"))
    mp.setattr(cache, "DEFAULT_CONFIG", SynthConfig(**TINY_LIBRARY))
    mp.setattr(study, "DEFAULT_TRAINING", dict(study.DEFAULT_TRAINING, n_words=60))
    return cache


def _missing_library_image(tmp, mp):
    cache = _tiny_cache(tmp, mp)
    (cache.ensure_default_dataset() / "map" / "000003.png").unlink()


def _library_image_back(tmp):
    assert cv2.imread(str(tmp / "cache" / "synthetic-library" / "map" / "000003.png")).shape == (72, 96, 3)


def _corrupt_study_model(tmp, mp):
    _tiny_cache(tmp, mp)
    from visilab.localization import study

    _, folder = study.ensure_default_study()
    model = folder / "fabmap.npz"
    data = bytearray(model.read_bytes())
    data[len(data) // 2:len(data) // 2 + 64] = b"\0" * 64  # same size, broken inside
    model.write_bytes(bytes(data))


def _study_model_rebuilt(tmp):
    from visilab.localization import load_model

    assert load_model(tmp / "cache" / "default-study" / "fabmap.npz").method == "fabmap"


RENDER = ["render", "--size", "64x48", "--no-info"]
QUERY = ["--method", "fabmap", "--words", "40", "--no-progress"]
ROWS = [
    # 1. outputs that are not regular files: written through, never replaced
    Row("out-full-device", [*RENDER, "--out", "{full}"], 2, "cannot write {full}: No space left on device",
        setup=_full, check=_is_device("full")),
    Row("out-null-device", [*RENDER, "--out", "{null}"], 0, "", setup=_null, check=_is_device("null")),
    Row("localize-out-null-device", ["localize", "{model}", "{map}", "--out", "{null}", "--no-progress"], 0, "",
        setup=_null, check=_is_device("null")),
    Row("out-symlink", [*RENDER, "--out", "{tmp}/link.png"], 0, "", setup=_symlink, changes=("real.png",), check=_link_kept),
    Row("out-fifo", [*RENDER, "--out", "{tmp}/out.png"], 0, "", setup=_fifo, check=_fifo_got_png),
    # 2. sizes: refused before anything is allocated, naming the limit
    Row("precision-huge", [*RENDER, "--precision", "100000", "--out", "{tmp}/o.png"], 2, "--precision: at most 1024"),
    Row("shadowmap-size-before-precision", [*RENDER, "--shadowmap-size", "8192", "--precision", "100000",
                                            "--out", "{tmp}/o.png"], 2, "--shadowmap-size: must be in 16..4096"),
    Row("size-huge", [*RENDER[:1], "--size", "9000x10", "--out", "{tmp}/o.png"], 2, "sides must be in 1..8192"),
    Row("obj-too-many-triangles", [*RENDER, "--mesh", "{tmp}/mesh.obj", "--out", "{tmp}/o.png"], 2,
        "mesh.obj:14: more than the limit of 10 triangles", setup=_tiny_mesh_limit),
    # 3. an image over OpenCV's pixel limit: unreadable, named, skippable
    Row("huge-image-train", ["train", "{tmp}/map", "--out", "{tmp}/m.npz", *QUERY], 2,
        "huge.png: not a readable image (1,200,000,000 pixels, over visilab's limit", setup=_huge_in_map),
    Row("huge-image-train-skip-bad", ["train", "{tmp}/map", "--out", "{tmp}/m.npz", "--skip-bad", *QUERY], 0,
        "huge.png: not a readable image (1,200,000,000 pixels, over visilab's limit", setup=_huge_in_map, changes=("m.npz",)),
    Row("huge-image-localize", ["localize", "{model}", "{tmp}/q", "--out", "{tmp}/r.csv", "--no-progress"], 2,
        "huge.png: not a readable image (1,200,000,000 pixels, over visilab's limit", setup=_huge_in_queries),
    # 4. outputs that collide
    Row("out-is-dump", [*RENDER, "--out", "{tmp}/a.png", "--dump", "{tmp}/a.png"], 2, "--out and --dump name the same file"),
    Row("out-is-mesh", [*RENDER, "--mesh", "{tmp}/mesh.obj", "--out", "{tmp}/mesh.obj"], 2,
        "--out {tmp}/mesh.obj would replace the mesh", setup=_mesh(CUBE)),
    # 5. OBJ coordinates that overflow when scaled; a BOM is read
    Row("obj-1e300", [*RENDER, "--mesh", "{tmp}/mesh.obj", "--out", "{tmp}/o.png"], 2,
        "mesh.obj: coordinates too large", setup=_mesh(CUBE.replace("v 1 ", "v 1e300 "))),
    Row("obj-bom", [*RENDER, "--mesh", "{tmp}/mesh.obj", "--out", "{tmp}/o.png"], 0, "",
        setup=_mesh(CUBE, encoding="utf-8-sig"), changes=("o.png",)),
    # 6. dataset synth --force on the working directory or above it
    Row("synth-force-cwd", ["dataset", "synth", "--out", ".", "--force", "--frames", "2", "--size", "32x24"], 2,
        "contains the working directory", setup=_dataset_folder, cwd="d"),
    Row("synth-force-parent", ["dataset", "synth", "--out", "..", "--force", "--frames", "2", "--size", "32x24"], 2,
        "contains the working directory", setup=_dataset_folder, cwd="d"),
    # 7. the cache: a missing or corrupt file is named and its entry rebuilt
    Row("cache-missing-image", ["dataset", "default"], 0, "map/000003.png is missing; rebuilding",
        setup=_missing_library_image, changes=("cache",), check=_library_image_back),
    Row("cache-corrupt-model", ["train", "--no-progress"], 0, "fabmap.npz: not a readable visilab model",
        setup=_corrupt_study_model, changes=("cache",), check=_study_model_rebuilt),
    # 8. messages that said the wrong thing, or nothing
    Row("flat-map-images", ["train", "{tmp}/map", "--out", "{tmp}/m.npz", "--words", "20", "--no-progress"], 2,
        "the GIST of every map frame is the same", setup=_flat_map),
    Row("broken-link-query", ["localize", "{model}", "{tmp}/q", "--out", "{tmp}/r.csv", "--no-progress"], 0,
        "gone.png: a broken link, not read", setup=_broken_link_in_queries, changes=("r.csv",)),
    Row("read-only-output", [*RENDER, "--out", "{tmp}/out.png"], 2, "cannot write {tmp}/out.png: it is read-only",
        setup=_read_only),
    Row("negative-bias", [*RENDER, "--bias", "-1", "--out", "{tmp}/o.png"], 2, "--bias: must be >= 0"),
    Row("bench-missing-data", ["bench", "localize", "--data", "/nonexistent", "--quick", "--json", "{tmp}/b.json"], 2,
        "--data /nonexistent: no such folder"),
    # 9. temporaries a killed run left behind are cleaned at the next write
    Row("stale-temporary", [*RENDER, "--out", "{tmp}/out.png"], 0, "", setup=_stale_temporary,
        changes=("out.png", ".out.png.k1ll3d.tmp"), check=_no_stale_temporary),
]


@pytest.mark.parametrize("row", ROWS, ids=[r.name for r in ROWS])
def test_bad_input(row, tmp_path, shared, monkeypatch, capsys, gl_context):
    values = {"tmp": str(tmp_path), **{k: str(v) for k, v in shared.items()}}
    if row.setup:
        values.update(row.setup(tmp_path, monkeypatch) or {})
    if row.cwd:
        monkeypatch.chdir(tmp_path / row.cwd)
    before = {**snapshot(tmp_path), **snapshot(shared["root"])}
    capsys.readouterr()
    with warnings.catch_warnings():
        warnings.simplefilter("default", UserWarning)  # visilab's own warnings are printed as lines
        try:
            status = main([part.format(**values) for part in row.argv])
        except SystemExit as exc:  # argparse's own refusals
            status = exc.code
    err = capsys.readouterr().err
    assert status == row.status, err
    expected = row.stderr.format(**values)
    assert expected in err if expected else err == ""
    assert "Traceback" not in err
    after = {**snapshot(tmp_path), **snapshot(shared["root"])}
    allowed = [tmp_path / name for name in row.changes]
    changed = {p for p in before.keys() | after.keys() if before.get(p) != after.get(p)
               and not any(p == a or a in p.parents for a in allowed)}
    assert not changed, f"changed: {sorted(map(str, changed))}"
    if row.check:
        row.check(tmp_path)


def test_the_gui_lab_names_an_image_over_the_pixel_limit(tmp_path):
    from visilab.app.localize_lab import LocalizeLab

    images(tmp_path / "map", range(6))
    images(tmp_path / "query", [1, 4], names=["a.png", "b.png"])
    (tmp_path / "query" / "poses.csv").write_text("image,x,y\na.png,1,0\nb.png,4,0\n")
    huge_png(tmp_path / "map" / "huge.png")
    lab = LocalizeLab()
    lab.load(tmp_path)
    lab._worker.join(60)
    assert lab.error is not None and str(tmp_path / "map" / "huge.png") in lab.error
    assert "over visilab's limit" in lab.error


def test_a_live_writers_temporary_is_not_taken_for_stale(tmp_path):
    from visilab.files import atomic_path, write_text

    target = tmp_path / "out.txt"
    with atomic_path(target) as live:
        Path(live).write_text("half")
        write_text(target, "other")  # a second writer of the same file meanwhile
        assert Path(live).exists()
    assert target.read_text() == "half"
    assert not list(tmp_path.glob(".*.tmp"))


def test_a_write_that_fails_names_the_file_and_leaves_the_old_one(tmp_path, monkeypatch):
    from visilab.files import write_bytes

    target = tmp_path / "out.bin"
    target.write_bytes(b"old")

    def full(*args):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(os, "replace", full)
    with pytest.raises(OSError, match=f"cannot write {target}: No space left on device"):
        write_bytes(target, b"new")
    assert target.read_bytes() == b"old" and not list(tmp_path.glob(".*.tmp"))


def test_the_reliability_page_has_its_table():
    page = (Path(__file__).resolve().parents[1] / "docs" / "reliability.md").read_text(encoding="utf-8")
    section = page.split("# Reliability\n", 1)[1].split("\n#", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| ")][2:]  # past the header and its rule
    assert len(rows) >= 9  # the nine items, at least a row each


def test_the_temporary_of_a_killed_writer_is_removed_at_the_next_write(tmp_path):
    import signal
    import subprocess
    import sys

    target = tmp_path / "model.npz"
    killed = subprocess.run([sys.executable, "-c", (
        "import os, signal, sys\n"
        "from visilab.files import atomic_path\n"
        "with atomic_path(sys.argv[1]) as tmp:\n"
        "    open(tmp, 'wb').write(b'half a model')\n"
        "    os.kill(os.getpid(), signal.SIGKILL)\n"), str(target)])
    assert killed.returncode == -signal.SIGKILL
    (leftover,) = tmp_path.glob(".model.npz.*.tmp")
    from visilab.files import write_bytes

    write_bytes(target, b"whole")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model.npz"] and target.read_bytes() == b"whole"
