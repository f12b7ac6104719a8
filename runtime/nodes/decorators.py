"""Decorator nodes, following BehaviorTree.CPP 4.10 ``src/decorators/*.cpp``.

Timers (Timeout, Delay) run on the world's *simulated* clock (:class:`SimTimer`):
a BT.CPP timer thread that fires between two ticks becomes a check, at the
start of a tick, of whether ``msec`` simulated milliseconds have passed since
the timer was started.  ``DecoratorNode::executeTick`` also resets a completed
child; every decorator here already resets its child when the child completes,
so that step has no effect and is left out.
"""

from __future__ import annotations

from typing import Any, ClassVar

from ...compiler.btcpp.nodes import BUILTIN_NODES, SUBTREE
from ..status import Status
from .base import (
    FAILURE,
    IDLE,
    RUNNING,
    SKIPPED,
    SUCCESS,
    BuildArgs,
    Context,
    DecoratorNode,
    Node,
    Param,
    SimTimer,
)


class Inverter(DecoratorNode):
    """Swaps SUCCESS and FAILURE; RUNNING and SKIPPED pass through."""

    __slots__ = ()
    SPEC = BUILTIN_NODES["Inverter"]

    def tick(self) -> Status:
        """One tick."""
        self.status = RUNNING
        child = self.child
        st = child.tick()
        if st is SUCCESS:
            if child.status is RUNNING:
                child.halt()
            child.status = IDLE
            self.status = FAILURE
            return FAILURE
        if st is FAILURE:
            if child.status is RUNNING:
                child.halt()
            child.status = IDLE
            self.status = SUCCESS
            return SUCCESS
        if st is RUNNING:
            return RUNNING
        if st is SKIPPED:
            return SKIPPED
        raise self.idle_child_error()


class ForceSuccess(DecoratorNode):
    """A completed child becomes SUCCESS."""

    __slots__ = ()
    SPEC = BUILTIN_NODES["ForceSuccess"]
    RESULT = SUCCESS

    def tick(self) -> Status:
        """One tick."""
        self.status = RUNNING
        st = self.child.tick()
        if st is SUCCESS or st is FAILURE:
            self.reset_child()
            result = self.RESULT
            self.status = result
            return result
        return st  # RUNNING or SKIPPED


class ForceFailure(ForceSuccess):
    """A completed child becomes FAILURE."""

    __slots__ = ()
    SPEC = BUILTIN_NODES["ForceFailure"]
    RESULT = FAILURE


class KeepRunningUntilFailure(DecoratorNode):
    """Child SUCCESS → reset it and return RUNNING; child FAILURE → FAILURE."""

    __slots__ = ()
    SPEC = BUILTIN_NODES["KeepRunningUntilFailure"]

    def tick(self) -> Status:
        """One tick (a SKIPPED child leaves it RUNNING, as in BT.CPP)."""
        self.status = RUNNING
        st = self.child.tick()
        if st is FAILURE:
            self.reset_child()
            self.status = FAILURE
            return FAILURE
        if st is SUCCESS:
            self.reset_child()
        return RUNNING


class _Loop(DecoratorNode):
    """The one tick loop of Repeat and RetryUntilSuccessful (BT.CPP writes it twice).

    A child that returns ``AGAIN`` counts one cycle and is ticked again, until
    ``limit`` cycles (-1: forever), yielding between cycles; the other
    completed status ends the loop with it.  After the last cycle the node
    returns ``AGAIN``.
    """

    __slots__ = ("count", "limit")
    AGAIN: ClassVar[Status]
    REREAD: ClassVar[bool] = False
    """Read the limit again after each cycle (BT.CPP's RetryNode does, "in case it changed")."""
    PORT: ClassVar[str]

    def __init__(self, name: str, path: str, child: Node, limit: Param, line: int = 0) -> None:
        super().__init__(name, path, child, line)
        self.limit = limit
        self.count = 0

    @classmethod
    def build(cls, a: BuildArgs, **options: Any) -> Node:
        """Make the node with its count port."""
        return cls(a.name, a.path, a.children[0], a.params[cls.PORT], a.line, **options)

    def tick(self) -> Status:
        """One tick (BT.CPP ``RepeatNode::tick``, ``RetryNode::tick``)."""
        limit = self.limit.get(self.path)
        do_loop = self.count < limit or limit == -1
        self.status = RUNNING
        child = self.child
        again = self.AGAIN
        while do_loop:
            prev = child.status
            st = child.tick()
            if st is again:
                self.count += 1
                if self.REREAD:
                    limit = self.limit.get(self.path)
                do_loop = self.count < limit or limit == -1
                self.reset_child()
                if prev is IDLE and do_loop:
                    return RUNNING
            elif st is RUNNING:
                return RUNNING
            elif st is SKIPPED:
                self.reset_child()
                return SKIPPED
            elif st is IDLE:
                raise self.idle_child_error()
            else:  # the other completed status ends the loop
                self.count = 0
                self.reset_child()
                self.status = st
                return st
        self.count = 0
        self.status = again
        return again

    def halt(self) -> None:
        """Halt: the count starts again."""
        self.count = 0
        DecoratorNode.halt(self)


class Repeat(_Loop):
    """Repeat a succeeding child ``num_cycles`` times (-1: forever); FAILURE ends it."""

    __slots__ = ()
    SPEC = BUILTIN_NODES["Repeat"]
    PORT = "num_cycles"
    AGAIN = SUCCESS


