"""The built-in default: library rendered and both models trained once into the cache,
loaded afterwards, rebuilt after an interrupted build; train/evaluate use it without data."""
import functools

import pytest

from visilab.app.cli import main
from visilab.localization import FabMapLocalizer
from visilab.localization import pipeline as pipeline_module
from visilab.localization import study as study_module
from visilab.localization.synthetic import SynthConfig
from visilab.localization.synthetic import cache as cache_module

TINY = SynthConfig(seed=5, frames=30, size=(160, 120))


@pytest.fixture
def tiny_default(tmp_path, monkeypatch, gl_context):
    monkeypatch.setenv("VISILAB_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(cache_module, "DEFAULT_CONFIG", TINY)
    monkeypatch.setattr(study_module, "DEFAULT_TRAINING", dict(study_module.DEFAULT_TRAINING, n_words=200))
    return tmp_path / "cache"


def test_default_study_is_built_once_then_loaded(tiny_default, monkeypatch):
    seen = []
    study, folder = study_module.ensure_default_study(lambda stage, done, total: seen.append((stage, done, total)))
    stages = [stage for stage, _, _ in seen]
    assert "rendering the built-in library" in stages and "map features and GIST" not in stages
    # Training moves its bar too: both methods' stages (vocabulary, presence, tree, calibration).
    training = [(done, total) for stage, done, total in seen
                if stage == "training FAB-MAP and FAB-MAP*: vocabulary, Chow-Liu tree, places"]
    assert [done for done, _ in training] == list(range(9)) and {total for _, total in training} == {8}
    # Both methods localise side by side on one bar that only goes forward, to every query of both.
    localising = [(done, total) for stage, done, total in seen if stage == "FAB-MAP and FAB-MAP*: localising the queries"]
    assert [done for done, _ in localising] == sorted(done for done, _ in localising)
    assert localising[-1] == (60, 60)
    assert (folder / "fabmap.npz").exists() and (folder / "fabmap-star.npz").exists()
    monkeypatch.setattr(study_module, "build_study", lambda *a, **k: pytest.fail("rebuilt a complete cache"))
    again, _ = study_module.ensure_default_study()
    assert again.queries.names == study.queries.names
    assert (again.methods["fabmap"].posteriors == study.methods["fabmap"].posteriors).all()


def test_the_first_start_describes_the_frames_as_they_are_rendered(tiny_default):
    # Nothing is read back from the files just written, and nothing changes for it: the
    # frames and the answers are those of the library's PNG files.
    dataset, frames = study_module.render_default_library()
    assert study_module.render_default_library()[1] is None  # there already: nothing rendered
    from_files = study_module.build_study(dataset)
    for streamed, read in zip(frames, from_files.frames, strict=True):
        assert streamed.names == read.names
        assert all((a == b).all() for a, b in zip(streamed.descriptors, read.descriptors, strict=True))
    assert (frames[0].gist == from_files.map_gist).all()
    streamed = study_module.build_study(dataset, frames=frames)
    for method, results in streamed.methods.items():
        assert (results.posteriors == from_files.methods[method].posteriors).all()
        assert (results.here == from_files.methods[method].here).all()


def test_an_interrupted_build_is_never_loaded_and_is_rebuilt(tiny_default, monkeypatch):
    real_build = study_module.build_study

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(study_module, "build_study", interrupted)
    with pytest.raises(KeyboardInterrupt):
        study_module.ensure_default_study()
    assert not (tiny_default / study_module.DEFAULT_STUDY).exists()
    monkeypatch.setattr(study_module, "build_study", real_build)
    study, folder = study_module.ensure_default_study()
    assert (folder / study_module.RESULTS_FILE).exists() and len(study.queries) == 30


def test_a_changed_library_default_rebuilds_the_study(tiny_default, monkeypatch):
    study_module.ensure_default_study()
    # As if a release changed the keypoint budget, which the study's training does not
    # name: the localizers it makes now default to another one.
    monkeypatch.setattr(study_module, "FabMapLocalizer", functools.partial(FabMapLocalizer, max_features=123))
    study, _ = study_module.ensure_default_study()
    assert all(r.localizer.extractor.max_features == 123 for r in study.methods.values())


def test_a_changed_automatic_vocabulary_size_rebuilds_the_study(tiny_default, monkeypatch):
    # The parameters name the automatic size only as None; its rule is in the key too.
    monkeypatch.setattr(study_module, "DEFAULT_TRAINING", dict(study_module.DEFAULT_TRAINING, n_words=None))
    for words in (100, 120):
        monkeypatch.setattr(pipeline_module, "DEFAULT_WORDS", words)
        study, _ = study_module.ensure_default_study()
        assert {r.localizer.vocabulary_.n_words for r in study.methods.values()} == {words}


def test_train_and_evaluate_without_data_use_the_default(tiny_default, capsys, tmp_path):
    assert main(["train", "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "fabmap.npz: fabmap, 30 places" in out and "fabmap-star.npz: fabmap-star" in out
    assert main(["evaluate", "--no-progress", "--json", str(tmp_path / "m.json")]) == 0
    out = capsys.readouterr().out
    assert "FAB-MAP recall / precision" in out and "FAB-MAP* recall / precision" in out
    assert len([line for line in out.splitlines() if line.strip().startswith("0.")]) == 9


def test_train_without_data_refuses_an_out_file(capsys):
    assert main(["train", "--out", "x.npz"]) == 2
    assert "--out needs MAP_DIR" in capsys.readouterr().err


def test_a_corrupt_study_file_is_refused_with_its_name(tiny_default):
    _, folder = study_module.ensure_default_study()
    (folder / study_module.RESULTS_FILE).write_bytes(b"not an archive")
    dataset = cache_module.default_dataset_path()
    with pytest.raises(ValueError, match="results.npz: not a readable visilab study"):
        study_module.load_study(folder, dataset)
