"""Exceptions of the safedoor runtime."""
from __future__ import annotations


class DeploymentError(ValueError):
    """A deployment file (or an override) has problems; ``problems`` lists each as "file:line: element: message"."""

    def __init__(self, problems: list[str]):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))
