"""YAML loading that keeps source positions.

Input: mission file text. Output: plain Python data (dicts, lists, scalars) and a map from
each value's path (tuple of keys and indices) to its Span, so that later stages can point
diagnostics at the exact line and column. Duplicate keys are diagnostics, not silent overwrites.

Before anything is built, one pass over the parser's events (iterative, no node is made)
bounds the nesting depth and the number of nodes with aliases expanded
(`limits.MAX_YAML_DEPTH`, `limits.MAX_YAML_NODES`: MC107), so that an alias bomb or a
file nested thousands deep is a diagnostic, not hours of work or a crash. A number that is not
a finite float (`.nan`, `.inf`, an integer of 400 digits) is MC103 where it is written.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import yaml

from missionc.diagnostics import Diagnostic, DiagnosticSink, MissionError
from missionc.ir.span import Span
from missionc.syntax import limits

Path = tuple[str | int, ...]


@dataclass
class SourceMap:
    """Spans of every node by path; `key_spans` hold the span of a mapping key."""

    file: str
    text: str
    spans: dict[Path, Span] = field(default_factory=dict)
    key_spans: dict[Path, Span] = field(default_factory=dict)
    scalar_styles: dict[Path, str | None] = field(default_factory=dict)

    def span(self, path: Path, *, key: bool = False) -> Span:
        """The span of `path`, or of its closest ancestor that has one."""
        table = self.key_spans if key else self.spans
        p = tuple(path)
        while p:
            if p in table:
                return table[p]
            if key and p in self.spans:
                return self.spans[p]
            p = p[:-1]
        return self.spans.get((), Span(self.file, 1, 1))


def _span(file: str, node: yaml.Node) -> Span:
    s, e = node.start_mark, node.end_mark
    return Span(file, s.line + 1, s.column + 1, e.line + 1, e.column + 1)


_SCALAR_LOADER = yaml.SafeLoader("")

_LOADER: type[yaml.SafeLoader] = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""libyaml's parser when PyYAML has it (ten times faster, same marks), else PyYAML's own."""

_NODE_EVENTS = (yaml.ScalarEvent, yaml.AliasEvent)
_START_EVENTS = (yaml.SequenceStartEvent, yaml.MappingStartEvent)
_END_EVENTS = (yaml.SequenceEndEvent, yaml.MappingEndEvent)


def _too_big(file: str, mark: Any, message: str, hint: str) -> MissionError:
    line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
    return MissionError([Diagnostic("MC107", message, Span(file, line, col), hint)])


_DEPTH_HINT = (
    "a mission file nests a few levels deep: look for unclosed brackets or an alias that "
    "names a whole section"
)


def _bound_structure(text: str, file: str) -> None:
    """MC107 when the document nests deeper than `MAX_YAML_DEPTH` or holds more than
    `MAX_YAML_NODES` nodes with its aliases expanded; one pass over the events."""
    try:
        _bound_events(text, file)
    except yaml.MarkedYAMLError as exc:
        if "nesting depth" not in str(exc.problem):  # libyaml's own bound, scanning ahead
            raise
        raise _too_big(
            file,
            exc.problem_mark,
            f"the file nests lists and mappings more than {limits.MAX_YAML_DEPTH} deep",
            _DEPTH_HINT,
        ) from None


def _bound_events(text: str, file: str) -> None:
    count = 0
    stack: list[list[Any]] = []  # per open collection: [count at start, anchor, reach, depth]
    sizes: dict[str, tuple[int, int]] = {}  # per anchor: (nodes, levels) of what it names
    for ev in yaml.parse(text, Loader=_LOADER):
        if isinstance(ev, _START_EVENTS):
            depth = len(stack) + 1
            stack.append([count, ev.anchor, depth, depth])
            count += 1
            reach = depth
        elif isinstance(ev, _NODE_EVENTS):
            nodes, levels = (
                sizes.get(ev.anchor or "", (1, 0)) if isinstance(ev, yaml.AliasEvent) else (1, 0)
            )
            if isinstance(ev, yaml.ScalarEvent) and ev.anchor:
                sizes[ev.anchor] = (1, 0)
            count += nodes
            reach = len(stack) + levels
            if stack:
                stack[-1][2] = max(stack[-1][2], reach)
        elif isinstance(ev, _END_EVENTS):
            start, anchor, reach, depth = stack.pop()
            if stack:
                stack[-1][2] = max(stack[-1][2], reach)
            if anchor:
                sizes[anchor] = (count - start, reach - depth + 1)
            continue
        else:
            continue
        if reach > limits.MAX_YAML_DEPTH:
            raise _too_big(
                file,
                ev.start_mark,
                f"the file nests lists and mappings more than {limits.MAX_YAML_DEPTH} deep "
                "(aliases expanded)",
                _DEPTH_HINT,
            )
        if count > limits.MAX_YAML_NODES:
            raise _too_big(
                file,
                ev.start_mark,
                f"the file holds more than {limits.MAX_YAML_NODES} values (aliases expanded)",
                "aliases (`*name`) repeat what their anchor names: nested, they multiply; "
                "write the values out, or split the mission",
            )


