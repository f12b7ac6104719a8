"""NL2BT processing stage II: the parser's intent and slots, checked against the library.

Stage I (the NLU) gives a preliminary intent — ``instruction``,
``completion``, ``affirm``, ``deny`` or ``unknown`` — and slots (``skill``,
``object``, ``destination``, ``direction``) as the user wrote them.  Stage II
looks the skill up and gives the final intent of NL2BT Fig. 8:

* **Call Skill** — a primitive (``move to the FFC`` → ``MoveTo(ffc)``) or a
  skill of the library, with the slot values bound to its parameters;
* **Learn Skill** — a skill the library does not have: start teaching it;
* **Confirm Synonym** — an unknown skill name that the synonym module finds
  close to a library skill: ask before reusing it.  Only candidates with the
  instruction's slot signature are scored (a part-specific task is never
  offered a generic skill); a calibrated module (one with ``certain``) whose
  probability is above its asking band is taken without asking (a CALL with
  the alias);
* **Completion** — the teacher says the skill being taught is complete;
* **Answer** — yes or no (to a Confirm Synonym question);
* **UNK** — anything else.

Naming rule (deterministic): the identifier of a skill is its ``skill``
slot, normalised (lower case, articles dropped, words joined by ``_``:
``move over to`` → ``move_over_to``).  A skill taught *at the top level*
by an instruction whose only argument is an object (no destination, no
direction) is a *part-specific task*: the object's world symbol joins the
name (``assemble the SIM card`` → ``assemble_sim_card``, ``assemble the
flexible flat cable`` → ``assemble_ffc``) and it has no parameters — each
NL2BT task is its own skill.  Every other skill is *generic*: its
parameters are the slots of the teaching call (``transfer the FFC to the
platform`` → ``transfer(object, destination)``; ``pick up the FFC`` taught
inside another skill → ``pick_up(object)``).  A call tries the
part-specific name first, then the generic one.  A name that is a keyword
of the skill language or already names a leaf, symbol or enum gets a
``_skill`` suffix.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Protocol

from ... import ir
from ...keywords import KEYWORDS
from ...typecheck import Scope
from .language import Language

SLOT_ORDER = ("object", "destination", "direction")
"""The argument slots, in the order a generic skill takes them as parameters."""


class ParseLike(Protocol):
    """What stage II reads from a stage-I parse (``skillc.compiler.frontends.nlu.Parse``)."""

    @property
    def text(self) -> str: ...

    @property
    def intent(self) -> str: ...

    @property
    def slots(self) -> Mapping[str, str]: ...


class SynonymMatcher(Protocol):
    """The synonym module (``skillc.compiler.frontends.nlu.SynonymModel``)."""

    def scores(self, text: str, span: str, candidates: Iterable[str]) -> dict[str, float]: ...

    def match(self, text: str, span: str, candidates: Iterable[str]) -> str | None: ...


class LibraryView(Protocol):
    """What stage II reads from the library of taught skills.

    The teaching application's store (``skillc.compiler.apps.teach.library.SkillLibrary``)
    implements it; stage II only reads, so it depends on this view, not on the store.
    """

    @property
    def scope(self) -> Scope:
        """The checked scope of the library (leaves, symbols, enums, skills)."""
        ...

    def definition(self, name: str) -> ir.Primitive | ir.Skill | None:
        """The primitive or skill called ``name`` (an alias resolved), else None."""
        ...

    def names(self) -> set[str]:
        """Every name the library defines."""
        ...

    def taught(self) -> list[ir.Skill]:
        """The skills taught so far, in order."""
        ...

    def aliases(self) -> list[ir.Alias]:
        """The aliases taught so far, in order."""
        ...


class Act(enum.Enum):
    """The final intent I' of stage II."""

    LEARN = "learn skill"
    CALL = "call skill"
    CONFIRM = "confirm synonym"
    COMPLETION = "completion"
    ANSWER = "answer"
    UNK = "unknown"


