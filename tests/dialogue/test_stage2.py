"""Stage II: the final intent and the NL2BT Table 1 reply for each kind of utterance."""

from __future__ import annotations

import pytest
from skillc.compiler import ir
from skillc.compiler.apps.teach import SkillLibrary
from skillc.compiler.frontends.dialogue import Act, Context, bind, decide
from skillc.compiler.frontends.dialogue.lang_en import ENGLISH
from skillc.compiler.frontends.dialogue.stage2 import PendingSynonym, resolve_instruction

from .fakes import FakeParse, FakeParser, FakeSynonyms

PARSER = FakeParser()


def _library_with_transfer() -> SkillLibrary:
    lib = SkillLibrary()
    lib.add(
        ir.Skill(
            "transfer",
            (
                ir.Param("object", ir.TypeRef("Object")),
                ir.Param("destination", ir.TypeRef("Location")),
            ),
            (
                ir.Call("MoveTo", (ir.Arg(ir.Name("object")),)),
                ir.Call("OpenPump"),
                ir.Call("MoveTo", (ir.Arg(ir.Name("destination")),)),
                ir.Call("ClosePump"),
            ),
        )
    )
    return lib


def _decide(text: str, lib: SkillLibrary | None = None, **kw: object) -> object:
    ctx = Context(ENGLISH, lib or SkillLibrary(), **kw)  # type: ignore[arg-type]
    return decide(PARSER.parse(text), ctx)


def test_learn_skill_reply_is_table_1() -> None:
    d = _decide("transfer the FFC to the platform")
    assert d.act is Act.LEARN
    assert d.reply == "I haven't learned the transfer skill, you can start teaching me now"
    assert d.learn_name == "transfer"
    assert d.learn_args == (("object", "ffc"), ("destination", "platform"))


def test_call_skill_binds_slots_to_parameters() -> None:
    d = _decide("transfer the SIM card to the phone", _library_with_transfer())
    assert d.act is Act.CALL
    assert d.reply == "Executing the transfer skill."
    assert d.call == ir.Call("transfer", (ir.Arg(ir.Name("sim_card")), ir.Arg(ir.Name("phone"))))


@pytest.mark.parametrize(
    ("text", "call"),
    [
        ("move to the flexible flat cable", ir.Call("MoveTo", (ir.Arg(ir.Name("ffc")),))),
        ("go to the camera slot", ir.Call("MoveTo", (ir.Arg(ir.Name("camera_slot")),))),
        ("open the pump", ir.Call("OpenPump")),
        ("close the pump", ir.Call("ClosePump")),
        ("move forward", ir.Call("Move", (ir.Arg(ir.Name("forward")),))),
        ("push backwards", ir.Call("Move", (ir.Arg(ir.Name("backward")),))),
    ],
)
def test_primitives_are_known_skills(text: str, call: ir.Call) -> None:
    d = _decide(text)
    assert d.act is Act.CALL
    assert d.call == call
    assert d.reply.startswith("Executing the ")


def test_pump_phrases_from_the_nlu_seam() -> None:
    """Whole pump phrases (the NLU's convention: the phrase is the skill slot)."""
    for phrase, name in [
        ("turn the vacuum on", "OpenPump"),
        ("switch off the suction", "ClosePump"),
        ("let go", "ClosePump"),
    ]:
        d = decide(
            FakeParse(phrase, "instruction", {"skill": phrase}), Context(ENGLISH, SkillLibrary())
        )
        assert d.act is Act.CALL and d.call == ir.Call(name), phrase


def test_top_level_object_only_instruction_names_a_part_specific_task() -> None:
    d = _decide("assemble the SIM card")
    assert d.act is Act.LEARN
    assert d.learn_name == "assemble_sim_card" and d.learn_args == ()
    assert d.reply == "I haven't learned the assemble SIM card skill, you can start teaching me now"
    # the same words for the part name the same task
    assert _decide("assemble the flexible flat cable").learn_name == "assemble_ffc"
    assert _decide("assemble the FFC").learn_name == "assemble_ffc"


def test_nested_object_only_instruction_is_generic() -> None:
    d = _decide("pick the SIM card", teaching=["transfer"])
    assert (
        d.act is Act.LEARN and d.learn_name == "pick" and d.learn_args == (("object", "sim_card"),)
    )
    assert d.reply == "I haven't learned the pick skill, you can start teaching me now"


def test_names_that_clash_get_a_suffix() -> None:
    # `move` is an action leaf of the assembly world and `check` a keyword.
    assert _decide("move the FFC to the platform").learn_name == "move_skill"
    assert _decide("check the FFC to the platform").learn_name == "check_skill"


