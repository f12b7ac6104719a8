"""Answers are data: cutting the plan out, size limits, refused imports and declarations."""

from __future__ import annotations

import random

import pytest
from skillc.compiler.apps.plan.critic import typecheck
from skillc.compiler.apps.plan.pipeline import Library
from skillc.compiler.frontends.plan import MAX_ANSWER_CHARS, parse_answer
from skillc.compiler.frontends.plan.grammar import (
    PlanJSONError,
    PrefixChecker,
    plan_callables,
    plan_from_json,
    plan_parser,
    plan_schema,
    values_of_type,
)

PLAN = 'import "transfer"\n\ntask plan {\n    transfer(ffc, platform)\n}\n'


def test_fenced_answer_is_cut_out_with_its_offset() -> None:
    answer = f"Sure! Here it is:\n```skill\n{PLAN}```\nGood luck."
    parsed = parse_answer(answer, ["transfer"])
    assert parsed.ok and parsed.task is not None
    assert answer[parsed.offset:].startswith('import "transfer"')


def test_problem_positions_point_into_the_answer() -> None:
    answer = "```skill\ntask plan {\n    transfer(ffc, platform\n}\n```"
    parsed = parse_answer(answer, ["transfer"])
    assert not parsed.ok
    problem = parsed.problems[0]
    assert problem.line >= 2
    assert problem.as_json()["pointer"] == "/choices/0/message/content"
    assert 0 < problem.offset <= len(answer)


def test_foreign_import_is_refused_unread(tmp_path: pytest.TempPathFactory) -> None:
    parsed = parse_answer('import "/etc/passwd"\ntask plan { }', ["transfer"])
    assert not parsed.ok
    assert "refused" in parsed.problems[0].message


@pytest.mark.parametrize("decl", [
    "action launch() \"x\"",
    "object rocket",
    "skill helper() { MoveTo(ffc) }",
    "task other { MoveTo(ffc) }",
])
def test_declarations_other_than_the_plan_are_refused(decl: str) -> None:
    parsed = parse_answer(f"```\n{decl}\ntask plan {{ MoveTo(ffc) }}\n```", ["transfer"])
    assert not parsed.ok
    # outside a code block, text before the plan is prose: cut away, never parsed
    loose = parse_answer(f"{decl}\ntask plan {{ MoveTo(ffc) }}", ["transfer"])
    assert decl not in loose.source or not loose.ok


def test_size_limit() -> None:
    parsed = parse_answer("x" * (MAX_ANSWER_CHARS + 1), ["transfer"])
    assert not parsed.ok and "limit" in parsed.problems[0].message


def test_answer_without_a_plan() -> None:
    assert not parse_answer("I cannot do that.", ["transfer"]).ok


def _sample(library: Library, rng: random.Random) -> str:
    """A random sentence of the library's grammar."""
    lines = ['import "transfer"', "task plan {"]
    callables = plan_callables(library.scope)
    for _ in range(rng.randint(1, 5)):
        c = rng.choice(callables)
        args = []
        for _, t in c.params[: rng.randint(c.required, len(c.params))]:
            values = values_of_type(library.scope, t)
            args.append(rng.choice(values) if values else "0.5")
        call = f"{c.name}({', '.join(args)})"
        lines.append(f"    retry({rng.randint(1, 5)}) {{ {call} }}" if rng.random() < 0.2 else
                     f"    {call}")
    lines.append("}")
    return "\n".join(lines) + "\n"


def test_every_sentence_of_the_grammar_parses_and_type_checks(library: Library) -> None:
    parser = plan_parser(library.scope, library.imports)
    rng = random.Random(0)
    for _ in range(40):
        text = _sample(library, rng)
        parser.parse(text)
        verdict = typecheck(text, library.include)  # W201 could refuse it; none here
        assert verdict.ok, (text, verdict.problems)


def test_prefix_checker_masks_what_the_library_does_not_allow(library: Library) -> None:
    check = PrefixChecker(plan_parser(library.scope, library.imports))
    assert check.viable('import "tr')
    assert check.viable("task plan { transfer(ff")
    assert check.viable("task plan { retry(3) { Flip(sim")
    assert not check.viable('import "evil')  # prompt injection cannot add an import
    assert not check.viable("task plan { transfer(forward")  # a Direction is no Object
    assert not check.viable("task plan { Move(ffc")  # an Object is no Direction
    assert not check.viable("task plan { launch_rockets(")
    assert not check.viable("task plan { transfer(ffc) ")  # arity
    assert check.complete('import "transfer"\ntask plan {\n transfer(ffc, platform)\n}')


def test_schema_and_structured_answers(library: Library) -> None:
    schema = plan_schema(library.scope)
    skills = {v["properties"]["skill"]["const"] for v in schema["properties"]["steps"]["items"]
              ["anyOf"]}
    assert {"transfer", "MoveTo", "Flip", "Move"} <= skills
    text = plan_from_json('{"steps": [{"skill": "transfer", "args": ["ffc", "platform"]},'
                          ' {"skill": "Flip", "args": ["sim_card"], "retry": 3}]}', ["transfer"])
    assert parse_answer(text, ["transfer"]).ok
    assert typecheck(text, library.include).ok
    for bad in ['{"steps": [{"skill": "os.system", "args": []}]}', "[]", "not json",
                '{"steps": [{"skill": "Flip", "args": [["nested"]]}]}',
                '{"steps": [{"skill": "Flip", "args": ["ffc"], "retry": 99}]}']:
        with pytest.raises(PlanJSONError):
            plan_from_json(bad, ["transfer"])
