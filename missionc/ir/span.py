"""Source locations carried by every IR node that came from a mission file."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True, order=True)
class Span:
    """A region of a source file: 1-based line and column, end exclusive."""

    file: str
    line: int
    column: int
    end_line: int = 0
    end_column: int = 0

    def __post_init__(self) -> None:
        if self.line < 1 or self.column < 1:
            raise ValueError(f"span positions are 1-based: {self.line}:{self.column}")

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"

    def offset(self, chars: int) -> Span:
        """The span moved `chars` columns to the right on the same line."""
        return Span(self.file, self.line, self.column + chars, self.line, self.column + chars + 1)


NO_SPAN = Span("<generated>", 1, 1)
