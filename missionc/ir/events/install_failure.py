"""`install_failure`: the diverter of a target failed to install; the target must be
installed again, by any drone.

Without a time it is noticed at the end of the target's hold (with one, at that time, but
never before the hold ends). Replanned by `missionc.replan.handlers.install_failure`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar, Literal

from missionc.ir.events.fields import FieldReader, FieldWriter
from missionc.ir.span import NO_SPAN, Span


@dataclass(frozen=True, slots=True)
class InstallFailure:
    name: str
    target: str
    time: float | None = None
    """s on the mission clock; None: at the end of the target's hold."""
    span: Span = NO_SPAN
    kind: Literal["install_failure"] = field(default="install_failure", init=False, repr=False)

    SYNTAX: ClassVar[tuple[str, ...]] = ("install_failure <target> [<time>]",)

    @classmethod
    def read(cls, name: str, f: FieldReader, span: Span = NO_SPAN) -> InstallFailure:
        return cls(name, f.ref("target"), f.optional_instant("time"), span)

    def write(self, out: FieldWriter) -> None:
        out.ref("target", self.target)
        out.instant("time", self.time)
