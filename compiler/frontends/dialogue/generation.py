"""NL2BT Algorithm 1 (BT-Generation), producing IR instead of XML.

The paper appends XML elements to the tree being taught; here every element
is an IR statement and the XML comes from the compiler's back end.  The
mapping, line by line:

* *teach new skill* (lines 11–24): a new skill frame is pushed on the
  stack; its call is added to the enclosing frame (the one on top of the
  stack, else the main sequence) — so teaching ``assemble the SIM card`` may
  start teaching ``transfer`` inside it;
* *call existing skill* (lines 25–31): the call is added to the frame on top
  of the stack, else to the main sequence;
* *complete teaching* (lines 32–33): the top frame is popped and becomes an
  ``ir.Skill``.

**Parameter generalisation** (the paper's ``SetBlackboard`` entries, lines
15 and 41): each slot value of the teaching call becomes a parameter of the
new skill (``object``, ``destination``, ``direction``), and every argument
of a step that equals one of those values is replaced by the parameter.  The
back end lowers parameters to SubTree ports (``<SubTree ID="transfer"
object="sim_card" destination="phone"/>`` and ``{object}`` inside), so
``transfer the SIM card to the phone`` runs the steps taught for the FFC
with the new values — Eq. (2) of the paper.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field

from ... import ir


@dataclass
class Frame:
    """A skill being taught: the open entry of the BT-Generation stack."""

    name: str
    phrase: str
    """How the teacher called it (for replies)."""
    params: tuple[ir.Param, ...]
    bindings: dict[str, str]
    """Teaching-call value → parameter name (first parameter wins for a repeated value)."""
    origin: ir.Origin
    body: list[ir.Stmt] = field(default_factory=list)
    ok: bool = True
    """False once a step executed while teaching it failed."""
    symbols: list[str] = field(default_factory=list)
    """World symbols the executed steps used, in order (for the task's goal)."""


@dataclass
class BTGeneration:
    """The stack of skills being taught and NL2BT's main sequence."""

    stack: list[Frame] = field(default_factory=list)
    main: list[ir.Call] = field(default_factory=list)
    """Top-level calls of the session (NL2BT's ``MainBT`` sequence)."""

    @property
    def depth(self) -> int:
        """How many skills are being taught."""
        return len(self.stack)

    def teaching(self) -> list[str]:
        """Names of the skills being taught, outermost first."""
        return [f.name for f in self.stack]

    def top(self) -> Frame | None:
        """The frame steps go to, or None at the top level."""
        return self.stack[-1] if self.stack else None

    def add_call(self, call: ir.Call) -> ir.Call:
        """Algorithm 1 ``AddElement``: the call, generalised, goes to the top frame (else main)."""
        frame = self.top()
        if frame is None:
            self.main.append(call)
            return call
        general = generalise(call, frame.bindings)
        frame.body.append(general)
        return general

    def learn(
        self,
        name: str,
        phrase: str,
        params: Sequence[tuple[ir.Param, str]],
        origin: ir.Origin,
    ) -> ir.Call:
        """Start teaching ``name``: add its call to the enclosing frame and push a new frame.

        ``params`` pairs each new parameter with its value in the teaching call.
        Returns the call added (with the enclosing frame's generalisation).
        """
        call = ir.Call(name, tuple(ir.Arg(ir.Name(v)) for _, v in params), origin=origin)
        added = self.add_call(call)
        bindings: dict[str, str] = {}
        for param, value in params:
            bindings.setdefault(value, param.name)
        self.stack.append(Frame(name, phrase, tuple(p for p, _ in params), bindings, origin))
        return added

    def complete(self, description: str | None = None) -> tuple[Frame, ir.Skill | None]:
        """Pop the top frame; its skill (None when nothing was taught in it).

        A skill taught at the top level without parameters is a ``task`` (an
        entry point); every other one is a ``skill``.
        """
        frame = self.stack.pop()
        if not frame.body:
            self._drop_call(frame)
            return frame, None
        skill = ir.Skill(
            frame.name,
            frame.params,
            tuple(frame.body),
            description=description,
            is_task=not self.stack and not frame.params,
            origin=frame.origin,
        )
        parent = self.top()
        if parent is not None:
            parent.ok = parent.ok and frame.ok
            parent.symbols.extend(frame.symbols)
        return frame, skill

    def abandon(self) -> Frame:
        """Pop the top frame without keeping a skill (its call is removed from the parent)."""
        frame = self.stack.pop()
        self._drop_call(frame)
        return frame

    def _drop_call(self, frame: Frame) -> None:
        parent = self.top()
        body: list[ir.Stmt] | list[ir.Call] = parent.body if parent is not None else self.main
        for i in range(len(body) - 1, -1, -1):
            stmt = body[i]
            if isinstance(stmt, ir.Call) and stmt.name == frame.name:
                del body[i]
                break

    def record(self, ok: bool, symbols: Sequence[str]) -> None:
        """Note an executed step's outcome in the frame being taught."""
        frame = self.top()
        if frame is not None:
            frame.ok = frame.ok and ok
            frame.symbols.extend(symbols)


def generalise(call: ir.Call, bindings: dict[str, str]) -> ir.Call:
    """``call`` with each argument that equals a teaching-call value replaced by its parameter."""
    if not bindings:
        return call
    changed = False
    args: list[ir.Arg] = []
    for arg in call.args:
        value = arg.value
        if isinstance(value, ir.Name) and value.id in bindings:
            args.append(dataclasses.replace(arg, value=ir.Name(bindings[value.id])))
            changed = True
        else:
            args.append(arg)
    return dataclasses.replace(call, args=tuple(args)) if changed else call
