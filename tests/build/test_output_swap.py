"""The output folder cannot lose a build: a writer killed at any step leaves the previous
build or the new one at `<mission>/`, the next write cleans up after it; concurrent writers
of one mission take turns; modes follow the umask; what is in the way is refused; OS errors
are MC5xx diagnostics with the path."""

from __future__ import annotations

import os
import shutil
import signal
import stat
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from missionc.diagnostics import MissionError
from missionc.output import write_atomically
from missionc.output.lock import folder_lock
from missionc.output.swap import recover

ROOT = Path(__file__).resolve().parents[2]


def version(n: int, files: int = 20) -> dict[str, bytes]:
    """A build-like folder: a manifest and files in sub-folders, all naming version `n`."""
    out = {f"d{k % 3}/sortie-{k}.plan": f"v{n} file {k}\n".encode() * 50 for k in range(files)}
    out["manifest.json"] = f'{{"version": {n}}}\n'.encode()
    return out


def on_disk(folder: Path) -> dict[str, bytes]:
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def leftovers(parent: Path, name: str) -> list[str]:
    return sorted(
        p.name
        for p in parent.iterdir()
        if p.name.startswith(f".{name}.") and not p.name.endswith(".lock")
    )


_CHILD = textwrap.dedent(
    """
    import sys, time
    sys.path.insert(0, {root!r})
    from pathlib import Path
    from missionc.output import write_atomically
    sys.path.insert(0, {tests!r})
    from test_output_swap import version

    def step(name):
        if name == {at!r}:
            print(name, flush=True)
            time.sleep(60)

    write_atomically(Path({target!r}), version(2, 200), step=step, atomic={atomic!r})
    print("done", flush=True)
    """
)


def _kill_at(target: Path, at: str, atomic: bool = True) -> None:
    """Run a writer of version 2 in a child process and SIGKILL it at step `at`."""
    code = _CHILD.format(
        root=str(ROOT),
        tests=str(Path(__file__).parent),
        target=str(target),
        at=at,
        atomic=atomic,
    )
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert child.stdout is not None
    line = child.stdout.readline().strip()
    assert line == at, f"the writer did not reach step {at!r} (said {line!r})"
    os.kill(child.pid, signal.SIGKILL)
    child.wait(timeout=30)


@pytest.mark.parametrize("at", ["created", "written", "swapped", "cleaned"])
def test_a_writer_killed_at_any_step_leaves_a_whole_build(tmp_path: Path, at: str) -> None:
    target = tmp_path / "m"
    write_atomically(target, version(1))
    _kill_at(target, at)
    now = on_disk(target)
    assert now in (version(1), version(2, 200)), f"killed at {at}: neither build is there"
    assert now == (version(1) if at in ("created", "written") else version(2, 200))
    write_atomically(target, version(3))  # the next build cleans up after the killed one
    assert on_disk(target) == version(3)
    assert leftovers(tmp_path, "m") == []


def test_the_fallback_swap_recovers_a_build_left_aside(tmp_path: Path) -> None:
    """Without the atomic exchange, a writer killed between its two renames leaves the
    previous build aside; the next writer (or `recover`) puts it back first."""
    target = tmp_path / "m"
    write_atomically(target, version(1), atomic=False)
    write_atomically(target, version(2), atomic=False)
    assert on_disk(target) == version(2)
    _kill_at(target, "aside", atomic=False)
    assert not target.exists() and (tmp_path / ".m.old").is_dir()
    assert recover(target, tmp_path / ".m.old")
    assert on_disk(target) == version(2)
    _kill_at(target, "aside", atomic=False)
    write_atomically(target, version(3), atomic=False)
    assert on_disk(target) == version(3)
    assert leftovers(tmp_path, "m") == []


_WRITER = textwrap.dedent(
    """
    import sys
    sys.path.insert(0, {root!r})
    sys.path.insert(0, {tests!r})
    from pathlib import Path
    from missionc.output import write_atomically
    from test_output_swap import version
    for i in range({rounds}):
        write_atomically(Path({target!r}), version({n} * 1000 + i))
    """
)


def pinned(folder: Path) -> dict[str, bytes] | None:
    """The files of `folder` read through one open descriptor of it (`os.fwalk`): what a
    reader that opens the folder first sees, whatever is renamed meanwhile; None when the
    build it was reading was removed under it (replaced by a newer one)."""
    out = {}
    try:
        for top, _dirs, names, fd in os.fwalk(folder):
            rel = Path(top).relative_to(folder)
            for name in names:
                f = os.open(name, os.O_RDONLY, dir_fd=fd)
                with os.fdopen(f, "rb") as handle:
                    out[(rel / name).as_posix()] = handle.read()
    except FileNotFoundError:
        return None
    return out


