"""Mission file items compared within tolerances, aligned on their commands."""

from __future__ import annotations

from missionc.review.mission_items import item_changes, parse_wpl

HEAD = "QGC WPL 110\n"


def row(
    seq: int, cmd: int, lat: float = 0.0, lon: float = 0.0, alt: float = 0.0, p1: float = 0.0
) -> str:
    return (
        f"{seq}\t0\t3\t{cmd}\t{p1:.6f}\t0.000000\t0.000000\t0.000000\t{lat:.7f}\t{lon:.7f}"
        f"\t{alt:.3f}\t1\n"
    )


def wpl(*rows: str) -> bytes:
    return (HEAD + "".join(rows)).encode()


A = wpl(row(0, 16, 37.41, -6.0, 20.0), row(1, 22, 37.41, -6.0, 2.0), row(2, 16, 37.4101, -6.0, 5.0))


def test_parse_reads_every_row() -> None:
    items = parse_wpl(A)
    assert [i.command for i in items] == [16, 22, 16]
    assert items[2].lat == 37.4101


def test_same_file_and_float_noise_are_no_change() -> None:
    assert item_changes(A, A, 0.01, 0.01) == ()
    noisy = wpl(
        row(0, 16, 37.41, -6.0, 20.0),
        row(1, 22, 37.41, -6.0, 2.004),
        row(2, 16, 37.4101, -6.0, 5.0),
    )
    assert item_changes(A, noisy, 0.01, 0.01) == ()
    assert len(item_changes(A, noisy, 0.001, 0.01)) == 1


def test_moved_point_is_one_change_side_by_side() -> None:
    # 1e-4 degree of latitude is about 11 m
    moved = wpl(
        row(0, 16, 37.41, -6.0, 20.0), row(1, 22, 37.41, -6.0, 2.0), row(2, 16, 37.4102, -6.0, 5.0)
    )
    (c,) = item_changes(A, moved, 0.01, 0.01)
    assert (c.old_seq, c.new_seq) == (2, 2)
    assert c.old is not None and "37.4101000" in c.old
    assert c.new is not None and "37.4102000" in c.new


def test_inserted_item_is_added_not_a_shift() -> None:
    longer = wpl(
        row(0, 16, 37.41, -6.0, 20.0),
        row(1, 22, 37.41, -6.0, 2.0),
        row(2, 211, p1=1.0),
        row(3, 16, 37.4101, -6.0, 5.0),
    )
    (c,) = item_changes(A, longer, 0.01, 0.01)
    assert c.old is None and c.new_seq == 2 and c.new is not None and "DO_GRIPPER" in c.new


def test_parameter_change_beyond_the_time_tolerance() -> None:
    held = wpl(
        row(0, 16, 37.41, -6.0, 20.0),
        row(1, 22, 37.41, -6.0, 2.0),
        row(2, 16, 37.4101, -6.0, 5.0, p1=3.0),
    )
    (c,) = item_changes(A, held, 0.01, 0.01)
    assert c.new is not None and "[3 0 0 0]" in c.new
    assert item_changes(A, held, 0.01, 5.0) == ()
