"""The one error a pass raises: a package it needs is not installed.

It lives in a module of its own, below both the pass manager (which checks
every pass of a level before running any) and the passes (which check when
called directly), so that neither imports the other.  Import it from
:mod:`skillc.compiler.passes`.
"""

from __future__ import annotations


class PassUnavailable(RuntimeError):
    """A pass that the requested level runs needs a package that is not installed.

    The optimiser never skips such a pass quietly: ``-O2`` without pyeda is an
    error, not a smaller optimisation.  ``str(error)`` is one line that says
    what to install, or which level to use instead.
    """

    def __init__(self, pass_name: str, level: int, package: str, extra: str) -> None:
        super().__init__(
            f"-O{level} needs {package} for the {pass_name} pass, and {package} is not "
            f"installed: pip install 'skillc[{extra}]', or use -O{level - 1}"
        )
        self.pass_name = pass_name
        self.level = level
        self.package = package
        self.extra = extra
