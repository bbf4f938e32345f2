"""The bad input a hostile try found (issues 15 and 27), one case a row: the command, the exit status,
the line it must print, and that no file it was not asked to write has changed.

Devices are private copies made with ``mknod`` when the tests run as root, so that a
regression replaces a copy, never the machine's own ``/dev/full`` or ``/dev/null``.
"""
from __future__ import annotations

import hashlib
import io
import json
import os
import stat
import struct
import threading
import warnings
import zipfile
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


SHARED = {}  # the shared fixture's paths, for the setups that craft a model from it


@pytest.fixture(scope="module")
def shared(tmp_path_factory):
    """A map folder and a model trained on it, for the localisation rows."""
    root = tmp_path_factory.mktemp("shared")
    map_dir = images(root / "map", range(8))
    model = root / "model.npz"
    assert main(["train", str(map_dir), "--out", str(model), "--method", "fabmap", "--words", "40", "--no-progress"]) == 0
    SHARED.update(map=str(map_dir), model=str(model), root=root)
    return SHARED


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


# -- issue 27: crafted models, meshes, folders ---------------------------------------------

def _model_arrays() -> dict:
    with np.load(SHARED["model"]) as data:
        return {name: data[name] for name in data.files}


def _model_with(**changes):
    """A setup writing tmp/m.npz: the shared model with arrays replaced (``params`` as a dict of changes)."""
    def setup(tmp, mp):
        arrays = _model_arrays()
        if "params" in changes:
            arrays["params"] = np.array(json.dumps(json.loads(str(arrays["params"])) | changes["params"]))
        arrays |= {name: np.asarray(value) for name, value in changes.items() if name != "params"}
        np.savez_compressed(tmp / "m.npz", **arrays)
    return setup


def _place_named(name):
    def setup(tmp, mp):
        arrays = _model_arrays()
        names = [str(n) for n in arrays["place_names"]]
        names[0] = name
        _model_with(place_names=np.array(names), frame_names=np.array(names))(tmp, mp)
    return setup


def _npy(array=None, header=None, data=b"") -> bytes:
    """An .npy member: ``array``'s bytes, or a ``header`` dict with ``data`` after it."""
    buffer = io.BytesIO()
    if array is not None:
        np.lib.format.write_array(buffer, array, allow_pickle=True)  # a pickle, to see it is never read
    else:
        np.lib.format.write_array_header_1_0(buffer, header)
        buffer.write(data)
    return buffer.getvalue()


def _zipped_model(**members):
    """A setup writing tmp/m.npz: the shared model's members with some replaced or added (``name: bytes``)."""
    def setup(tmp, mp):
        with zipfile.ZipFile(SHARED["model"]) as source, zipfile.ZipFile(tmp / "m.npz", "w", zipfile.ZIP_DEFLATED) as out:
            for info in source.infolist():
                if info.filename[:-4] not in members:
                    out.writestr(info.filename, source.read(info))
            for name, data in members.items():
                out.writestr(f"{name}.npy", data)
    return setup


def _inflating_vocabulary(tmp, mp):
    from visilab import npz

    mp.setattr(npz, "MAX_ARCHIVE_BYTES", 4 << 20)  # a 16 MB member stands for one of gigabytes
    _zipped_model(vocabulary=_npy(np.zeros((1, 1 << 22), np.float32)))(tmp, mp)


def _model_as_png(tmp, mp):
    (tmp / "m.png").write_bytes(Path(SHARED["model"]).read_bytes())


def _lesson(tmp, mp):
    from visilab import assets

    (tmp / "L.json").write_bytes(assets.path("lessons/shadow-acne.json").read_bytes())


def _lesson_with(change):
    """A lesson file L.json: the shipped shadow-acne lesson with ``change(data)`` made to its JSON."""
    def setup(tmp, mp):
        from visilab import assets

        data = json.loads(assets.path("lessons/shadow-acne.json").read_text())
        change(data)
        (tmp / "L.json").write_text(json.dumps(data))
    return setup


def _deep_lesson(tmp, mp):
    (tmp / "L.json").write_text("[" * 100000 + "]" * 100000)


