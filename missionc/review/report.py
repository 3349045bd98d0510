"""`report.html`: one self-contained page per build, to open from the build folder.

Input: a `BuildData` and its pictures (SVG bytes). Output: the bytes of an HTML page with
no network access (styles inline, SVGs inline, no scripts): the verdict, the pictures, the
sortie table with links to the mission files, the verdict per clause with its worst time,
the dynamic limits, the replan this build is (if it is one), the replans of the mission
file's events and the contingency table, each with a link to its own report. Same build,
same bytes.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping, Sequence
from html import escape
from typing import Any

from missionc.review.build_data import BuildData

CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;margin:1.5em auto;
max-width:1100px;padding:0 1em;color:#1b1b1b;background:#fff}
h1{font-size:1.5em;margin-bottom:.2em}h2{font-size:1.15em;margin-top:1.6em;
border-bottom:1px solid #ddd;padding-bottom:.2em}
table{border-collapse:collapse;margin:.5em 0;font-size:.85em}
th,td{border:1px solid #d0d0d0;padding:.2em .5em;text-align:left;vertical-align:top}
th{background:#f3f3f3}td.num{text-align:right;font-variant-numeric:tabular-nums}
.ok{color:#0a6b0a;font-weight:600}.bad{color:#b00000;font-weight:600}
.low{color:#a05a00;font-weight:600}.muted{color:#777}
figure{margin:1em 0}figure svg{max-width:100%;height:auto}
code{font-size:.9em}
"""

_XML_HEAD = re.compile(rb"^(<\?xml[^>]*\?>\s*|<!DOCTYPE[^>]*>\s*)+")


def inline_svg(svg: bytes) -> str:
    """An SVG file as an element to inline (its XML declaration and doctype removed)."""
    return _XML_HEAD.sub(b"", svg).decode("utf-8")


def _num(x: Any, unit: str = "", digits: int = 3) -> str:
    if x is None:
        return "—"
    v = float(x)
    if not math.isfinite(v):
        return escape(str(v))
    return escape(f"{v:.{digits}f}".rstrip("0").rstrip(".") + unit)