def _cut(text: str, width: int = 24) -> str:
    return text if len(text) <= width else f"{text[: width - 1]}… ({len(text)} characters)"


_TIMESTAMP = "tag:yaml.org,2002:timestamp"


def _scalar(node: yaml.ScalarNode) -> Any:
    """A scalar's value; a YAML timestamp stays its text (`timing.start` is checked and read
    by the checker, with its UTC offset)."""
    if node.tag == _TIMESTAMP:
        return node.value
    return _SCALAR_LOADER.construct_object(node, deep=True)


def load_yaml(text: str, file: str) -> tuple[Any, SourceMap]:
    """Parse YAML text into data and a SourceMap; raise MissionError(MC101/MC106) on failure."""
    smap = SourceMap(file, text)
    sink = DiagnosticSink()
    try:
        _bound_structure(text, file)
        root = yaml.compose(text, Loader=_LOADER)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        problem = exc.problem or exc.context or "invalid YAML"
        sink.error(
            "MC101",
            f"YAML syntax error: {problem}",
            Span(file, line, col, line, col + 1),
            hint="check indentation, colons and brackets on this line or the one before",
        )
        raise MissionError(sink.items) from None
    except yaml.YAMLError as exc:
        sink.error("MC101", f"YAML syntax error: {exc}", Span(file, 1, 1))
        raise MissionError(sink.items) from None
    if root is None:
        sink.error(
            "MC102",
            "the mission file is empty",
            Span(file, 1, 1),
            hint="start with `mission: <name>`; see schemas/mission.schema.json",
        )
        raise MissionError(sink.items)

    def build(node: yaml.Node, path: Path) -> Any:
        smap.spans[path] = _span(file, node)
        if isinstance(node, yaml.MappingNode):
            out: dict[str, Any] = {}
            for knode, vnode in node.value:
                if not isinstance(knode, yaml.ScalarNode):
                    sink.error("MC102", "mapping keys must be plain names", _span(file, knode))
                    continue
                key = str(knode.value)
                if key == "<<":
                    sink.error(
                        "MC102",
                        "YAML merge keys are not supported",
                        _span(file, knode),
                        hint="write the fields out explicitly",
                    )
                    continue
                if key in out:
                    first = smap.key_spans[(*path, key)]
                    sink.error(
                        "MC106",
                        f"duplicate key `{key}`",
                        _span(file, knode),
                        hint=f"`{key}` is already set at line {first.line}",
                    )
                    continue
                smap.key_spans[(*path, key)] = _span(file, knode)
                out[key] = build(vnode, (*path, key))
            return out
        if isinstance(node, yaml.SequenceNode):
            return [build(v, (*path, i)) for i, v in enumerate(node.value)]
        assert isinstance(node, yaml.ScalarNode)
        smap.scalar_styles[path] = node.style
        try:
            value = _scalar(node)
        except (yaml.YAMLError, ValueError, OverflowError) as exc:
            sink.error("MC101", f"cannot read value {_cut(node.value)!r}: {exc}", _span(file, node))
            return None
        except (LookupError, TypeError):  # PyYAML's constructors on a tag they cannot read
            tag = node.tag.replace("tag:yaml.org,2002:", "!!")
            sink.error(
                "MC101", f"cannot read value {_cut(node.value)!r} as {tag}", _span(file, node)
            )
            return None
        if limits.beyond_float(value):
            sink.error(
                "MC103",
                f"`{_cut(node.value)}` is not a finite number",
                _span(file, node),
                hint="numbers must be finite and within the float range (about 1.8e308); "
                "NaN and infinity are not values of a mission",
            )
            return None
        return value

    data = build(root, ())
    sink.check()
    return data, smap


def locate_in_scalar(smap: SourceMap, path: Path, value: str) -> Callable[[int, int], Span]:
    """A `locate(start, end) -> Span` function for text inside the scalar at `path`.

    Exact for plain and quoted one-line scalars and for literal block scalars (`|`);
    other styles map to the scalar's first line."""
    base = smap.span(path)
    style = smap.scalar_styles.get(path)
    raw_lines = smap.text.splitlines()

    def locate(start: int, end: int) -> Span:
        if style in (None, "'", '"'):
            shift = 0 if style is None else 1
            col = base.column + shift + start
            return Span(base.file, base.line, col, base.line, col + max(1, end - start))
        if style == "|":
            before = value[:start]
            row = before.count("\n")
            col0 = start - (before.rfind("\n") + 1)
            line_no = base.line + 1 + row
            indent = 0
            if line_no - 1 < len(raw_lines):
                line = raw_lines[line_no - 1]
                indent = len(line) - len(line.lstrip(" "))
            col = indent + col0 + 1
            return Span(base.file, line_no, col, line_no, col + max(1, end - start))
        return base

    return locate