def test_confirm_synonym_then_affirm_stores_an_alias_and_calls() -> None:
    lib = _library_with_transfer()
    syn = FakeSynonyms()
    d = _decide("relocate the SIM card to the SIM slot", lib, synonyms=syn)
    assert d.act is Act.CONFIRM
    assert d.reply == ("Synonymous skills detected: relocate and transfer. Do you mean transfer?")
    _, span, candidates = syn.calls[-1]
    assert span == "relocate" and "transfer" in candidates
    assert "open the pump" not in candidates  # cannot take an object and a destination
    pending = d.pending
    assert isinstance(pending, PendingSynonym)
    yes = decide(FakeParse("yes", "affirm", {}), Context(ENGLISH, lib, pending=pending))
    assert yes.act is Act.CALL
    assert yes.reply == "OK, executing the transfer skill."
    assert yes.alias == ir.Alias("relocate", "transfer")
    assert yes.call == ir.Call(
        "transfer", (ir.Arg(ir.Name("sim_card")), ir.Arg(ir.Name("sim_slot")))
    )


def test_confirm_synonym_then_deny_learns() -> None:
    lib = _library_with_transfer()
    d = _decide("relocate the SIM card to the SIM slot", lib, synonyms=FakeSynonyms())
    no = decide(FakeParse("no", "deny", {}), Context(ENGLISH, lib, pending=d.pending))
    assert no.act is Act.LEARN
    assert no.reply == "OK, I haven't learned the relocate skill, you can start teaching me now"
    assert no.learn_name == "relocate"


def test_no_synonym_module_means_learn() -> None:
    d = _decide("relocate the SIM card to the SIM slot", _library_with_transfer(), synonyms=None)
    assert d.act is Act.LEARN


def test_synonym_below_threshold_means_learn() -> None:
    d = _decide(
        "glue the SIM card to the SIM slot", _library_with_transfer(), synonyms=FakeSynonyms()
    )
    assert d.act is Act.LEARN


def test_answer_without_question_is_ok() -> None:
    assert _decide("yes").act is Act.ANSWER
    assert _decide("yes").reply == "OK,"
    assert _decide("no").reply == "OK,"


def test_completion_needs_a_skill_being_taught() -> None:
    d = _decide("that's it")
    assert d.act is Act.UNK and d.reply == "Sorry, I don't understand."
    d = _decide("that's it", teaching=["assemble_sim_card", "transfer"])
    assert d.act is Act.COMPLETION and d.complete == 1
    d = _decide(
        "you have learned to assemble the SIM card", teaching=["assemble_sim_card", "transfer"]
    )
    assert d.complete == 2


def test_unknown_and_unresolvable_utterances() -> None:
    assert _decide("what a lovely day").act is Act.UNK
    d = _decide("move to the blue box")
    assert d.act is Act.UNK and d.reply == "Sorry, I don't understand."
    assert d.note is not None and "blue box" in d.note


def test_call_with_wrong_slots_is_not_understood() -> None:
    d = _decide("transfer the SIM card", _library_with_transfer())
    assert d.act is Act.UNK and "object, destination" in (d.note or "")


def test_cannot_learn_a_skill_inside_itself() -> None:
    d = _decide("transfer the FFC to the platform", teaching=["transfer"])
    assert d.act is Act.UNK and "still learning" in (d.note or "")


def test_bind_by_name_then_by_type() -> None:
    lib = SkillLibrary()
    kinds = {n: d.kind for n, d in lib.scope.symbols.items()}
    move_to = lib.definition("MoveTo")
    assert move_to is not None
    assert bind(move_to, [("object", "ffc")], kinds) == ir.Call("MoveTo", (ir.Arg(ir.Name("ffc")),))
    assert bind(move_to, [("object", "ffc"), ("destination", "phone")], kinds) is None
    hand = ir.Skill(
        "put",
        (ir.Param("part", ir.TypeRef("Object")), ir.Param("des", ir.TypeRef("Location"))),
        (ir.Call("OpenPump"),),
    )
    assert bind(hand, [("object", "ffc"), ("destination", "phone")], kinds) == ir.Call(
        "put", (ir.Arg(ir.Name("ffc")), ir.Arg(ir.Name("phone")))
    )
    # a location cannot stand for an Object parameter
    assert bind(hand, [("object", "platform"), ("destination", "phone")], kinds) is None


def test_resolve_maps_words_to_world_symbols() -> None:
    instr = resolve_instruction(
        PARSER.parse("transfer the front camera module to the camera socket"), ENGLISH
    )
    assert instr.args == (("object", "front_camera"), ("destination", "camera_slot"))
    with pytest.raises(ValueError, match="banana"):
        resolve_instruction(
            FakeParse("x", "instruction", {"skill": "go", "destination": "banana"}), ENGLISH
        )


def test_binding_checks_types_by_name_too() -> None:
    """`object` is an Object parameter: a location in the object slot does not fit."""
    d = _decide("transfer the platform to the phone", _library_with_transfer())
    assert d.act is Act.UNK and "object, destination" in (d.note or "")