@dataclass(frozen=True)
class Instruction:
    """A skill instruction with its slots resolved to world symbols."""

    text: str
    phrase: str
    """The skill as the user wrote it, for replies (``assemble the SIM card``)."""
    span: str
    """The ``skill`` slot as written (a substring of ``text``; the synonym module's span)."""
    verb: str
    """The identifier of the skill slot (``transfer``, ``assemble``)."""
    args: tuple[tuple[str, str], ...]
    """(slot, world symbol or direction), in :data:`SLOT_ORDER`."""
    primitive: ir.Call | None = None
    """The primitive the instruction names, if any."""

    @property
    def specific(self) -> bool:
        """True for an object-only instruction: the object joins the skill's name."""
        return len(self.args) == 1 and self.args[0][0] == "object"

    @property
    def specific_name(self) -> str:
        """``verb_object`` (only meaningful when :attr:`specific`)."""
        return f"{self.verb}_{self.args[0][1]}" if self.args else self.verb

    def display(self, learn_args: tuple[tuple[str, str], ...]) -> str:
        """How replies name the skill this instruction teaches: with its object when the
        object is part of the name (``assemble the SIM card``), else the verb (``pick up``)."""
        return self.phrase if learn_args != self.args or not self.span else self.span

    def learn_name(self, top_level: bool) -> str:
        """The identifier a new skill taught by this instruction gets (before collisions)."""
        return self.specific_name if self.specific and top_level else self.verb

    def learn_args(self, top_level: bool) -> tuple[tuple[str, str], ...]:
        """The slots that become parameters of a skill taught by this instruction."""
        return () if self.specific and top_level else self.args


@dataclass(frozen=True)
class PendingSynonym:
    """A Confirm Synonym question waiting for yes or no."""

    instruction: Instruction
    candidate: str
    """The library definition proposed."""
    candidate_phrase: str
    alias: str
    """The alias stored on yes."""
    call: ir.Call
    """The call of the candidate that runs on yes."""
    learn_name: str
    learn_args: tuple[tuple[str, str], ...]


@dataclass(frozen=True)
class Decision:
    """Stage II's answer for one utterance: the final intent, the reply and what to do."""

    act: Act
    reply: str
    instruction: Instruction | None = None
    call: ir.Call | None = None
    """CALL: the call to run and to add to the skill being taught."""
    learn_name: str | None = None
    """LEARN: the new skill's identifier."""
    learn_args: tuple[tuple[str, str], ...] = ()
    """LEARN: (slot, value) of each parameter of the new skill, in order."""
    pending: PendingSynonym | None = None
    """CONFIRM: the question asked; CALL/LEARN after an answer: the question answered."""
    alias: ir.Alias | None = None
    """CALL after yes: the alias to store."""
    complete: int = 0
    """COMPLETION: how many skills of the teaching stack are complete (top first)."""
    note: str | None = None
    """Why an utterance was not understood (shown after the UNK reply)."""


# --------------------------------------------------------------------------- resolving slots


class _Unresolved(Exception):
    pass


def resolve_instruction(parse: ParseLike, lang: Language) -> Instruction:
    """Map a parse's slots to world symbols and recognise primitives (raises ValueError)."""
    try:
        return _resolve(parse, lang)
    except _Unresolved as exc:
        raise ValueError(str(exc)) from None


def _resolve(parse: ParseLike, lang: Language) -> Instruction:
    slots = dict(parse.slots)
    text = parse.text
    span = slots.get("skill", "").strip()
    extra_words: list[str] = []
    args: dict[str, str] = {}
    if "object" in slots:
        sym = lang.symbol(slots["object"])
        if sym is None:
            extra_words.append(lang.normalise(slots["object"]))
        else:
            args["object"] = sym
    if "destination" in slots:
        sym = lang.symbol(slots["destination"])
        if sym is None:
            raise _Unresolved(f"I don't know the place {slots['destination']!r}")
        args["destination"] = sym
    if "direction" in slots:
        direction = lang.direction(slots["direction"])
        if direction is None:
            raise _Unresolved(f"I don't know the direction {slots['direction']!r}")
        args["direction"] = direction
    ordered = tuple((k, args[k]) for k in SLOT_ORDER if k in args)
    verb_phrase = lang.normalise(span)
    primitive = _canonical(lang, span, slots, args) if not extra_words else None
    if primitive is None:
        primitive = _primitive(lang, verb_phrase, extra_words, ordered, lang.normalise(text))
    if primitive is not None:
        name = lang.primitives.names.get(primitive.name, primitive.name)
        return Instruction(
            text, span or name, span, lang.to_identifier(span or name), ordered, primitive
        )
    if not span:
        raise _Unresolved("I found no skill in that")
    if extra_words:
        raise _Unresolved(f"I don't know the part {slots['object']!r}")
    phrase = span
    if len(ordered) == 1 and ordered[0][0] == "object":
        phrase = f"{span} {slots['object'].strip()}"
    return Instruction(text, phrase, span, lang.to_identifier(span), ordered, None)


