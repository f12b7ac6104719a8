"""Stage II and the calibrated synonym module: slot signatures and the asking band."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from skillc.compiler import ir
from skillc.compiler.apps.teach import SkillLibrary
from skillc.compiler.frontends.dialogue import Act, Context, decide
from skillc.compiler.frontends.dialogue.lang_en import ENGLISH

from .fakes import FakeParser, FakeSynonyms

PARSER = FakeParser()


def _library() -> SkillLibrary:
    lib = SkillLibrary()
    lib.add(ir.Skill(
        "pick_up", (ir.Param("object", ir.TypeRef("Object")),),
        (ir.Call("MoveTo", (ir.Arg(ir.Name("object")),)), ir.Call("OpenPump")),
    ))
    lib.add(ir.Skill(
        "transfer",
        (ir.Param("object", ir.TypeRef("Object")), ir.Param("destination", ir.TypeRef("Location"))),
        (ir.Call("MoveTo", (ir.Arg(ir.Name("object")),)), ir.Call("OpenPump"),
         ir.Call("MoveTo", (ir.Arg(ir.Name("destination")),)), ir.Call("ClosePump")),
    ))
    return lib


@dataclass
class SureSynonyms(FakeSynonyms):
    """A calibrated fake: its scores are probabilities, sure above 0.8."""

    def certain(self, probability: float) -> bool:
        return probability > 0.8


def test_a_task_is_not_proposed_as_a_generic_skill() -> None:
    # "install the FFC" at the top level teaches a task without parameters: pick_up(object)
    # has another slot signature, so the synonym module is not even asked about it.
    syn = FakeSynonyms(pairs={frozenset({"install", "pick up"})})
    d = decide(PARSER.parse("install the FFC"), Context(ENGLISH, _library(), synonyms=syn))
    assert d.act is Act.LEARN and d.learn_name == "install_ffc"
    assert all("pick up" not in cands for _t, _s, cands in syn.calls)


def test_inside_a_skill_the_same_words_are_asked_about() -> None:
    syn = FakeSynonyms(pairs={frozenset({"grab", "pick up"})})
    ctx = Context(ENGLISH, _library(), teaching=("assemble_ffc",), synonyms=syn)
    d = decide(PARSER.parse("grab the FFC"), ctx)
    assert d.act is Act.CONFIRM and d.pending is not None and d.pending.candidate == "pick_up"


def test_a_certain_synonym_is_taken_without_asking() -> None:
    d = decide(PARSER.parse("carry the FFC to the platform"),
               Context(ENGLISH, _library(), teaching=("assemble_ffc",), synonyms=SureSynonyms()))
    assert d.act is Act.CALL
    assert d.alias == ir.Alias("carry", "transfer")
    assert d.reply == "carry means transfer. Executing the transfer skill."


@dataclass
class UnsureSynonyms(SureSynonyms):
    def scores(self, text: str, span: str, candidates: Iterable[str]) -> dict[str, float]:
        return {c: 0.6 if c == "transfer" else 0.1 for c in candidates}


def test_an_uncertain_synonym_is_asked_about() -> None:
    d = decide(PARSER.parse("carry the FFC to the platform"),
               Context(ENGLISH, _library(), teaching=("assemble_ffc",), synonyms=UnsureSynonyms()))
    assert d.act is Act.CONFIRM and d.alias is None