def _table(head: Sequence[str], rows: Iterable[Sequence[str]]) -> str:
    """Cells are HTML already (escape text before)."""
    out = ["<table><thead><tr>", *(f"<th>{escape(h)}</th>" for h in head), "</tr></thead><tbody>"]
    for row in rows:
        out.append("<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def _link(path: str, files: Mapping[str, bytes], text: str | None = None) -> str:
    label = escape(text or path)
    return f'<a href="{escape(path)}">{label}</a>' if path in files else label


def _verdict(b: BuildData) -> str:
    v = b.manifest["verification"]
    if v["satisfied"]:
        return (
            f'<span class="ok">verified</span>: robustness {_num(v["robustness"], " m")} '
            f"≥ ε {_num(v['epsilon'], ' m')}"
        )
    return (
        f'<span class="bad">NOT verified</span>: robustness {_num(v["robustness"], " m")}, '
        f"ε {_num(v['epsilon'], ' m')}"
    )


def _sorties(b: BuildData) -> str:
    rows = []
    for drone, dp in sorted(b.manifest["plan"]["drones"].items()):
        for s in dp["sorties"]:
            exp = s.get("export") or {}
            files = s.get("files") or {}
            links = " ".join(
                _link(files[k], b.files, k) for k in ("plan", "waypoints") if k in files
            )
            rows.append(
                [
                    escape(drone),
                    str(int(s["index"])),
                    escape(f"{s['start_station']} → {s['end_station']}"),
                    _num(s["takeoff"], " s"),
                    _num(s["land"], " s"),
                    _num(s["refill_end"], " s"),
                    escape(", ".join(s["targets"])),
                    _num(s["length"], " m", 1),
                    escape(str(exp.get("items", "—"))),
                    _num(exp.get("max_deviation"), " m"),
                    links,
                ]
            )
    return _table(
        [
            "drone",
            "sortie",
            "stations",
            "take-off",
            "landing",
            "refilled",
            "targets",
            "length",
            "items",
            "max deviation",
            "mission files",
        ],
        rows,
    )


def _clause_state(rho: Any, eps: float) -> str:
    if rho is None:
        return '<span class="muted">vacuous</span>'
    r = float(rho)
    if r < 0:
        return '<span class="bad">violated</span>'
    if r < eps:
        return '<span class="low">below ε</span>'
    return '<span class="ok">ok</span>'


def _clauses(b: BuildData) -> str:
    v = b.manifest["verification"]
    eps = float(v["epsilon"])
    rows = [
        [
            f"<code>{escape(name)}</code>",
            _num(c["robustness"], " m"),
            _num(c["worst_time"], " s"),
            escape(c.get("drone") or "—"),
            _clause_state(c["robustness"], eps),
        ]
        for name, c in sorted(v["clauses"].items())
    ]
    limits = [
        [
            escape(lc["drone"]),
            escape(lc["quantity"]),
            _num(lc["peak"]),
            _num(lc["limit"]),
            _num(lc["time"], " s"),
            '<span class="ok">ok</span>' if lc["ok"] else '<span class="bad">exceeded</span>',
        ]
        for lc in v.get("limits", [])
    ]
    out = _table(["clause", "robustness", "worst time", "drone", ""], rows)
    if limits:
        out += "<h3>Dynamic limits</h3>" + _table(
            ["drone", "quantity", "peak", "limit", "at", ""], limits
        )
    return out


def _this_replan(b: BuildData) -> str:
    section = b.manifest.get("replan")
    if not isinstance(section, Mapping):
        return ""
    ev = section["event"]
    d = section.get("diff", {})
    items = [
        f"event <code>{escape(str(ev['name']))}</code> ({escape(str(ev['kind']))}) at "
        f"t = {_num(ev['time_s'], ' s')}",
    ]
    moves = [f"{m['target']} {m['from']} → {m['to']}" for m in d.get("reassigned", [])]
    if moves:
        items.append("reassigned: " + escape(", ".join(moves)))
    for key in ("cancelled", "added"):
        if d.get(key):
            items.append(
                f"{key}: " + escape(", ".join(f"{x['drone']}#{x['sortie']}" for x in d[key]))
            )
    if section.get("upload"):
        items.append("upload: " + " ".join(_link(p, b.files) for p in section["upload"]))
    return "<h2>This replan</h2><ul>" + "".join(f"<li>{i}</li>" for i in items) + "</ul>"


def _replans(b: BuildData) -> str:
    section = b.manifest.get("replans")
    if not isinstance(section, Mapping) or not section:
        return ""
    times = {e.name: e.time for e in b.events}
    rows = []
    for name, r in sorted(section.items()):
        folder = r.get("folder")
        link = _link(f"{folder}/report.html", b.files, f"{folder}/") if folder else "—"
        state = (
            '<span class="ok">verified</span>'
            if r.get("satisfied")
            else f'<span class="bad">failed {escape(str(r.get("code") or ""))}</span>'
        )
        rows.append(
            [
                escape(name),
                _num(times.get(name), " s"),
                state,
                _num(r.get("robustness"), " m"),
                link,
            ]
        )
    return "<h2>Replans of the mission file's events</h2>" + _table(
        ["event", "time", "outcome", "robustness", "build"], rows
    )


def _contingencies(b: BuildData) -> str:
    section = b.manifest.get("contingencies")
    if not isinstance(section, Mapping):
        return ""
    rows = []
    for r in section.get("rows", []):
        folder = r.get("folder")
        rows.append(
            [
                escape(r["drone"]),
                str(int(r["before_sortie"])),
                _num(r["time_s"], " s"),
                str(int(r["left_over"])),
                '<span class="ok">yes</span>' if r["absorbed"] else '<span class="bad">no</span>',
                _num(r.get("finish_s"), " s"),
                escape(", ".join(r.get("taken_by", []))),
                escape(str(r["outcome"])),
                _num(r.get("robustness_m"), " m"),
                _link(f"{folder}/manifest.json", b.files, f"{folder}/") if folder else "—",
            ]
        )
    head = (
        f"<h2>Contingencies</h2><p>{escape(str(section.get('method', '')))}; "
        + (
            "every loss absorbed"
            if section.get("all_absorbed")
            else "<b>not every loss absorbed</b>"
        )
        + "</p>"
    )
    return head + _table(
        [
            "drone lost",
            "before sortie",
            "at",
            "left over",
            "absorbed",
            "finish",
            "taken by",
            "outcome",
            "robustness",
            "build",
        ],
        rows,
    )


def _plan_facts(b: BuildData) -> str:
    p = b.manifest["plan"]
    a = b.manifest["solver"]["assignment"]
    return (
        f"<p>makespan {_num(p['makespan'], ' s')}, total distance "
        f"{_num(p['total_distance'], ' m', 1)}, objective {escape(str(p['objective_kind']))}; "
        f"assignment {escape(str(a['status']))} (gap {_num(a['gap'], '', 6)}); horizon "
        f"{_num(b.horizon, ' s')}</p>"
    )


def render_report(b: BuildData, pictures: Mapping[str, bytes]) -> bytes:
    """The page of one build; `pictures` maps file names (`top.svg`, ...) to SVG bytes."""
    m = b.manifest
    event = b.replan_event
    title = f"{m['mission']['name']}: " + (
        f"replan after {event.name} (t = {event.time:g} s)" if event else "build report"
    )
    figures = "".join(
        f'<figure>{inline_svg(svg)}<figcaption class="muted">{escape(name)}</figcaption></figure>'
        for name, svg in pictures.items()
    )
    body = [
        f"<h1>{escape(title)}</h1>",
        f"<p>{_verdict(b)}</p>",
        f'<p class="muted">missionc {escape(str(m["tool"]["version"]))}; mission file '
        f"sha256 <code>{escape(str(m['mission']['source_sha256'])[:16])}…</code>; "
        f"{_link('manifest.json', b.files)}, {_link('trajectory.mcap', b.files)}</p>",
        _this_replan(b),
        "<h2>Plan</h2>",
        _plan_facts(b),
        figures,
        "<h2>Sorties</h2>",
        _sorties(b),
        "<h2>Verdict per clause</h2>",
        _clauses(b),
        _replans(b),
        _contingencies(b),
    ]
    html = (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{escape(title)}</title><style>{CSS}</style></head><body>\n"
        + "\n".join(x for x in body if x)
        + "\n</body></html>\n"
    )
    return html.encode("utf-8")
