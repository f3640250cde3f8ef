"""Property-based fuzzing (hypothesis): readers never raise anything but SingingBotError; map's motor guarantee.

- Any text as a track CSV or as a YAML config -> a valid object or a :class:`SingingBotError`, never another exception.
- Any finite blendshape track -> motor commands in [0, 1] that never move faster than the robot config's slew limit
  (from the rest pose into the first frame, and between frames), with and without smoothing and latency shifts.
"""

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from singingbot.errors import SingingBotError
from singingbot.mapping.bs2action import load_mapping, retarget
from singingbot.mapping.config import load_mapping_config
from singingbot.motor_layout import load_motor_layout
from singingbot.tracks import BlendshapeTrack, MotorTrack, read_blendshape_csv, read_motor_csv
from singingbot.tracks.csv_io import BLENDSHAPE_COLUMNS, motor_columns
from singingbot.yaml_io import load_yaml

# derandomize: CI explores the same examples every run (a red CI names a reproducible input)
FUZZ = settings(max_examples=100, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
CELLS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.floats(0, 1).map(lambda x: f"{x:.6f}"),
    st.sampled_from(["", " ", "nan", "inf", "-0", "1e309", "0x10", "1,5", '"0.5"', "abc", "\t"]),
    st.text(max_size=6),
)


def _csv_like(columns: tuple[str, ...]) -> st.SearchStrategy[str]:
    """Near-valid CSV text: the right header (sometimes damaged) and rows of mostly numeric cells."""
    header = st.one_of(
        st.just(columns),
        st.lists(st.sampled_from(columns), min_size=1, max_size=len(columns) + 3).map(tuple),
        st.permutations(columns).map(tuple),
    )

    def rows(cols: tuple[str, ...]) -> st.SearchStrategy[str]:
        row = st.lists(CELLS, min_size=max(0, len(cols) - 2), max_size=len(cols) + 2).map(",".join)
        return st.lists(row, max_size=5).map(lambda rs: "\n".join([",".join(cols), *rs]) + "\n")

    return header.flatmap(rows)


def _read_text_as(reader, text: str, suffix: str):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"fuzz{suffix}"
        path.write_text(text, encoding="utf-8")
        try:
            return reader(path)
        except SingingBotError as exc:
            assert "\n" not in str(exc).strip(), "error messages are one line"
            return exc


def _write_bytes_as(reader, data: bytes, suffix: str):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"fuzz{suffix}"
        path.write_bytes(data)
        try:
            return reader(path)
        except SingingBotError as exc:
            return exc


TEXT = st.text(alphabet=st.characters(exclude_categories=("Cs",)), max_size=400)


@FUZZ
@given(st.one_of(TEXT, _csv_like(BLENDSHAPE_COLUMNS)))
def test_blendshape_csv_reader_any_text(text):
    got = _read_text_as(read_blendshape_csv, text, ".csv")
    assert isinstance(got, BlendshapeTrack | SingingBotError)
    if isinstance(got, BlendshapeTrack):
        assert np.all((got.weights >= 0) & (got.weights <= 1)) and np.all(np.isfinite(got.head_pose))


@FUZZ
@given(st.one_of(TEXT, _csv_like(motor_columns())))
def test_motor_csv_reader_any_text(text):
    got = _read_text_as(read_motor_csv, text, ".csv")
    assert isinstance(got, MotorTrack | SingingBotError)
    if isinstance(got, MotorTrack):
        assert np.all((got.values >= 0) & (got.values <= 1))


@FUZZ
@given(st.binary(max_size=300))
def test_csv_readers_any_bytes(data):
    for reader in (read_blendshape_csv, read_motor_csv):
        assert isinstance(_write_bytes_as(reader, data, ".csv"), BlendshapeTrack | MotorTrack | SingingBotError)


YAML_SCALARS = st.one_of(st.none(), st.booleans(), st.integers(), st.floats(allow_nan=True), st.text(max_size=8))
YAML_DOCS = st.recursive(
    YAML_SCALARS,
    lambda kids: st.one_of(st.lists(kids, max_size=4), st.dictionaries(st.text(max_size=10), kids, max_size=4)),
    max_leaves=12,
)