def _version_in(rel: str, data: bytes) -> int:
    if rel == "manifest.json":
        return int(data.decode().split(":")[1].strip(" }\n"))
    return int(data.decode().split(" ", 1)[0][1:])


def _version_of(files: dict[str, bytes]) -> int | None:
    manifest = files.get("manifest.json")
    return None if manifest is None else int(manifest.decode().split(":")[1].strip(" }\n"))


def test_concurrent_writers_of_one_mission_take_turns(tmp_path: Path) -> None:
    """Four processes write one mission folder 15 times each while this one polls it:
    every write succeeds, the manifest is always there, and a reader that opens the folder
    first always reads one whole version."""
    target = tmp_path / "m"
    write_atomically(target, version(0))
    writers = [
        subprocess.Popen(
            [
                sys.executable,
                "-c",
                _WRITER.format(
                    root=str(ROOT),
                    tests=str(Path(__file__).parent),
                    target=str(target),
                    n=n,
                    rounds=15,
                ),
            ],
            stderr=subprocess.PIPE,
            text=True,
        )
        for n in range(1, 5)
    ]
    polls = missing = torn = 0
    while any(w.poll() is None for w in writers):
        polls += 1
        if not (target / "manifest.json").is_file():
            missing += 1
        files = pinned(target)
        if files is None:
            continue
        seen = {_version_in(rel, data) for rel, data in files.items()}
        if len(seen) != 1 or not files.items() <= version(seen.pop()).items():
            torn += 1  # (a subset of one version: it was being removed, replaced)
    for w in writers:
        assert w.wait(timeout=120) == 0, w.stderr.read() if w.stderr else ""
    assert polls > 10 and missing == 0 and torn == 0, (polls, missing, torn)
    final = _version_of(on_disk(target))
    assert final is not None and on_disk(target) == version(final) and final % 1000 == 14
    assert leftovers(tmp_path, "m") == []


def test_a_writer_waits_for_the_lock_then_gives_up_with_mc506(tmp_path: Path) -> None:
    target = tmp_path / "m"
    write_atomically(target, version(1))
    with folder_lock(target):
        start = time.monotonic()
        with pytest.raises(MissionError) as err:
            write_atomically(target, version(2), lock_timeout=0.3)
        assert time.monotonic() - start >= 0.3
    [d] = err.value.diagnostics
    assert d.code == "MC506" and str(target) in d.message and d.hint
    assert on_disk(target) == version(1)
    write_atomically(target, version(2))  # released: the next one goes through
    assert on_disk(target) == version(2)


def test_stale_temporary_folders_are_cleaned_and_others_left(tmp_path: Path) -> None:
    for name in (".m.abcd1234.tmp", ".m.old", ".other.abcd1234.tmp", ".m_b.x1.tmp"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "f").write_text("stale")
    write_atomically(tmp_path / "m", version(1))
    assert leftovers(tmp_path, "m") == []
    assert (tmp_path / ".other.abcd1234.tmp" / "f").exists()
    assert (tmp_path / ".m_b.x1.tmp" / "f").exists()


@pytest.mark.parametrize("mask", [0o022, 0o077, 0o002])
def test_modes_follow_the_umask(tmp_path: Path, mask: int) -> None:
    old = os.umask(mask)
    try:
        write_atomically(tmp_path / "m", version(1))
    finally:
        os.umask(old)
    for p in [tmp_path / "m", *(tmp_path / "m").rglob("*")]:
        mode = stat.S_IMODE(p.stat().st_mode)
        assert mode == (0o777 if p.is_dir() else 0o666) & ~mask, (p, oct(mode))


def _refused(target: Path) -> str:
    with pytest.raises(MissionError) as err:
        write_atomically(target, version(1))
    [d] = err.value.diagnostics
    assert d.code == "MC504" and str(target) in d.message and d.hint
    return d.message


def test_what_is_in_the_way_is_refused_and_left_alone(tmp_path: Path) -> None:
    target = tmp_path / "m"
    target.write_text("my notes")
    assert "is a file" in _refused(target)
    assert target.read_text() == "my notes"
    target.unlink()
    (tmp_path / "elsewhere").mkdir()
    target.symlink_to(tmp_path / "elsewhere")
    assert "symbolic link" in _refused(target)
    assert target.is_symlink() and list((tmp_path / "elsewhere").iterdir()) == []
    target.unlink()
    target.mkdir()
    (target / "src.py").write_text("print()")
    assert "did not write" in _refused(target)
    assert (target / "src.py").read_text() == "print()"
    shutil.rmtree(target)
    target.mkdir()  # an empty folder is fine
    write_atomically(target, version(1))
    assert on_disk(target) == version(1)
    assert leftovers(tmp_path, "m") == []


