"""A match explained: the per-word contributions against the model's own likelihoods."""
from __future__ import annotations

import json

import numpy as np
import pytest
from helpers import write_traversal

from visilab.app.cli import main
from visilab.files import read_png
from visilab.localization import FabMapLocalizer, load_model, load_traversal, read_image
from visilab.localization.explain import explain_observation, image_words

MAP_SEEDS = list(range(8))


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    root = tmp_path_factory.mktemp("dataset")
    write_traversal(root / "map", MAP_SEEDS)
    write_traversal(root / "query", [2, 5, 100], names=["q2.png", "q5.png", "q100.png"])
    return root


@pytest.fixture(scope="module", params=["mean-field", "sampling"])
def localizer(dataset, request):
    return FabMapLocalizer(method="fabmap", n_words=40, new_place=request.param).fit(load_traversal(dataset / "map"))


def observation(localizer, path):
    points, words = image_words(localizer, read_image(path))
    z = np.zeros(localizer.vocabulary_.n_words, bool)
    z[words] = True
    return points, words, z


@pytest.mark.parametrize("query", ["q2.png", "q5.png", "q100.png"])
def test_contributions_add_up_to_the_models_own_log_likelihood_difference(localizer, dataset, query):
    _, _, z = observation(localizer, dataset / "query" / query)
    fabmap = localizer.fabmap_
    references = ["runner-up"] + (["new-place"] if localizer.new_place == "mean-field" else [])
    for reference in references:
        explanation = explain_observation(localizer, z, reference)
        scores = fabmap.log_likelihoods(z, "fast")  # FAB-MAP's own code path, float64
        reference_score = (fabmap.new_place_log_likelihood(z) if reference == "new-place"
                           else scores[explanation.reference_place])
        expected = scores[explanation.best_place] - reference_score
        total = sum(w.contribution for w in explanation.words)
        assert explanation.log_likelihood_ratio == pytest.approx(expected, abs=1e-9)
        assert total == pytest.approx(expected, abs=1e-9)
        assert explanation.best_place == int(np.argmax(fabmap.posterior(z)[:-1]))
        if reference == "runner-up":
            ranked = np.argsort(-fabmap.posterior(z)[:-1])
            assert explanation.reference_place == ranked[1] and expected >= 0


def test_every_word_once_sorted_by_size_with_its_parent_and_presence(localizer, dataset):
    _, words, z = observation(localizer, dataset / "query" / "q2.png")
    explanation = explain_observation(localizer, z)
    assert sorted(w.word for w in explanation.words) == list(range(localizer.vocabulary_.n_words))
    sizes = [abs(w.contribution) for w in explanation.words]
    assert sizes == sorted(sizes, reverse=True)
    for w in explanation.words:
        assert w.parent == localizer.tree_.parents_[w.word]
        assert w.in_query == (w.word in set(words.tolist()))
        assert w.in_place == localizer.places_[explanation.best_place, w.word]


def test_the_keypoints_words_are_the_presence_localize_uses(localizer, dataset):
    path = dataset / "query" / "q5.png"
    _, _, z = observation(localizer, path)
    assert explain_observation(localizer, z, "runner-up").best_place == localizer.localize(path).best_place
    np.testing.assert_allclose(localizer.localize_observation(z).posterior, localizer.localize(path).posterior)


def test_a_sampled_new_place_is_refused_as_reference(dataset):
    loc = FabMapLocalizer(method="fabmap", n_words=40, new_place="sampling").fit(load_traversal(dataset / "map"))
    _, _, z = observation(loc, dataset / "query" / "q2.png")
    with pytest.raises(ValueError, match="does not factorise"):
        explain_observation(loc, z, "new-place")
    assert explain_observation(loc, z).reference == "runner-up place"


def test_explain_command_writes_the_picture_and_the_json(dataset, tmp_path, capsys):
    model = tmp_path / "model.npz"
    assert main(["train", str(dataset / "map"), "--out", str(model), "--method", "fabmap", "--words", "40",
                 "--no-progress"]) == 0
    out, js = tmp_path / "explain.png", tmp_path / "explain.json"
    assert main(["explain", str(model), str(dataset / "query" / "q2.png"), "--out", str(out), "--json", str(js)]) == 0
    payload = json.loads(js.read_text())
    assert {"best_place", "reference", "log_likelihood_ratio", "words"} <= set(payload)
    assert len(payload["words"]) == 40 and payload["reference"] == "mean-field new place"
    assert sum(w["contribution"] for w in payload["words"]) == pytest.approx(payload["log_likelihood_ratio"], abs=1e-9)
    loc = load_model(model)
    assert loc.place_names_[payload["best_place"]] == "2.png"  # the query is the scene of map image 2
    image = read_png(out)
    assert image.ndim == 3 and image.shape[1] > image.shape[0] and image.std() > 10
    assert "best place 2.png" in capsys.readouterr().out


def test_explain_without_the_map_images_says_where_it_looked(dataset, tmp_path, capsys):
    model = tmp_path / "model.npz"
    assert main(["train", str(dataset / "map"), "--out", str(model), "--method", "fabmap", "--words", "40",
                 "--no-progress"]) == 0
    capsys.readouterr()
    assert main(["explain", str(model), str(dataset / "query" / "q2.png"), "--out", str(tmp_path / "e.png"),
                 "--map-dir", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("visilab explain: error: ") and "the chosen place's map image is not there" in err
    assert "\n" not in err
