"""FrameRecord validation and the frames.csv writer/reader."""
import math

import pytest

from demo.recording.records import COLUMNS, FrameRecord, FramesCsvWriter, active_event, read_frames_csv, write_frames_csv


def frame(t, **overrides):
    values = dict(
        t=t, gamma=1.0, d=0.2, d_dot=0.05, alpha=0.1, alpha_dot=0.01, raw=1, smoothed=0.75,
        intentional=True, raw_full=0.0, intentional_full=False, valid=True, ground_truth=True,
        stiffness="compliant", safety="on", ee_x_m=0.8, ee_y_m=-0.3, ee_z_m=1.05,
        ee_speed_mps=0.12, force_n=4.5, event="C",
    )
    values.update(overrides)
    return FrameRecord(**values)


def test_round_trip_keeps_every_value_including_nan_and_none(tmp_path):
    records = [
        frame(0.0),
        frame(0.1 + 0.2, d=math.nan, alpha=math.nan, raw=0, smoothed=1 / 3, intentional=False,
              raw_full=math.nan, intentional_full=None, valid=False, ground_truth=False,
              stiffness="stiff", safety="off", event=""),
    ]
    path = write_frames_csv(tmp_path / "frames.csv", records)
    back = read_frames_csv(path)
    assert len(back) == 2
    assert back[0] == records[0]
    assert back[1].t == records[1].t  # exact float round trip (0.30000000000000004)
    assert math.isnan(back[1].d) and math.isnan(back[1].raw_full)
    assert back[1].intentional_full is None
    assert (back[1].valid, back[1].stiffness, back[1].safety, back[1].event) == (False, "stiff", "off", "")
    assert back[1].smoothed == 1 / 3


def test_writer_flushes_each_row_so_an_open_file_is_readable(tmp_path):
    path = tmp_path / "frames.csv"
    with FramesCsvWriter(path) as writer:
        assert read_frames_csv(path) == []
        writer.write(frame(0.0))
        writer.write(frame(0.25))
        assert [r.t for r in read_frames_csv(path)] == [0.0, 0.25]
    with pytest.raises(ValueError, match="closed"):
        writer.write(frame(0.5))


def test_header_is_the_field_names_in_order(tmp_path):
    path = write_frames_csv(tmp_path / "frames.csv", [frame(0.0)])
    assert path.read_text().splitlines()[0].split(",") == list(COLUMNS)


def test_reader_names_file_line_and_column_of_a_bad_value(tmp_path):
    path = write_frames_csv(tmp_path / "frames.csv", [frame(0.0), frame(0.25)])
    lines = path.read_text().splitlines()
    cells = lines[2].split(",")
    cells[COLUMNS.index("force_n")] = "heavy"
    path.write_text("\n".join(lines[:2] + [",".join(cells)]) + "\n")
    with pytest.raises(ValueError, match=r"frames\.csv, line 3, column 'force_n'.*'heavy'"):
        read_frames_csv(path)


def test_reader_rejects_bad_enum_and_missing_column(tmp_path):
    path = write_frames_csv(tmp_path / "frames.csv", [frame(0.0)])
    path.write_text(path.read_text().replace("compliant", "floppy"))
    with pytest.raises(ValueError, match=r"line 2.*stiffness.*floppy"):
        read_frames_csv(path)
    header, row = write_frames_csv(tmp_path / "f2.csv", [frame(0.0)]).read_text().splitlines()
    keep = [i for i, c in enumerate(COLUMNS) if c != "valid"]
    (tmp_path / "f2.csv").write_text(
        ",".join(header.split(",")[i] for i in keep) + "\n" + ",".join(row.split(",")[i] for i in keep) + "\n"
    )
    with pytest.raises(ValueError, match=r"f2\.csv, line 1: missing column\(s\) valid"):
        read_frames_csv(tmp_path / "f2.csv")
    with pytest.raises(FileNotFoundError, match="nothere.csv"):
        read_frames_csv(tmp_path / "nothere.csv")


@pytest.mark.parametrize("field, value", [("raw", 2), ("stiffness", "soft"), ("safety", "maybe"), ("t", math.nan)])
def test_record_rejects_invalid_values(field, value):
    with pytest.raises(ValueError, match=rf"FrameRecord\.{field} must"):
        frame(**{"t": 0.0, field: value})


def test_active_event_is_the_latest_passed_letter():
    events = {"A": 0.0, "B": 2.0, "C": 4.0}
    assert active_event(events, -0.1) == ""
    assert active_event(events, 0.0) == "A"
    assert active_event(events, 3.99) == "B"
    assert active_event(events, 10.0) == "C"
