"""Reading marker files: SI conversion at the boundary, layouts, and bad files."""

import numpy as np
import pytest

from _c3d_factory import make_trial, write_c3d, write_csv
from lipsl.data import read_markers
from lipsl.data.csv_markers import read_csv
from lipsl.model.validation import InputError


@pytest.fixture(scope="module")
def trial():
    return make_trial(noise=0.0, duration=1.6)


@pytest.mark.parametrize("units", ["mm", "cm", "m"])
def test_c3d_round_trip_in_metres(tmp_path, trial, units):
    pytest.importorskip("ezc3d")
    path = write_c3d(tmp_path / f"t_{units}.c3d", trial, units=units)
    data = read_markers(path)
    assert data.units == units
    assert data.rate == pytest.approx(trial.rate)
    assert data.n_frames == trial.n_frames
    for label, pos in trial.positions.items():
        # C3D stores float32: relative error ~1e-7 of the stored value
        np.testing.assert_allclose(data.marker(label), pos, atol=2e-6 * 2000)
    force = data.analog("PullForce")
    assert data.analog_rate == pytest.approx(trial.analog_rate)
    np.testing.assert_allclose(force, trial.force, atol=1e-3)
    assert data.analog_units["PullForce"] == "N"


def test_c3d_gaps_become_nan(tmp_path, trial):
    pytest.importorskip("ezc3d")
    path = write_c3d(tmp_path / "gap.c3d", trial, gaps={"LASI": (20, 25)})
    data = read_markers(path)
    lasi = data.marker("LASI")
    assert np.isnan(lasi[20:25]).all() and not np.isnan(lasi[:20]).any()