class RetryUntilSuccessful(_Loop):
    """Retry a failing child up to ``num_attempts`` times (-1: forever); SUCCESS ends it."""

    __slots__ = ()
    SPEC = BUILTIN_NODES["RetryUntilSuccessful"]
    PORT = "num_attempts"
    AGAIN = FAILURE
    REREAD = True


class _Timed(DecoratorNode):
    """A decorator with a timer started at its first tick (Timeout, Delay)."""

    __slots__ = ("msec", "started", "timer")
    PORT: ClassVar[str]

    def __init__(
        self, name: str, path: str, child: Node, msec: Param, ctx: Context, line: int = 0,
    ) -> None:
        super().__init__(name, path, child, line)
        self.msec = msec
        self.timer = SimTimer(ctx.now)
        self.started = False

    @classmethod
    def build(cls, a: BuildArgs, **options: Any) -> Node:
        """Make the node with its duration port and the run's clock."""
        return cls(a.name, a.path, a.children[0], a.params[cls.PORT], a.ctx, a.line, **options)

    def _start(self) -> None:
        self.started = True
        self.status = RUNNING
        self.timer.start()

    def _tick_child(self) -> Status:
        """Tick the child; when it completes, the timer is off and this node takes its status."""
        st = self.child.tick()
        if st is SUCCESS or st is FAILURE:
            self.started = False
            self.reset_child()
            self.status = st
        return st

    def halt(self) -> None:
        """Halt: cancel the timer."""
        self.started = False
        DecoratorNode.halt(self)


class Timeout(_Timed):
    """Halt a child still RUNNING ``msec`` simulated milliseconds after the first tick."""

    __slots__ = ("armed",)
    SPEC = BUILTIN_NODES["Timeout"]
    PORT = "msec"

    def __init__(
        self, name: str, path: str, child: Node, msec: Param, ctx: Context, line: int = 0,
    ) -> None:
        super().__init__(name, path, child, msec, ctx, line)
        self.armed = False

    def tick(self) -> Status:
        """One tick (BT.CPP ``TimeoutNode::tick`` on the simulated clock)."""
        msec = self.msec.get(self.path)
        if not self.started:
            self._start()
            self.armed = msec > 0
        elif self.armed and self.timer.fired(msec):
            # The timer fired (once) between the previous tick and this one: it halts
            # the child if the child is RUNNING, and this tick returns FAILURE.
            self.armed = False
            if self.child.status is RUNNING:
                self.child.halt()
                self.child.status = IDLE
                self.started = False
                self.status = FAILURE
                return FAILURE
        st = self._tick_child()
        if st is SUCCESS or st is FAILURE:
            self.armed = False
        return st

    def halt(self) -> None:
        """Halt: cancel the timer."""
        self.armed = False
        _Timed.halt(self)


class Delay(_Timed):
    """Return RUNNING for ``delay_msec`` simulated milliseconds, then tick the child."""

    __slots__ = ()
    SPEC = BUILTIN_NODES["Delay"]
    PORT = "delay_msec"

    def tick(self) -> Status:
        """One tick (BT.CPP ``DelayNode::tick`` on the simulated clock)."""
        msec = self.msec.get(self.path)
        if not self.started:
            # The timer starts; it fires between ticks, at the earliest before the next one.
            self._start()
            return RUNNING
        if self.timer.fired(msec):
            return self._tick_child()
        return RUNNING


class RunOnce(DecoratorNode):
    """Tick the child until it completes once; afterwards SKIPPED (or the first result)."""

    __slots__ = ("done", "result", "then_skip")
    SPEC = BUILTIN_NODES["RunOnce"]

    def __init__(self, name: str, path: str, child: Node, then_skip: Param, line: int = 0) -> None:
        super().__init__(name, path, child, line)
        self.then_skip = then_skip
        self.done = False
        self.result = IDLE

    @classmethod
    def build(cls, a: BuildArgs, **options: Any) -> Node:
        """Make the node with its ``then_skip`` port."""
        return cls(a.name, a.path, a.children[0], a.params["then_skip"], a.line, **options)

    def tick(self) -> Status:
        """One tick (BT.CPP ``RunOnceNode::tick``)."""
        skip = self.then_skip.get(self.path)
        if self.done:
            if skip:
                return SKIPPED
            self.status = self.result
            return self.result
        self.status = RUNNING
        st = self.child.tick()
        if st is SUCCESS or st is FAILURE:
            self.done = True
            self.result = st
            self.reset_child()
            self.status = st
        return st


class SubTree(DecoratorNode):
    """A ``<SubTree>`` instance: its child is the root of the called tree."""

    __slots__ = ("blackboard", "tree_id")
    ID = SUBTREE

    def __init__(
        self, name: str, path: str, child: Node, tree_id: str, blackboard: object, line: int = 0,
    ) -> None:
        super().__init__(name, path, child, line)
        self.tree_id = tree_id
        self.blackboard = blackboard

    def tick(self) -> Status:
        """One tick: the child's status, resetting the child when it completes."""
        if self.status is IDLE:
            self.status = RUNNING
        child = self.child
        st = child.tick()
        if st is SUCCESS or st is FAILURE:
            if child.status is RUNNING:
                child.halt()
            child.status = IDLE
            self.status = st
        elif st is RUNNING:
            self.status = RUNNING
        return st
