"""``visilab dataset synth`` on the command line."""
import pytest

from visilab.app.cli import main


def run(capsys, *argv):
    try:
        code = main(list(argv))
    except SystemExit as exc:  # argparse's usage errors exit from inside parse_args
        code = exc.code
    captured = capsys.readouterr()
    return code, captured.err


def test_synth_writes_a_dataset(tmp_path, capsys, ctx):
    code, err = run(capsys, "dataset", "synth", "--out", str(tmp_path / "lib"), "--frames", "3",
                    "--size", "40x30", "--seed", "2", "--set", "library.aisles=2")
    assert code == 0, err
    assert sorted(p.name for p in (tmp_path / "lib" / "map").glob("*.png")) == ["000000.png", "000001.png",
                                                                                 "000002.png"]
    assert "wrote" in err and "6/6" in err  # the progress bar reached the end


@pytest.mark.parametrize("argv, message", [
    (["--frames", "1"], "at least 2 frames"),
    (["--frames", "x"], "expected a whole number"),
    (["--size", "320"], "size must look like 800x600"),
    (["--seed", "-1"], "seed must be in"),
    (["--set", "library.aisles"], "expected KNOB=VALUE"),
    (["--set", "library.wings=2"], "unknown knob 'library.wings'"),
    (["--set", "query.lateral_offset=2"], "lateral offset must be within 0.5 m"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, message):
    code, err = run(capsys, "dataset", "synth", "--out", str(tmp_path / "lib"), *argv)
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "lib").exists()


def test_existing_folder_and_missing_parent_are_one_line_errors(tmp_path, capsys):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "x").write_text("x")
    code, err = run(capsys, "dataset", "synth", "--out", str(tmp_path / "lib"))
    assert code == 2 and err.startswith("visilab dataset: error:") and "not empty" in err
    code, err = run(capsys, "dataset", "synth", "--out", str(tmp_path / "no" / "lib"))
    assert code == 2 and "does not exist" in err and len(err.strip().splitlines()) == 1


def test_out_is_required(capsys):
    code, err = run(capsys, "dataset", "synth")
    assert code == 2 and "--out" in err


def test_default_renders_the_built_in_dataset_once_and_prints_its_folder(tmp_path, capsys, monkeypatch, ctx):
    from visilab.localization.synthetic import SynthConfig, cache

    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "cache"))
    monkeypatch.setattr(cache, "DEFAULT_CONFIG", SynthConfig(frames=2, size=(32, 24)))
    code = main(["dataset", "default"])
    out, err = capsys.readouterr()
    assert code == 0 and out.strip() == str(tmp_path / "cache" / "synthetic-library")
    assert "rendering the built-in library" in err
    code = main(["dataset", "default"])
    out, err = capsys.readouterr()
    assert code == 0 and out.strip() == str(tmp_path / "cache" / "synthetic-library")
    assert err == ""  # found complete: nothing rendered, no bar


def test_dataset_without_an_action_says_which_exist(capsys):
    code, err = run(capsys, "dataset")
    assert code == 2 and "choose an action: synth or default" in err and len(err.strip().splitlines()) == 1
