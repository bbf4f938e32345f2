"""The benchmark's report has what the README and later checks read from it."""
import re

from visilab.renderer import bench
from visilab.renderer.passes import TECHNIQUES, VOLUME_TECHNIQUES


def test_frame_times_cover_every_technique(gl_context):
    results = bench.frame_times(gl_context, size=(64, 48), frames=2, warmup=1, precision=6)
    assert set(results["frame_ms"]) == set(TECHNIQUES)
    assert set(results["build_ms"]) == set(VOLUME_TECHNIQUES)
    assert all(ms > 0 for ms in results["frame_ms"].values())
    assert set(results["frame_ms_gpu_volumes"]) == set(VOLUME_TECHNIQUES)
    assert set(results["volume_build_ms"]) == {"cpu", "gpu"} and results["volume_build_ms"]["gpu"] > 0
    assert set(results["fill_pixels"]) == set(VOLUME_TECHNIQUES)
    assert set(results["frame_ms_shadowmap"]) == {f"{size}/pcf{pcf}" for size, pcf in bench.SHADOWMAP_SWEEP}
    assert results["fill_pixels"]["zfail"] >= results["fill_pixels"]["zpass"] > 0  # caps add fill
    assert set(results["frame_ms_scissor"]) == set(VOLUME_TECHNIQUES)
    assert all(0 < results["fill_pixels_scissor"][t] <= results["fill_pixels"][t] for t in VOLUME_TECHNIQUES)


def test_pairwise_connectivity_stops_at_its_limit_and_is_estimated():
    results = bench.connectivity_times(precisions=(4, 40, 60), pairwise_limit_s=0.0)
    assert list(results["connectivity_s"]) == ["32", "3200", "7200"]
    assert results["connectivity_pairwise_s"] == {"32": None, "3200": None, "7200": None}
    assert results["connectivity_pairwise_estimate_s"] == {}  # stopped before any edge: nothing to extrapolate


def test_table_reports_the_targets():
    results = {"size": [800, 600], "frames": 3, "renderer": "test",
               "frame_ms": {"none": 2.0, "zpass": 5.0, "zfail": 6.0, "auto": 7.0, "shadowmap": 3.0},
               "build_ms": {"zpass": 1.0, "zfail": 1.0, "auto": 1.0},
               "connectivity_s": {"1058": 0.001, "1002528": 2.5},
               "connectivity_pairwise_s": {"1058": 0.01, "1002528": None},
               "connectivity_pairwise_estimate_s": {}}
    results["ratios"] = {t: results["frame_ms"][t] / 2.0 for t in TECHNIQUES}
    results.update(frame_ms_gpu_volumes={"zpass": 4.0, "zfail": 5.0, "auto": 6.0},
                   ratios_gpu_volumes={"zpass": 2.0, "zfail": 2.5, "auto": 3.0},
                   volume_build_ms={"cpu": 1.5, "gpu": 0.5}, fill_pixels={"zpass": 480000, "zfail": 960000, "auto": 480000},
                   shadowmap={"size": 1024, "pcf": 3}, frame_ms_shadowmap={"256/pcf3": 2.5},
                   ratios_shadowmap={"256/pcf3": 1.25},
                   frame_ms_scissor={"zpass": 4.5, "zfail": 3.8, "auto": 6.5}, ratios_scissor={"zpass": 2.25, "zfail": 1.9,
                                                                                          "auto": 3.25},
                   fill_pixels_scissor={"zpass": 240000, "zfail": 480000, "auto": 240000})
    text = bench.table(results)
    frames = parse_table(text, ["technique", "frame ms", "x none", "volumes ms", "gpu vol. ms", "x none", "fill px", "x screen"])
    assert list(frames) == ["none", "zpass", "zfail", "auto", "shadowmap", "zpass sc.", "zfail sc.", "auto sc."]
    assert frames["zfail sc."] == ["3.80", "1.90", "", "", "", "480,000", "1.00"]
    assert "zfail <= 2x none (with or without the scissor): 1.90x ok" in text
    assert frames["zfail"] == ["6.00", "3.00", "1.00", "5.00", "2.50", "960,000", "2.00"]
    assert frames["auto"] == ["7.00", "3.50", "1.00", "6.00", "3.00", "480,000", "1.00"]
    assert frames["shadowmap"] == ["3.00", "1.50", "", "", "", "", ""]
    assert parse_table(text, ["shadow map", "frame ms", "x none"]) == {"256/pcf3": ["2.50", "1.25"]}
    assert parse_table(text, ["triangles", "hashing s", "pairwise s"]) == {"1058": ["0.001", "0.010"],
                                                                            "1002528": ["2.500", "skipped"]}
    assert "shadowmap <= 2x none: 1.50x ok" in text
    assert "CPU numpy 1.50 ms, GPU geometry shader 0.50 ms" in text
    assert "zfail <= 4x none: 3.00x ok" in text
    assert "auto <= zfail: 3.50x vs 3.00x MISSED" in text
    assert "1,002,528 triangles <= 2 s: 2.500 s MISSED" in text


def parse_table(text: str, header: list[str]) -> dict[str, list[str]]:
    """The rows under the line whose column names are ``header``, as {first cell: other
    cells}, up to the next blank line; each column ends where its header name ends."""
    lines = text.splitlines()
    names = [[m for m in re.finditer(r"\S+(?: \S+)*", line)] for line in lines]
    at = next(i for i, found in enumerate(names) if [m.group() for m in found] == header)
    ends = [m.end() for m in names[at]]
    rows = {}
    for line in lines[at + 1:]:
        if not line.strip():
            break
        assert not line[ends[-1]:].strip(), f"a cell past the last column: {line!r}"
        cells = [line[start:end].strip() for start, end in zip([0, *ends[:-1]], ends)]
        rows[cells[0]] = cells[1:]
    return rows