def _mapping_like() -> st.SearchStrategy[str]:
    """The shipped mapping config with one line replaced, dropped or duplicated."""
    lines = load_mapping_config().path.read_text().splitlines()
    index = st.integers(0, len(lines) - 1)
    replace = st.tuples(index, TEXT.filter(lambda t: "\n" not in t)).map(
        lambda p: "\n".join(lines[: p[0]] + [p[1]] + lines[p[0] + 1 :])
    )
    drop = index.map(lambda i: "\n".join(lines[:i] + lines[i + 1 :]))
    dup = index.map(lambda i: "\n".join(lines[: i + 1] + lines[i:]))
    return st.one_of(replace, drop, dup)


def _yaml_text(doc) -> str:
    import yaml

    return yaml.safe_dump(doc)


@FUZZ
@given(st.one_of(TEXT, YAML_DOCS.map(_yaml_text)))
def test_yaml_reader_any_text(text):
    got = _read_text_as(load_yaml, text, ".yaml")
    assert not isinstance(got, Exception) or isinstance(got, SingingBotError)


@FUZZ
@given(st.one_of(TEXT, YAML_DOCS.map(_yaml_text), _mapping_like()))
def test_mapping_config_reader_any_text(text):
    def read(path):
        # the shipped config names its robot relative to singingbot/data/configs/: keep that working from the temp folder
        robot = load_motor_layout().path
        path.write_text(path.read_text().replace("robot: hobbs.yaml", f"robot: {robot}"))
        return load_mapping_config(path)

    got = _read_text_as(read, text, ".yaml")
    assert not isinstance(got, Exception) or isinstance(got, SingingBotError)


@FUZZ
@given(st.one_of(TEXT, YAML_DOCS.map(_yaml_text)))
def test_robot_config_reader_any_text(text):
    got = _read_text_as(load_motor_layout, text, ".yaml")
    assert not isinstance(got, Exception) or isinstance(got, SingingBotError)


MAPPER = load_mapping()
ROBOT = MAPPER.config.robot


@st.composite
def finite_tracks(draw):
    n = draw(st.integers(1, 90))
    fps = draw(st.sampled_from([1.0, 10.0, 24.0, 30.0, 60.0, 240.0]) | st.floats(1.0, 240.0))
    unit = st.floats(0.0, 1.0, allow_nan=False)
    weights = draw(
        st.one_of(
            arrays(np.float64, (n, 52), elements=unit),
            arrays(np.float64, (n, 52), elements=st.sampled_from([0.0, 1.0])),
        )
    )
    pose = draw(arrays(np.float64, (n, 3), elements=st.floats(-3.14, 3.14, allow_nan=False)))
    return BlendshapeTrack(weights, pose, fps)


@settings(max_examples=100, deadline=None, derandomize=True)
@given(finite_tracks(), st.booleans(), st.booleans())
def test_map_keeps_motors_in_range_and_within_the_slew_limit(track, smooth, compensate):
    motors = retarget(track, config=MAPPER, smooth=smooth, compensate_latency=compensate)
    values = motors.values
    assert values.shape == (track.n_frames, 32)
    assert np.all(np.isfinite(values)) and values.min() >= 0.0 and values.max() <= 1.0
    step = ROBOT.max_slew_per_s / motors.fps
    moves = np.abs(np.diff(np.vstack([MAPPER.config.rest, values]), axis=0))
    assert np.all(moves <= step + 1e-9), float((moves - step).max())


def test_the_readers_reject_what_the_fuzzers_feed():
    """The strategies reach the error paths (a fuzz test whose inputs are all valid would test nothing)."""
    got = _read_text_as(read_blendshape_csv, "time,jawOpen\n0,0.5\n", ".csv")
    assert isinstance(got, SingingBotError)
    with pytest.raises(SingingBotError):
        read_motor_csv(Path("/nonexistent/fuzz.csv"))


def test_a_key_holding_line_breaks_is_reported_on_one_line(tmp_path):
    # found by test_mapping_config_reader_any_text: a YAML key made of two newlines
    from singingbot.mapping import load_mapping

    path = tmp_path / "fuzz.yaml"
    path.write_text("? '\n\n'", encoding="utf-8")
    with pytest.raises(SingingBotError) as err:
        load_mapping(path)
    assert str(err.value).startswith(f"{path}: key '\\n': unknown key; expected some of blendshapes,")
