"""The synthetic dataset's configuration: knobs, round trips, overrides."""
import json

import pytest

from visilab.localization.synthetic import SynthConfig, with_overrides


def test_config_round_trips_through_json():
    config = with_overrides(SynthConfig(seed=5, frames=30, size=(64, 48)),
                            {"library.aisles": "6", "query.lateral_offset": "0.3",
                             "query_lighting.colour": "1,0.8,0.6"})
    again = SynthConfig.from_dict(json.loads(json.dumps(config.to_dict())))
    assert again == config
    assert again.library.aisles == 6 and again.query.lateral_offset == 0.3
    assert again.query_lighting.colour == (1.0, 0.8, 0.6)


@pytest.mark.parametrize("overrides, message", [
    ({"library.shelves": "3"}, "unknown knob 'library.shelves'"),
    ({"nope.aisles": "3"}, "'nope' is not a section"),
    ({"library.aisles": "many"}, "wants a value like 4"),
    ({"library.aisles": "0"}, "aisles must be at least 2"),
    ({"query.lateral_offset": "nan"}, "wants a value like"),
    ({"library.aisle_signs": "maybe"}, "wants a value like True"),
])
def test_bad_overrides_say_what_was_wrong(overrides, message):
    with pytest.raises(ValueError, match=message):
        with_overrides(SynthConfig(), overrides)


def test_unknown_fields_in_stored_metadata_are_refused():
    data = SynthConfig().to_dict()
    data["library"]["wings"] = 2
    with pytest.raises(ValueError, match="unknown LibraryParams fields: wings"):
        SynthConfig.from_dict(data)