def _fifo_lesson(tmp, mp):
    os.mkfifo(tmp / "L.json")


def _lecture_without_its_lesson(tmp, mp):
    (tmp / "talk.json").write_text(json.dumps({"format": "visilab-lecture", "version": 1, "title": "t",
                                               "lessons": ["gone.json"]}))


def _passes_folder(tmp, mp):
    (tmp / "p").mkdir()
    (tmp / "p" / "passes.json").write_text("mine")


def _old_picture_and_full(tmp, mp):
    (tmp / "f.png").write_bytes(b"old picture")
    return _full(tmp, mp)


def _query(name, image):
    def setup(tmp, mp):
        (tmp / "q").mkdir()
        cv2.imwrite(str(tmp / "q" / name), image)
    return setup


def _blank_huge_query(tmp, mp):
    images(tmp / "q", [2])
    huge_png(tmp / "q" / "blank.png", 9000, 8000)  # 72 M pixels: over 2^26, under OpenCV's 2^30


def _fifo_mesh(tmp, mp):
    os.mkfifo(tmp / "mesh.obj")


def _scaled_mesh(source: str, scale: float):
    def setup(tmp, mp):
        lines = [" ".join(["v", *(repr(float(x) * scale) for x in line.split()[1:4])]) if line.startswith("v ") else line
                 for line in source.splitlines()]
        (tmp / "mesh.obj").write_text("\n".join(lines) + "\n")
    return setup


def _knot_text() -> str:
    from visilab.renderer.obj import shipped_mesh_path

    return shipped_mesh_path("knot").read_text()


def _all_triangles(count):
    def check(tmp):
        from visilab.renderer.obj import load_obj

        assert len(load_obj(tmp / "mesh.obj").triangles) == count
    return check


TETRAHEDRON = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"


def _stale_partial(tmp, mp):
    (tmp / ".d.partial-k1ll3d").mkdir()
    (tmp / ".d.partial-k1ll3d" / "000000.png").write_bytes(b"left by a SIGKILL")


def _dataset_complete_and_shared(tmp):
    assert not list(tmp.glob(".d.*")), "a killed run's partial folder is still there"
    assert stat.S_IMODE(os.stat(tmp / "d").st_mode) == 0o777 & ~UMASK
    assert (tmp / "d" / "metadata.json").is_file()


def _full_disk_in_the_cache(tmp, mp):
    mp.setenv("VISILAB_CACHE_DIR", str(tmp / "cache"))

    def full(*args, **kwargs):
        raise OSError(28, "No space left on device")  # as a write deep in zipfile raises it: no file name
    mp.setattr(np, "savez", full)
    images(tmp / "map", range(4))


def _corrupt_frame_cache(tmp, mp):
    mp.setenv("VISILAB_CACHE_DIR", str(tmp / "cache"))
    images(tmp / "map", range(6))
    assert main(["train", str(tmp / "map"), "--out", str(tmp / "first.npz"), *QUERY]) == 0
    (entry,) = (tmp / "cache").glob("frames-*/frames.npz")
    data = entry.read_bytes()
    at = data.index(b"{'descr'")
    entry.write_bytes(data[:at] + b"(" + data[at + 1:])  # an .npy header that no longer parses, size kept


def _frames_rebuilt(tmp):
    from visilab.localization import load_model

    assert load_model(tmp / "m.npz").method == "fabmap"


