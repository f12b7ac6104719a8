"""Decorator nodes, following BehaviorTree.CPP 4.10 ``src/decorators/*.cpp``.

Timers (Timeout, Delay) run on the world's *simulated* clock: a BT.CPP timer
thread that fires between two ticks becomes a check, at the start of a tick,
of whether ``msec`` simulated milliseconds have passed since the timer was
started.  ``DecoratorNode::executeTick`` also resets a completed child; every
decorator here already resets its child when the child completes, so that
step has no effect and is left out.
"""

from __future__ import annotations

from ..errors import TreeError
from ..status import Status
from .base import (
    FAILURE,
    IDLE,
    RUNNING,
    SKIPPED,
    SUCCESS,
    Context,
    DecoratorNode,
    Node,
    Param,
)

_EPS = 1e-9


class Inverter(DecoratorNode):
    """Swaps SUCCESS and FAILURE; RUNNING and SKIPPED pass through."""

    __slots__ = ()
    ID = "Inverter"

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
        raise self._idle_error()

    def _idle_error(self) -> Exception:
        return TreeError(f"[{self.path}]: A children should not return IDLE")


class ForceSuccess(DecoratorNode):
    """A completed child becomes SUCCESS."""

    __slots__ = ()
    ID = "ForceSuccess"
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
    ID = "ForceFailure"
    RESULT = FAILURE


class KeepRunningUntilFailure(DecoratorNode):
    """Child SUCCESS → reset it and return RUNNING; child FAILURE → FAILURE."""

    __slots__ = ()
    ID = "KeepRunningUntilFailure"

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


class Repeat(DecoratorNode):
    """Repeat the child ``num_cycles`` times (-1: forever); yields between cycles."""

    __slots__ = ("count", "num_cycles")
    ID = "Repeat"

    def __init__(self, name: str, path: str, child: Node, num_cycles: Param, line: int = 0) -> None:
        super().__init__(name, path, child, line)
        self.num_cycles = num_cycles
        self.count = 0

    def tick(self) -> Status:
        """One tick (BT.CPP ``RepeatNode::tick``)."""
        num_cycles = self.num_cycles.get(self.path)
        do_loop = self.count < num_cycles or num_cycles == -1
        self.status = RUNNING
        child = self.child
        while do_loop:
            prev = child.status
            st = child.tick()
            if st is SUCCESS:
                self.count += 1
                do_loop = self.count < num_cycles or num_cycles == -1
                self.reset_child()
                if prev is IDLE and do_loop:
                    return RUNNING
            elif st is FAILURE:
                self.count = 0
                self.reset_child()
                self.status = FAILURE
                return FAILURE
            elif st is RUNNING:
                return RUNNING
            elif st is SKIPPED:
                self.reset_child()
                return SKIPPED
            else:
                raise TreeError(f"[{self.path}]: A children should not return IDLE")
        self.count = 0
        self.status = SUCCESS
        return SUCCESS

    def halt(self) -> None:
        """Halt: the count starts again."""
        self.count = 0
        DecoratorNode.halt(self)


class RetryUntilSuccessful(DecoratorNode):
    """Retry a failing child up to ``num_attempts`` times (-1: forever)."""

    __slots__ = ("count", "num_attempts")
    ID = "RetryUntilSuccessful"

    def __init__(
        self, name: str, path: str, child: Node, num_attempts: Param, line: int = 0,
    ) -> None:
        super().__init__(name, path, child, line)
        self.num_attempts = num_attempts
        self.count = 0

    def tick(self) -> Status:
        """One tick (BT.CPP ``RetryNode::tick``)."""
        max_attempts = self.num_attempts.get(self.path)
        do_loop = self.count < max_attempts or max_attempts == -1
        self.status = RUNNING
        child = self.child
        while do_loop:
            prev = child.status
            st = child.tick()
            if st is SUCCESS:
                self.count = 0
                self.reset_child()
                self.status = SUCCESS
                return SUCCESS
            if st is FAILURE:
                self.count += 1
                max_attempts = self.num_attempts.get(self.path)
                do_loop = self.count < max_attempts or max_attempts == -1
                self.reset_child()
                if prev is IDLE and do_loop:
                    return RUNNING
            elif st is RUNNING:
                return RUNNING
            elif st is SKIPPED:
                self.reset_child()
                return SKIPPED
            else:
                raise TreeError(f"[{self.path}]: A children should not return IDLE")
        self.count = 0
        self.status = FAILURE
        return FAILURE

    def halt(self) -> None:
        """Halt: the attempts start again."""
        self.count = 0
        DecoratorNode.halt(self)