def _canonical(
    lang: Language, span: str, slots: Mapping[str, str], args: Mapping[str, str]
) -> ir.Call | None:
    """The primitive the NLU's ``canonical_skill`` sees in the phrase (``transfer`` is ignored:
    it is not a primitive, and the synonym module decides whether a carrying verb means it)."""
    if lang.canonical is None or not span:
        return None
    name = lang.canonical(span, slots)
    if name in ("OpenPump", "ClosePump") and not args:
        return ir.Call(name)
    if name == "MoveTo" and set(args) == {"destination"}:
        return ir.Call("MoveTo", (ir.Arg(ir.Name(args["destination"])),))
    if name == "Move" and "direction" in args and "destination" not in args:
        return ir.Call("Move", (ir.Arg(ir.Name(args["direction"])),))
    return None


def _primitive(
    lang: Language,
    verb: str,
    extra_words: list[str],
    args: tuple[tuple[str, str], ...],
    whole: str,
) -> ir.Call | None:
    prims = lang.primitives
    command = " ".join([verb, *extra_words]).strip()
    for phrase in (command, verb) if not args else (command,):
        if phrase in prims.fixed:
            return ir.Call(prims.fixed[phrase])
    if not verb and not args and whole in prims.fixed:
        return ir.Call(prims.fixed[whole])
    if extra_words:
        return None
    kinds = [k for k, _ in args]
    if verb in prims.move_to and len(args) == 1 and kinds[0] in ("object", "destination"):
        return ir.Call("MoveTo", (ir.Arg(ir.Name(args[0][1])),))
    if verb in prims.move and kinds == ["direction"]:
        return ir.Call("Move", (ir.Arg(ir.Name(args[0][1])),))
    return None


# --------------------------------------------------------------------------- binding


def bind(
    defn: ir.Primitive | ir.Skill,
    args: Sequence[tuple[str, str]],
    symbol_kind: Mapping[str, str],
    name: str | None = None,
) -> ir.Call | None:
    """A call of ``defn`` with the slot values bound to its parameters, or None if they don't fit.

    A parameter takes the slot of its own name (``object``, ``destination``,
    ``direction``), else the first unused slot its type accepts (``Direction``:
    a direction; ``Object``: an object; ``Location``: a destination, else an
    object).  Every slot must be used and every parameter without a default
    bound.  Arguments are positional until a defaulted parameter is left out.
    """
    unused = dict(args)
    out: list[ir.Arg] = []
    keyword = False
    for param in defn.params:
        by_name = param.name in unused and _fits(param, unused[param.name], symbol_kind)
        slot = param.name if by_name else _slot_for(param, unused, symbol_kind)
        if slot is None:
            if param.default is None:
                return None
            keyword = True
            continue
        value = unused.pop(slot)
        out.append(ir.Arg(ir.Name(value), param.name if keyword else None))
    if unused:
        return None
    return ir.Call(name or defn.name, tuple(out))


def _slot_for(
    param: ir.Param, unused: Mapping[str, str], symbol_kind: Mapping[str, str]
) -> str | None:
    kind = param.type.name
    order: tuple[str, ...]
    if kind == "Object":
        order = ("object",)
    elif kind == "Location":
        order = ("destination", "object")
    elif kind == "Bool" or kind == "Int" or kind == "Float" or kind == "String":
        return None
    else:  # an enum: the direction slot
        order = ("direction",)
    for slot in order:
        if slot in unused and _fits(param, unused[slot], symbol_kind):
            return slot
    return None


def _fits(param: ir.Param, value: str, symbol_kind: Mapping[str, str]) -> bool:
    """Whether a slot value (a world symbol or a direction) can be this parameter's argument."""
    kind = param.type.name
    if kind == "Object":
        return symbol_kind.get(value) == "object"
    if kind == "Location":
        return value in symbol_kind
    if kind in ("Bool", "Int", "Float", "String"):
        return False
    return value not in symbol_kind  # an enum member (the type checker has the last word)