def test_a_path_under_a_file_is_mc505(tmp_path: Path) -> None:
    (tmp_path / "out").write_text("a file")
    with pytest.raises(MissionError) as err:
        write_atomically(tmp_path / "out" / "m", version(1))
    [d] = err.value.diagnostics
    assert d.code == "MC505" and str(tmp_path / "out") in d.message and d.hint


def _in_private_mount(
    script: str, tmp_path: Path, options: str
) -> subprocess.CompletedProcess[str]:
    """Run `script` (Python) with a tmpfs mounted at tmp_path/mnt in a mount namespace of
    its own; skip where that is not allowed (not root, no unshare)."""
    mnt = tmp_path / "mnt"
    mnt.mkdir()
    if os.geteuid() != 0 or shutil.which("unshare") is None:
        pytest.skip("needs root and unshare to mount a small file system")
    probe = subprocess.run(
        ["unshare", "-m", "sh", "-c", f"mount -t tmpfs -o {options} tmpfs {mnt}"],
        capture_output=True,
    )
    if probe.returncode != 0:
        pytest.skip("cannot mount a tmpfs here")
    code = (
        f"import sys; sys.path.insert(0, {str(ROOT)!r}); sys.path.insert(0, "
        f"{str(Path(__file__).parent)!r})\n" + textwrap.dedent(script)
    )
    return subprocess.run(
        [
            "unshare",
            "-m",
            "sh",
            "-c",
            f'mount -t tmpfs -o {options} tmpfs {mnt} && exec "$0" -c "$1" {mnt}',
            sys.executable,
            code,
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )


_OS_ERRORS = """
import sys, subprocess
from pathlib import Path
from missionc.diagnostics import MissionError
from missionc.output import write_atomically
from test_output_swap import version, on_disk
mnt = Path(sys.argv[1])
target = mnt / "m"
write_atomically(target, version(1))
{action}
try:
    write_atomically(target, {files})
except MissionError as exc:
    [d] = exc.diagnostics
    print(d.code, "|", d.message, "|", d.hint)
assert on_disk(target) == version(1), "the previous build is gone"
assert sorted(p.name for p in mnt.iterdir() if not p.name.endswith(".lock")) == ["m"]
"""


def test_a_full_disk_is_mc505_and_keeps_the_previous_build(tmp_path: Path) -> None:
    script = _OS_ERRORS.format(action="", files="{'big.bin': bytes(2_000_000), **version(2)}")
    r = _in_private_mount(script, tmp_path, "size=1m")
    assert r.returncode == 0, r.stderr
    code, message, hint = r.stdout.strip().split(" | ")
    assert code == "MC505" and "No space left" in message and str(tmp_path) in message
    assert "disk is full" in hint


def test_a_read_only_file_system_is_mc505(tmp_path: Path) -> None:
    action = "subprocess.run(['mount', '-o', 'remount,ro', str(mnt)], check=True)"
    r = _in_private_mount(_OS_ERRORS.format(action=action, files="version(2)"), tmp_path, "size=4m")
    assert r.returncode == 0, r.stderr
    code, message, hint = r.stdout.strip().split(" | ")
    assert code == "MC505" and "Read-only" in message and "read-only" in hint


def _no_writing(folder: Path) -> tuple[list[str], list[str]]:
    """Commands that make `folder` unwritable, and undo it: `chattr +i` as root (whom file
    modes do not stop), the modes otherwise; skip where neither works."""
    if os.geteuid() != 0:
        return ["chmod", "555", str(folder)], ["chmod", "755", str(folder)]
    if shutil.which("chattr") is None:
        pytest.skip("needs chattr to stop root from writing")
    return ["chattr", "+i", str(folder)], ["chattr", "-i", str(folder)]


def test_a_folder_the_user_may_not_write_is_mc505(tmp_path: Path) -> None:
    out = tmp_path / "out"
    write_atomically(out / "m", version(1))
    lock, unlock = _no_writing(out)
    if subprocess.run(lock, capture_output=True).returncode != 0:
        pytest.skip("cannot make a folder unwritable here")
    try:
        with pytest.raises(MissionError) as err:
            write_atomically(out / "m", version(2))
    finally:
        subprocess.run(unlock, check=True)
    [d] = err.value.diagnostics
    assert d.code == "MC505" and str(out) in d.message and "permissions" in (d.hint or "")
    assert on_disk(out / "m") == version(1)