UMASK = os.umask(0)
os.umask(UMASK)
LONG = "d" * 240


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
    # -- issue 27 ------------------------------------------------------------------------
    # 1. an output that names an input (or a file written beside an output) is refused first
    Row("explain-json-is-query", ["explain", "{model}", "{tmp}/q/a.png", "--map-dir", "{map}", "--json", "{tmp}/q/a.png"],
        2, "--json {tmp}/q/a.png would replace the query", setup=_query("a.png", textured(2))),
    Row("explain-out-is-map-image", ["explain", "{model}", "{tmp}/q/a.png", "--map-dir", "{map}", "--out", "{map}/3.png"],
        2, "--out {map}/3.png would replace the map image", setup=_query("a.png", textured(2))),
    Row("tree-out-is-map-image", ["tree", "{model}", "--map-dir", "{map}", "--out", "{map}/0.png"], 2,
        "--out {map}/0.png would replace the map image"),
    Row("tree-out-is-model", ["tree", "{tmp}/m.png", "--map-dir", "{map}", "--out", "{tmp}/m.png"], 2,
        "would replace the model", setup=_model_as_png),
    Row("gui-screenshot-json-is-lesson", ["gui", "--lesson", "{tmp}/L.json", "--screenshot", "{tmp}/L.png"], 2,
        "--screenshot's JSON {tmp}/L.json would replace the lesson", setup=_lesson),
    Row("gui-describe-is-lesson", ["gui", "--lesson", "{tmp}/L.json", "--describe", "{tmp}/L.json"], 2,
        "--describe {tmp}/L.json would replace the lesson", setup=_lesson),
    # 5. lessons and lectures are checked as the command line checks
    Row("lesson-precision-unbounded", ["gui", "--lesson", "{tmp}/L.json"], 2,
        "L.json: render.precision must be a whole number in 3..1024, got 100000",
        setup=_lesson_with(lambda d: d["render"].update(precision=100000))),
    Row("lesson-time-of-400-digits", ["gui", "--lesson", "{tmp}/L.json"], 2, "L.json: render.time must be a finite number",
        setup=_lesson_with(lambda d: d["render"].update(time=10 ** 400))),
    Row("lesson-eye-at-1e308", ["gui", "--lesson", "{tmp}/L.json"], 2, "L.json: render.camera must be in [-100, 100]",
        setup=_lesson_with(lambda d: d["render"].update(camera={"eye": [1e308, 1, 1], "target": [0, 0, 0]}))),
    Row("lesson-theta-gist-unbounded", ["gui", "--lesson", "{tmp}/L.json"], 2,
        "L.json: localize.theta_gist must be in [0, 1000]",
        setup=_lesson_with(lambda d: d["localize"].update(theta_gist=1e300))),
    Row("lesson-nested-deeply", ["gui", "--lesson", "{tmp}/L.json"], 2, "L.json: not a JSON lesson file",
        setup=_deep_lesson),
    Row("lesson-is-dev-zero", ["gui", "--lesson", "/dev/zero"], 2, "/dev/zero: cannot read: not a regular file"),
    Row("lesson-is-a-fifo", ["gui", "--lesson", "{tmp}/L.json"], 2, "L.json: cannot read: not a regular file",
        setup=_fifo_lesson),
    Row("lecture-lesson-missing", ["gui", "--lecture", "{tmp}/talk.json"], 2,
        "talk.json: lesson 1: {tmp}/gone.json: cannot read: no such file", setup=_lecture_without_its_lesson),
    Row("lecture-step-past-the-end", ["gui", "--lecture", "hard-shadows", "--step", "11"], 2,
        "--step 11: the lecture has steps 1 to 10"),
    Row("render-dump-in-passes", [*RENDER, "--passes", "{tmp}/p", "--out", "{tmp}/o.png", "--dump", "{tmp}/p/passes.json"],
        2, "--dump {tmp}/p/passes.json is inside --passes", setup=_passes_folder),
    # 2. a command's outputs are written together, or none are
    Row("render-dump-fails-keeps-out", [*RENDER, "--out", "{tmp}/f.png", "--dump", "{full}"], 2,
        "cannot write {full}: No space left on device", setup=_old_picture_and_full),
    # 3. a place name is a file name in the map folder, never a path
    Row("place-name-absolute", ["tree", "{tmp}/m.npz", "--map-dir", "{map}", "--out", "{tmp}/t.png"], 2,
        "place name '/etc/hostname' is not a file name in the map folder", setup=_place_named("/etc/hostname")),
    Row("place-name-upwards", ["explain", "{tmp}/m.npz", "{map}/1.png", "--map-dir", "{map}", "--out", "{tmp}/e.png"], 2,
        "place name '../../x.png' is not a file name", setup=_place_named("../../x.png")),
    # 4. model and cache files: sizes from the headers, values checked
    Row("model-member-inflates", ["localize", "{tmp}/m.npz", "{map}", "--out", "{tmp}/r.csv", "--no-progress"], 2,
        "over the limit of 4,194,304", setup=_inflating_vocabulary),
    Row("model-unknown-member-ignored", ["localize", "{tmp}/m.npz", "{map}", "--out", "{tmp}/r.csv", "--no-progress"], 0,
        "", setup=_zipped_model(extra=_npy(np.array([{}], dtype=object))), changes=("r.csv",)),
    Row("model-huge-shape", ["localize", "{tmp}/m.npz", "{map}", "--out", "{tmp}/r.csv", "--no-progress"], 2,
        "places claims shape (1099511627776, 5)", setup=_zipped_model(places=_npy(header={
            "descr": "|u1", "fortran_order": False, "shape": (1 << 40, 5)}, data=b"\0" * 40))),
    Row("model-version-array", ["localize", "{tmp}/m.npz", "{map}", "--out", "{tmp}/r.csv", "--no-progress"], 2,
        "version [1, 1] is not a whole number", setup=_model_with(version=[1, 1])),
    Row("model-version-fraction", ["localize", "{tmp}/m.npz", "{map}", "--out", "{tmp}/r.csv", "--no-progress"], 2,
        "version 1.9 is not a whole number", setup=_model_with(version=1.9)),
    Row("model-negative-frames", ["localize", "{tmp}/m.npz", "{map}", "--out", "{tmp}/r.csv", "--no-progress"], 2,
        "place frame indices must be whole numbers >= 0", setup=_model_with(place_frames=np.arange(8) - 3)),
    Row("model-fraction-seed", ["localize", "{tmp}/m.npz", "{map}", "--out", "{tmp}/r.csv", "--no-progress"], 2,
        "parameter seed = 0.5 is not a whole number", setup=_model_with(params={"seed": 0.5})),
    Row("model-max-features-huge", ["localize", "{tmp}/m.npz", "{map}", "--out", "{tmp}/r.csv", "--no-progress"], 2,
        "max_features must be in 1..100000", setup=_model_with(params={"max_features": 2**40})),
    Row("model-method-mismatch", ["localize", "{tmp}/m.npz", "{map}", "--out", "{tmp}/r.csv", "--no-progress"], 2,
        "a FAB-MAP* model with theta_GIST None", setup=_model_with(params={"method": "fabmap-star"})),
    Row("cache-frames-header-corrupt", ["train", "{tmp}/map", "--out", "{tmp}/m.npz", *QUERY], 0,
        "frames.npz: not a readable visilab frame cache", setup=_corrupt_frame_cache, changes=("cache", "m.npz"),
        check=_frames_rebuilt),
    # 7. what is read and made is bounded before it is read or made
    Row("query-72-megapixels", ["localize", "{model}", "{tmp}/q", "--out", "{tmp}/r.csv", "--no-progress"], 2,
        "blank.png: not a readable image (72,000,000 pixels, over visilab's limit", setup=_blank_huge_query),
    Row("mesh-dev-zero", [*RENDER, "--mesh", "/dev/zero", "--out", "{tmp}/o.png"], 2,
        "/dev/zero: not a regular file (a device or a pipe)"),
    Row("mesh-fifo", [*RENDER, "--mesh", "{tmp}/mesh.obj", "--out", "{tmp}/o.png"], 2,
        "mesh.obj: not a regular file (a device or a pipe)", setup=_fifo_mesh),
    Row("tree-edges-huge", ["tree", "{model}", "--map-dir", "{map}", "--edges", "100000", "--out", "{tmp}/t.png"], 2,
        "--edges: must be in 1..200"),
    Row("synth-aisles-huge", ["dataset", "synth", "--out", "{tmp}/d", "--frames", "2", "--size", "32x24",
                              "--set", "library.aisles=1000000000"], 2, "aisles must be at most 12"),
    Row("camera-1e308", [*RENDER, "--camera", "1e308,1,1", "--out", "{tmp}/o.png"], 2,
        "--camera: coordinates must be within +-10000 m"),
    Row("gui-font-scale-huge", ["gui", "--font-scale", "1e308"], 2, "--font-scale: must be in 0.5..4"),
    Row("train-max-features-huge", ["train", "{map}", "--out", "{tmp}/m.npz", "--max-features", "2147483648"], 2,
        "--max-features: must be in 1..100000"),
    # 8. answers that were silently wrong
    Row("tiny-knot-keeps-its-triangles", [*RENDER, "--mesh", "{tmp}/mesh.obj", "--out", "{tmp}/o.png"], 0, "",
        setup=_scaled_mesh(_knot_text(), 1e-5), changes=("o.png",), check=_all_triangles(1920)),
    Row("tiny-tetrahedron", [*RENDER, "--mesh", "{tmp}/mesh.obj", "--out", "{tmp}/o.png"], 0, "",
        setup=_scaled_mesh(TETRAHEDRON, 1e-7), changes=("o.png",), check=_all_triangles(4)),
    Row("explain-blank-query", ["explain", "{model}", "{tmp}/q/blank.png", "--map-dir", "{map}", "--json", "{tmp}/e.json"],
        2, "blank.png: no local features, so a new place (p_new = 1)",
        setup=_query("blank.png", np.full((120, 160, 3), 128, np.uint8))),
    # 9. leftovers
    Row("synth-removes-stale-partial", ["dataset", "synth", "--out", "{tmp}/d", "--frames", "2", "--size", "32x24"], 0,
        "wrote {tmp}/d (2 x 2 frames", setup=_stale_partial, changes=("d", ".d.partial-k1ll3d"), check=_dataset_complete_and_shared),
    Row("synth-240-character-name", ["dataset", "synth", "--out", f"{{tmp}}/{LONG}", "--frames", "2", "--size", "32x24"],
        0, f"wrote {{tmp}}/{LONG} (2 x 2 frames", changes=(LONG,)),
    Row("render-250-character-name", [*RENDER, "--out", "{tmp}/" + "o" * 246 + ".png"], 0, "",
        changes=("o" * 246 + ".png",)),
    Row("full-disk-names-the-cache-entry", ["train", "{tmp}/map", "--out", "{tmp}/m.npz", *QUERY], 2,
        "cannot write the cache entry {tmp}/cache/frames-", setup=_full_disk_in_the_cache, changes=("cache",)),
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