# --------------------------------------------------------------------------- stage II


@dataclass
class Context:
    """What stage II needs besides the parse."""

    lang: Language
    library: LibraryView
    teaching: Sequence[str] = ()
    """Names of the skills being taught, outermost first."""
    pending: PendingSynonym | None = None
    synonyms: SynonymMatcher | None = None
    """The synonym module; None switches synonym detection off."""


def identifier(base: str, library: LibraryView) -> str:
    """``base``, or ``base_skill`` when it is a keyword or names a leaf, symbol or enum."""
    scope = library.scope
    taken = {*scope.leaves, *scope.symbols, *scope.enums}
    if base in KEYWORDS or base in taken:
        return f"{base}_skill"
    return base


def symbol_kinds(library: LibraryView) -> dict[str, str]:
    """World symbol → ``object``/``location``."""
    return {name: decl.kind for name, decl in library.scope.symbols.items()}


def decide(parse: ParseLike, ctx: Context) -> Decision:
    """Stage II for one utterance."""
    replies = ctx.lang.replies
    intent = parse.intent
    pending = ctx.pending
    if pending is not None and intent in ("affirm", "deny"):
        return _answer(pending, intent == "affirm", ctx)
    if intent in ("affirm", "deny"):
        return Decision(Act.ANSWER, replies.answer)
    if intent == "completion":
        return _completion(parse, ctx)
    if intent != "instruction":
        return Decision(Act.UNK, replies.unknown)
    try:
        instr = _resolve(parse, ctx.lang)
    except _Unresolved as exc:
        return Decision(Act.UNK, replies.unknown, note=str(exc))
    return _instruction(instr, ctx)


def _instruction(instr: Instruction, ctx: Context) -> Decision:
    replies = ctx.lang.replies
    library = ctx.library
    kinds = symbol_kinds(library)
    if instr.primitive is not None:
        return Decision(Act.CALL, replies.call.format(skill=instr.phrase), instr, instr.primitive)
    names: list[tuple[str, tuple[tuple[str, str], ...]]] = []
    if instr.specific:
        names.append((identifier(instr.specific_name, library), ()))
    names.append((identifier(instr.verb, library), instr.args))
    for name, args in names:
        defn = library.definition(name)
        if defn is None:
            continue
        call = bind(defn, args, kinds)
        if call is not None:
            return Decision(Act.CALL, replies.call.format(skill=instr.phrase), instr, call)
        if name == names[-1][0]:
            wanted = ", ".join(p.name for p in defn.params) or "no arguments"
            return Decision(Act.UNK, replies.unknown, instr, note=f"`{defn.name}` takes {wanted}")
    top_level = not ctx.teaching
    learn_name = identifier(instr.learn_name(top_level), library)
    learn_args = instr.learn_args(top_level)
    if learn_name in ctx.teaching:
        return Decision(
            Act.UNK,
            replies.unknown,
            instr,
            note=f"I am still learning `{learn_name}`: finish teaching it first",
        )
    if ctx.synonyms is not None:
        found = _synonym(instr, ctx, kinds, learn_name, learn_args)
        if found is not None and _certain(ctx.synonyms, found):
            # a calibrated model above its asking band: take it without asking
            taken = _answer(found, True, ctx)
            note = replies.accepted.format(skill=instr.span or instr.phrase,
                                           candidate=found.candidate_phrase)
            running = replies.call.format(skill=found.candidate_phrase)
            return replace(taken, reply=f"{note} {running}")
        if found is not None:
            reply = replies.confirm.format(
                skill=instr.span or instr.phrase, candidate=found.candidate_phrase
            )
            return Decision(Act.CONFIRM, reply, instr, pending=found)
    return Decision(
        Act.LEARN,
        replies.learn.format(skill=instr.display(learn_args)),
        instr,
        learn_name=learn_name,
        learn_args=learn_args,
    )


