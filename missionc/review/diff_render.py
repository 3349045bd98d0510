"""`BuildDiff` as text: for a terminal (`human`), a pull-request comment (`markdown`), or
canonical JSON (`json`).

Input: a `BuildDiff`. Output: str. The human and markdown forms list only what changed;
the JSON form holds the whole diff (`changed` says whether anything did).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

from missionc.emit.canonical import canonical_json
from missionc.review.diff import BuildDiff, ClauseDiff, FileDiff, SortieShift

FORMATS = ("human", "markdown", "json")


def _n(x: float | None, unit: str = "") -> str:
    if x is None:
        return "vacuous"
    if not math.isfinite(x):
        return str(x)
    return f"{x:.3f}".rstrip("0").rstrip(".") + unit


def _delta(a: float, b: float, unit: str) -> str:
    d = b - a
    return f"{_n(a, unit)} → {_n(b, unit)} ({'+' if d >= 0 else ''}{_n(d, unit)})"


def _shift(s: SortieShift) -> str:
    if isinstance(s.old, str) or isinstance(s.new, str):
        return f"{s.sortie} {s.field} {s.old} → {s.new}"
    return f"{s.sortie} {s.field} {_delta(float(s.old), float(s.new), ' s')}"


def _clause_flags(c: ClauseDiff) -> str:
    flags = []
    if not c.in_old:
        flags.append("new clause")
    if not c.in_new:
        flags.append("removed clause")
    if c.violated:
        flags.append("VIOLATED")
    elif c.worse:
        flags.append("worse")
    return ", ".join(flags)


def _clause_line(c: ClauseDiff) -> str:
    old = _n(c.old, " m") if c.in_old else "—"
    new = _n(c.new, " m") if c.in_new else "—"
    when = f" (worst at t = {_n(c.new_time, ' s')})" if c.in_new and c.new_time is not None else ""
    flags = _clause_flags(c)
    return f"{c.name}: {old} → {new}{when}" + (f"  [{flags}]" if flags else "")


def _verdict_word(ok: bool) -> str:
    return "verified" if ok else "NOT verified"


def section_lines(d: BuildDiff) -> dict[str, list[str]]:
    """The changed items of each section, one line each (shared by human and markdown)."""
    p, f, v = d.plan, d.flights, d.verdict
    plan: list[str] = []
    if p.makespan_changed:
        plan.append(f"makespan {_delta(p.makespan[0], p.makespan[1], ' s')}")
    if p.distance_changed:
        plan.append(f"total distance {_delta(p.total_distance[0], p.total_distance[1], ' m')}")
    plan += [
        f"moved: {m.target} {m.old or 'not planned'} → {m.new or 'not planned'}" for m in p.moved
    ]
    plan += [f"sortie added: {s}" for s in p.added_sorties]
    plan += [f"sortie removed: {s}" for s in p.removed_sorties]
    plan += [f"shifted: {_shift(s)}" for s in p.shifted]
    flights: list[str] = []
    for dr in f.drones:
        if not dr.in_old or not dr.in_new:
            flights.append(f"{dr.drone}: {'added' if dr.in_new else 'removed'}")
        elif dr.first_time is not None:
            flights.append(
                f"{dr.drone}: largest position difference {_n(dr.max_distance, ' m')} at "
                f"t = {_n(dr.at_time, ' s')} (differs from t = {_n(dr.first_time, ' s')})"
            )
    flights += [f"install {i.target}: {_delta(i.old, i.new, ' s')}" for i in f.installs]
    verdict: list[str] = []
    if v.changed:
        verdict.append(
            f"{_verdict_word(v.satisfied[0])} → {_verdict_word(v.satisfied[1])}, robustness "
            f"{_n(v.robustness[0], ' m')} → {_n(v.robustness[1], ' m')} "
            f"(ε {_n(v.epsilon[1], ' m')})"
        )
        verdict += [_clause_line(c) for c in v.clauses]
    return {"plan": plan, "flights": flights, "verdict": verdict}


def _noise(d: BuildDiff) -> int:
    return sum(1 for f in d.artefacts.files if not f.meaningful)


def _file_head(fd: FileDiff) -> str:
    extra = f": {len(fd.items)} item(s)" if fd.items else ""
    return f"{fd.status:8} {fd.path}{extra}"


def _listed(fd: FileDiff) -> bool:
    """Shown on a line of its own (the others are named together, as following from the
    plan, flights and verdict, or being within tolerances)."""
    return fd.meaningful or fd.status != "changed" or bool(fd.fields)


def _others(d: BuildDiff) -> str | None:
    rest = [fd.path for fd in d.artefacts.files if not _listed(fd)]
    if not rest:
        return None
    why = "follow from the above" if d.changed else "within tolerances"
    return f"also changed ({why}): {', '.join(rest)}"


def _human_body(d: BuildDiff, pad: str) -> list[str]:
    out: list[str] = []
    if d.mission[0] != d.mission[1]:
        out.append(f"{pad}mission: {d.mission[0]} → {d.mission[1]}")
    for name, lines in section_lines(d).items():
        if lines:
            out.append(f"{pad}{name}")
            out += [f"{pad}  {line}" for line in lines]
    files = d.artefacts.files
    if files:
        out.append(f"{pad}artefacts")
        for fd in (f for f in files if _listed(f)):
            out.append(f"{pad}  {_file_head(fd)}")
            if fd.items:
                width = max(len(c.old or "") for c in fd.items)
                width = max(width, 3)
                out.append(f"{pad}      seq  {'old':<{width}} | new")
                for c in fd.items:
                    seq = c.new_seq if c.new_seq is not None else c.old_seq
                    out.append(f"{pad}    {seq:>5}  {c.old or '—':<{width}} | {c.new or '—'}")
            for field, a, b in fd.fields:
                out.append(f"{pad}      {field}: {a} → {b}")
        others = _others(d)
        if others:
            out.append(f"{pad}  {others}")
    for sub in d.sub_builds:
        if sub.status != "both":
            out.append(f"{pad}{sub.folder}/: {sub.status}")
        elif sub.diff is not None and (sub.diff.changed or sub.diff.artefacts.files):
            out.append(f"{pad}{sub.folder}/:" + ("" if sub.diff.changed else " no changes"))
            if sub.diff.changed:
                out += _human_body(sub.diff, pad + "  ")
    return out


def render_human(d: BuildDiff) -> str:
    t = d.tolerances
    head = f"{d.old} → {d.new} (tolerances {_n(t.position, ' m')}, {_n(t.time, ' s')}): " + (
        "changed" if d.changed else "no changes"
    )
    if not d.changed:
        noise = _noise(d)
        if noise:
            head += f" ({noise} file(s) differ within tolerances or in derived views only)"
        return head + "\n"
    return "\n".join([head, *_human_body(d, "  ")]) + "\n"


def _md_cell(text: str | None) -> str:
    return "—" if text is None else "`" + text.replace("|", "\\|") + "`"


def _markdown_body(d: BuildDiff, level: int) -> list[str]:
    h = "#" * level
    out: list[str] = []
    sections = section_lines(d)
    for name in ("plan", "flights"):
        if sections[name]:
            out += [f"{h} {name.capitalize()}", ""] + [f"- {x}" for x in sections[name]] + [""]
    v = d.verdict
    if v.changed:
        out += [f"{h} Verdict", "", f"- {sections['verdict'][0]}", ""]
        if v.clauses:
            out += ["| clause | before | after | worst time | flag |", "|---|---|---|---|---|"]
            for c in v.clauses:
                out.append(
                    f"| `{c.name}` | {_n(c.old, ' m') if c.in_old else '—'} | "
                    f"{_n(c.new, ' m') if c.in_new else '—'} | "
                    f"{_n(c.new_time, ' s') if c.new_time is not None else '—'} | "
                    f"{_clause_flags(c) or ''} |"
                )
            out.append("")
    if d.artefacts.files:
        out += [f"{h} Artefacts", ""]
        for fd in (f for f in d.artefacts.files if _listed(f)):
            out.append(f"- {_file_head(fd).replace(fd.path, f'`{fd.path}`', 1)}")
            out += [f"  - `{field}`: {a} → {b}" for field, a, b in fd.fields]
        others = _others(d)
        if others:
            out.append(f"- {others}")
        out.append("")
        for fd in d.artefacts.files:
            if fd.items:
                out += [f"`{fd.path}`", "", "| seq | old | new |", "|---|---|---|"]
                for ch in fd.items:
                    seq = ch.new_seq if ch.new_seq is not None else ch.old_seq
                    out.append(f"| {seq} | {_md_cell(ch.old)} | {_md_cell(ch.new)} |")
                out.append("")
    for sub in d.sub_builds:
        if sub.status != "both":
            out += [f"{h} `{sub.folder}/`: {sub.status}", ""]
        elif sub.diff is not None and sub.diff.changed:
            out += [f"{h} `{sub.folder}/`", "", *_markdown_body(sub.diff, level + 1)]
    return out


def render_markdown(d: BuildDiff) -> str:
    t = d.tolerances
    head = (
        f"**missionc diff** `{d.old}` → `{d.new}` "
        f"(tolerances {_n(t.position, ' m')}, {_n(t.time, ' s')}): "
        + ("**changed**" if d.changed else "no changes")
    )
    if not d.changed:
        return head + "\n"
    return "\n".join([head, "", *_markdown_body(d, 3)]).rstrip() + "\n"


def _jsonable(obj: object) -> object:
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out: dict[str, object] = {
            f.name: _jsonable(getattr(obj, f.name)) for f in dataclasses.fields(obj)
        }
        if hasattr(obj, "changed"):
            out["changed"] = bool(obj.changed)
        return out
    if isinstance(obj, tuple | list):
        return [_jsonable(x) for x in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def render_json(d: BuildDiff) -> str:
    return canonical_json(_jsonable(d), indent=2).decode("utf-8")


RENDERERS: dict[str, Callable[[BuildDiff], str]] = {
    "human": render_human,
    "markdown": render_markdown,
    "json": render_json,
}