def test_truncated_c3d_is_refused(tmp_path, trial):
    pytest.importorskip("ezc3d")
    path = write_c3d(tmp_path / "full.c3d", trial)
    raw = open(path, "rb").read()
    cut = tmp_path / "cut.c3d"
    cut.write_bytes(raw[: len(raw) // 2])
    with pytest.raises(InputError, match=r"cut\.c3d: truncated C3D file"):
        read_markers(cut)


_JUNK = bytes(np.random.default_rng(1).integers(0, 256, 700).astype(np.uint8))


@pytest.mark.parametrize("content", [b"", b"hello", _JUNK])
def test_corrupt_c3d_is_refused(tmp_path, content):
    pytest.importorskip("ezc3d")
    path = tmp_path / "bad.c3d"
    path.write_bytes(content)
    with pytest.raises(InputError, match=r"bad\.c3d: "):
        read_markers(path)


def test_missing_file_and_unknown_format(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        read_markers(tmp_path / "nope.c3d")
    other = tmp_path / "x.trc"
    other.write_text("x")
    with pytest.raises(InputError, match="unknown trial format"):
        read_markers(other)


def test_missing_marker_names_file_and_marker(tmp_path, trial):
    path = write_csv(tmp_path / "t.csv", trial)
    data = read_markers(path)
    with pytest.raises(InputError, match=r"t\.csv: marker 'CLAV' not found"):
        data.marker("CLAV")


@pytest.mark.parametrize("layout", ["flat", "two_row"])
def test_csv_layouts_in_metres(tmp_path, trial, layout):
    path = write_csv(tmp_path / "t.csv", trial, layout=layout, units="mm")
    data = read_markers(path)
    assert data.units == "mm"
    assert data.rate == pytest.approx(100.0)
    for label, pos in trial.positions.items():
        # "Subj:LASI" in the two-row export is found as LASI
        np.testing.assert_allclose(data.marker(label), pos, atol=1e-6)


def test_csv_analog_column_and_units_row(tmp_path, trial):
    path = write_csv(tmp_path / "t.csv", trial, force=True)
    data = read_markers(path)
    assert "pull_force" in data.analogs and data.analog_units["pull_force"] == "N"
    assert data.analog_rate == data.rate


def test_csv_unit_from_comment_or_argument(tmp_path, trial):
    path = write_csv(tmp_path / "t.csv", trial, units="cm", units_row=False)
    with pytest.raises(InputError, match="length unit of the marker columns not stated"):
        read_csv(path)
    data = read_csv(path, units="cm")
    np.testing.assert_allclose(data.marker("LTOE"), trial.positions["LTOE"], atol=1e-6)
    text = path.read_text()
    path.write_text("# units: cm\n" + text)
    np.testing.assert_allclose(read_csv(path).marker("LTOE"), trial.positions["LTOE"], atol=1e-6)
    with pytest.raises(InputError, match="states unit 'cm' but units='mm'"):
        read_csv(path, units="mm")


def _small_csv(tmp_path, header, rows):
    path = tmp_path / "small.csv"
    path.write_text("\n".join([header, *rows]) + "\n")
    return path


def test_csv_non_numeric_cell_names_column_and_row(tmp_path):
    path = _small_csv(tmp_path, "time,A_x,A_y,A_z", ["0.00,1,2,3", "0.01,1,abc,3", "0.02,1,2,3"])
    with pytest.raises(InputError, match=r"small\.csv: column 'A_y' line 3 is not a number"):
        read_csv(path, units="mm")


def test_csv_missing_coordinate_column(tmp_path):
    path = _small_csv(tmp_path, "time,A_x,A_y", ["0.00,1,2", "0.01,1,2"])
    with pytest.raises(InputError, match=r"marker 'A' has no z column"):
        read_csv(path, units="mm")


def test_csv_without_marker_columns(tmp_path):
    path = _small_csv(tmp_path, "time,force", ["0.00,1", "0.01,1"])
    with pytest.raises(InputError, match="no marker coordinate columns"):
        read_csv(path, units="mm")


@pytest.mark.parametrize("text", ["TRAJECTORIES\n", "TRAJECTORIES\n100\n"])
def test_csv_with_a_section_header_and_nothing_under_it(tmp_path, text):
    path = tmp_path / "section_only.csv"
    path.write_text(text)
    with pytest.raises(InputError, match="no marker coordinate columns"):
        read_csv(path, units="mm")


def test_csv_time_must_be_uniform_and_present(tmp_path):
    path = _small_csv(tmp_path, "time,A_x,A_y,A_z", ["0.00,1,2,3", "0.01,1,2,3", "0.05,1,2,3"])
    with pytest.raises(InputError, match="not uniformly sampled"):
        read_csv(path, units="mm")
    path = _small_csv(tmp_path, "frame,A_x,A_y,A_z", ["1,1,2,3", "2,1,2,3"])
    with pytest.raises(InputError, match="no time column and no sampling rate"):
        read_csv(path, units="mm")
    assert read_csv(path, units="mm", rate=50.0).rate == 50.0


def test_csv_unknown_unit(tmp_path):
    path = _small_csv(
        tmp_path, "time,A_x,A_y,A_z", ["inch,inch,inch,inch", "0,1,2,3", "0.01,1,2,3"]
    )
    with pytest.raises(InputError, match="length unit must be one of"):
        read_csv(path)


def test_csv_empty_cells_are_missing_samples(tmp_path):
    path = _small_csv(tmp_path, "time,A_x,A_y,A_z", ["0.00,1,2,3", "0.01,,,", "0.02,1,2,3"])
    data = read_csv(path, units="m")
    assert np.isnan(data.marker("A")[1]).all()
    np.testing.assert_allclose(data.marker("A")[0], [1, 2, 3])


def test_nexus_export_with_further_blocks(tmp_path, trial):
    path = write_csv(tmp_path / "n.csv", trial, layout="two_row")
    text = path.read_text()
    path.write_text(
        "Devices\n1000\n,,Force\nFrame,Sub Frame,Fx\n,,N\n1,0,0.5\n\n"
        + text
        + "\nModel Outputs\n100\n,,Subj:LHipAngles\n"
    )
    data = read_csv(path)
    assert data.n_frames == trial.n_frames and data.rate == 100.0
    np.testing.assert_allclose(data.marker("RASI"), trial.positions["RASI"], atol=1e-6)