def _answer(pending: PendingSynonym, yes: bool, ctx: Context) -> Decision:
    replies = ctx.lang.replies
    instr = pending.instruction
    if yes:
        alias = ir.Alias(pending.alias, pending.candidate)
        reply = f"{replies.answer} " + _lower_first(
            replies.call.format(skill=pending.candidate_phrase)
        )
        return Decision(Act.CALL, reply, instr, pending.call, pending=pending, alias=alias)
    reply = f"{replies.answer} " + replies.learn.format(skill=instr.display(pending.learn_args))
    return Decision(
        Act.LEARN,
        reply,
        instr,
        learn_name=pending.learn_name,
        learn_args=pending.learn_args,
        pending=pending,
    )


def _completion(parse: ParseLike, ctx: Context) -> Decision:
    replies = ctx.lang.replies
    if not ctx.teaching:
        return Decision(Act.UNK, replies.unknown, note="I am not learning any skill now")
    count = 1
    span = parse.slots.get("skill")
    if span:
        wanted = ctx.lang.to_identifier(span)
        obj = ctx.lang.symbol(parse.slots.get("object", "")) if "object" in parse.slots else None
        options = {wanted, f"{wanted}_{obj}"} if obj else {wanted}
        for depth in range(len(ctx.teaching) - 1, -1, -1):
            name = ctx.teaching[depth]
            if name in options or name.removesuffix("_skill") in options:
                count = len(ctx.teaching) - depth
                break
    # The reply names each completed skill; the session fills in the template.
    return Decision(Act.COMPLETION, replies.completion, complete=count)


def _synonym(
    instr: Instruction,
    ctx: Context,
    kinds: Mapping[str, str],
    learn_name: str,
    learn_args: tuple[tuple[str, str], ...],
) -> PendingSynonym | None:
    """Ask the synonym module about the library skills this instruction could call."""
    assert ctx.synonyms is not None
    library = ctx.library
    options: dict[str, tuple[str, ir.Call]] = {}  # phrase -> (definition, call)
    for phrase, name in _candidates(ctx, instr):
        if phrase in options:
            continue
        defn = library.definition(name)
        if defn is None:
            continue
        if instr.specific and not defn.params and name.endswith(f"_{instr.args[0][1]}"):
            options[phrase] = (defn.name, ir.Call(defn.name))
            continue
        if not learn_args and instr.args:
            # slot signatures differ: this instruction teaches a part-specific task (no
            # parameters), the candidate is a generic skill or primitive taking the slots
            continue
        call = bind(defn, instr.args, kinds)
        if call is not None:
            options[phrase] = (defn.name, call)
    if not options or not instr.span:
        return None
    chosen = ctx.synonyms.match(instr.text, instr.span, list(options))
    if chosen is None or chosen not in options:
        return None
    target, call = options[chosen]
    defn = library.definition(target)
    assert defn is not None
    if defn.params:
        alias = identifier(instr.verb, library)
    else:
        alias = identifier(instr.specific_name if instr.specific else instr.verb, library)
    if alias in library.names():
        return None
    return PendingSynonym(instr, target, chosen, alias, call, learn_name, learn_args)


def _certain(model: SynonymMatcher, found: PendingSynonym) -> bool:
    """Whether a calibrated model (one with a ``certain`` method) is sure of the match."""
    certain = getattr(model, "certain", None)
    if certain is None:
        return False
    instr = found.instruction
    score = model.scores(instr.text, instr.span, [found.candidate_phrase])
    return bool(certain(score.get(found.candidate_phrase, 0.0)))


def _candidates(ctx: Context, instr: Instruction) -> list[tuple[str, str]]:
    """(phrase, name) of every primitive the language names and every taught skill and alias."""
    out: list[tuple[str, str]] = []
    scope = ctx.library.scope
    for prim, phrase in ctx.lang.primitives.names.items():
        if prim in scope.definitions:
            out.append((phrase, prim))
    taught: list[ir.Skill | ir.Alias] = [*ctx.library.taught(), *ctx.library.aliases()]
    for decl in taught:
        name = decl.name
        target = scope.resolve_alias(name)
        defn = scope.definitions.get(target)
        if defn is None:
            continue
        words = name.removesuffix("_skill")
        if instr.specific and not defn.params and name.endswith(f"_{instr.args[0][1]}"):
            words = name[: -len(instr.args[0][1]) - 1]
        out.append((words.replace("_", " "), name))
    return out


def _lower_first(text: str) -> str:
    return text[:1].lower() + text[1:] if text else text
