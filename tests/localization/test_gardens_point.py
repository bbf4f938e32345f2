"""Gardens Point Walking, day_left as the map -> day_right as queries, +-3 frames (skips without the data).

The openFABMAP peer localises 50.5% of these queries correctly (top-1); with the default
keypoint budget both methods stay far above it. The budget matters: at 1500 keypoints the
word-rich places took the wrong answers and top-1 fell to 0.585-0.715 over four seeds.
"""
from __future__ import annotations

import pytest

from visilab.localization import FabMapLocalizer, extract_frames
from visilab.localization.bench import _gardens_point_folders
from visilab.localization.evaluation import correctness


@pytest.fixture(scope="module")
def gardens_point(shared_data, tmp_path_factory):
    map_t, query_t = _gardens_point_folders(shared_data / "gardens_point", tmp_path_factory.mktemp("gp"))
    extractor = FabMapLocalizer().extractor
    return map_t, query_t, extract_frames(map_t.paths, extractor, True), extract_frames(query_t.paths, extractor, False)


@pytest.mark.parametrize("method", ["fabmap", "fabmap-star"])
def test_top1_far_above_the_openfabmap_peer(gardens_point, method):
    map_t, query_t, map_frames, query_frames = gardens_point
    localizer = FabMapLocalizer(method=method, n_words=2600).fit(map_t, frames=map_frames)
    results, _ = localizer.localize_batch(None, frames=query_frames)
    correct, in_map = correctness(localizer, query_t, results)
    assert len(results) == 200 and in_map.all()
    assert correct.mean() >= 0.7