@pytest.fixture(scope="module")
def folder_lab(tmp_path_factory):
    """The localisation lab, trained on a small dataset folder."""
    from visilab.app.localize_lab import LocalizeLab

    folder = tmp_path_factory.mktemp("lab") / "d"
    images(folder / "map", range(6))
    (folder / "map" / "poses.csv").write_text("image,x,y\n" + "".join(f"{i}.png,{i},0\n" for i in range(6)))
    images(folder / "query", [1, 4], names=["a.png", "b.png"])
    (folder / "query" / "poses.csv").write_text("image,x,y\na.png,1,0\nb.png,4,0\n")
    lab = LocalizeLab()
    lab.load(folder)
    lab.wait(600)
    assert lab.ready, lab.error
    return lab


def test_a_lesson_theta_gist_that_no_retrain_meets_is_tried_once(folder_lab):
    from visilab.app.settings import defaults

    lab, trained = folder_lab, folder_lab.theta_gist
    lab.pending_view = defaults("localize").replace(dataset=str(lab.source), theta_gist=1e6)  # above every distance
    lab.advance(0.0)  # applies the view: FAB-MAP* retrains, keeps one frame, fails
    lab.wait(600)
    assert "keeps only 1 frame" in lab.error
    lab.advance(0.0)
    assert not lab.busy and lab.pending_view is None and lab.theta_gist == trained


def test_the_lab_is_ready_only_once_everything_it_shows_is_in(folder_lab, monkeypatch):
    from visilab.app import localize_lab

    fresh, ready_while_setting = localize_lab.LocalizeLab(), []

    def distances(gist):
        ready_while_setting.append(fresh.ready)  # what the GUI's thread would see at this moment
        return np.linalg.norm(np.diff(gist, axis=0), axis=1)
    monkeypatch.setattr(localize_lab, "consecutive_distances", distances)
    fresh._set_study(folder_lab.study)
    assert ready_while_setting == [False] and fresh.ready and fresh.gist_distances is not None