class Timeout(DecoratorNode):
    """Halt a child still RUNNING ``msec`` simulated milliseconds after the first tick."""

    __slots__ = ("armed", "ctx", "msec", "start_time", "started")
    ID = "Timeout"

    def __init__(
        self, name: str, path: str, child: Node, msec: Param, ctx: Context, line: int = 0,
    ) -> None:
        super().__init__(name, path, child, line)
        self.msec = msec
        self.ctx = ctx
        self.started = False
        self.armed = False
        self.start_time = 0.0

    def tick(self) -> Status:
        """One tick (BT.CPP ``TimeoutNode::tick`` on the simulated clock)."""
        msec = self.msec.get(self.path)
        now = self.ctx.now()
        if not self.started:
            self.started = True
            self.status = RUNNING
            self.start_time = now
            self.armed = msec > 0
        elif self.armed and (now - self.start_time) * 1000.0 >= msec - _EPS:
            # The timer fired (once) between the previous tick and this one: it halts
            # the child if the child is RUNNING, and this tick returns FAILURE.
            self.armed = False
            if self.child.status is RUNNING:
                self.child.halt()
                self.child.status = IDLE
                self.started = False
                self.status = FAILURE
                return FAILURE
        st = self.child.tick()
        if st is SUCCESS or st is FAILURE:
            self.started = False
            self.armed = False
            self.reset_child()
            self.status = st
        return st

    def halt(self) -> None:
        """Halt: cancel the timer."""
        self.started = False
        self.armed = False
        DecoratorNode.halt(self)


class Delay(DecoratorNode):
    """Return RUNNING for ``delay_msec`` simulated milliseconds, then tick the child."""

    __slots__ = ("ctx", "msec", "start_time", "started")
    ID = "Delay"

    def __init__(
        self, name: str, path: str, child: Node, msec: Param, ctx: Context, line: int = 0,
    ) -> None:
        super().__init__(name, path, child, line)
        self.msec = msec
        self.ctx = ctx
        self.started = False
        self.start_time = 0.0

    def tick(self) -> Status:
        """One tick (BT.CPP ``DelayNode::tick`` on the simulated clock)."""
        msec = self.msec.get(self.path)
        now = self.ctx.now()
        if not self.started:
            # The timer starts; it fires between ticks, at the earliest before the next one.
            self.started = True
            self.status = RUNNING
            self.start_time = now
            return RUNNING
        if (now - self.start_time) * 1000.0 >= msec - _EPS:
            st = self.child.tick()
            if st is SUCCESS or st is FAILURE:
                self.started = False
                self.reset_child()
                self.status = st
            return st
        return RUNNING

    def halt(self) -> None:
        """Halt: cancel the timer."""
        self.started = False
        DecoratorNode.halt(self)


class RunOnce(DecoratorNode):
    """Tick the child until it completes once; afterwards SKIPPED (or the first result)."""

    __slots__ = ("done", "result", "then_skip")
    ID = "RunOnce"

    def __init__(self, name: str, path: str, child: Node, then_skip: Param, line: int = 0) -> None:
        super().__init__(name, path, child, line)
        self.then_skip = then_skip
        self.done = False
        self.result = IDLE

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
    ID = "SubTree"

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
