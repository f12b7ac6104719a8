"""BT-Generation (NL2BT Algorithm 1): the stack, nested teaching, parameter generalisation."""

from __future__ import annotations

from pathlib import Path

import pytest
from skillc.compiler import ir
from skillc.compiler.api import check_path
from skillc.compiler.frontends.dialogue import BTGeneration, generalise
from skillc.runtime import build_tree, make_world, parse_string, run

from .conftest import TASK1, TASK2, TASK3, SessionFactory, run_lines

EXPECTED_TASK1 = """import "assembly"

skill transfer(object: Object, destination: Location) {
    "Taught by dialogue: \\"transfer the front camera to the camera slot\\"."
    MoveTo(object)
    OpenPump()
    MoveTo(destination)
    ClosePump()
}

task assemble_front_camera {
    "Taught by dialogue: \\"assemble the front camera\\"."
    transfer(front_camera, camera_slot)
}
"""


def test_stack_nesting_and_main_sequence() -> None:
    gen = BTGeneration()
    outer = gen.learn("assemble_sim_card", "assemble the SIM card", [], ir.GENERATED)
    assert gen.main == [outer] and gen.depth == 1
    obj = ir.Param("object", ir.TypeRef("Object"))
    gen.learn("transfer", "transfer", [(obj, "sim_card")], ir.GENERATED)
    assert gen.teaching() == ["assemble_sim_card", "transfer"]
    gen.add_call(ir.Call("MoveTo", (ir.Arg(ir.Name("sim_card")),)))
    _, inner = gen.complete()
    assert inner is not None and not inner.is_task and inner.params == (obj,)
    assert inner.body == (ir.Call("MoveTo", (ir.Arg(ir.Name("object")),)),)
    _, task = gen.complete()
    assert task is not None and task.is_task
    assert task.body == (ir.Call("transfer", (ir.Arg(ir.Name("sim_card")),)),)
    assert gen.depth == 0


def test_empty_teaching_is_dropped_with_its_call() -> None:
    gen = BTGeneration()
    gen.learn("outer", "outer", [], ir.GENERATED)
    gen.learn("inner", "inner", [], ir.GENERATED)
    _, skill = gen.complete()
    assert skill is None
    assert gen.top() is not None and gen.top().body == []  # type: ignore[union-attr]


def test_generalise_replaces_teaching_values_only() -> None:
    call = ir.Call("f", (ir.Arg(ir.Name("ffc")), ir.Arg(ir.Name("phone")), ir.Arg(ir.Literal(2))))
    out = generalise(call, {"ffc": "object"})
    assert out.args[0].value == ir.Name("object")
    assert out.args[1].value == ir.Name("phone")
    assert generalise(call, {}) is call


def test_task1_teaches_transfer_inside_assemble(make_session: SessionFactory) -> None:
    session = make_session()
    replies = run_lines(session, TASK1)
    assert "transfer is learned." in replies
    assert "assemble front camera is learned." in replies
    source = session.library.source()
    assert source.split("\n\n", 1)[1] == EXPECTED_TASK1
    assert session.last_task is not None and session.last_task.name == "assemble_front_camera"
    # the saved source checks and compiles
    lib_dir = session.library.directory
    assert lib_dir is not None
    assert check_path(lib_dir / "library.skill").ok


def test_tasks_2_and_3_reuse_transfer(make_session: SessionFactory, tmp_path: Path) -> None:
    directory = tmp_path / "shared"
    run_lines(make_session(directory=directory), TASK1)
    s2 = make_session(directory=directory)
    r2 = run_lines(s2, TASK2)
    assert r2.count("Executing the transfer skill.") == 2
    s3 = make_session(directory=directory)
    r3 = run_lines(s3, TASK3)
    assert "Executing the move skill." in r3
    taught = {s.name: s for s in s3.library.taught()}
    assert set(taught) == {"transfer", "assemble_front_camera", "assemble_ffc", "assemble_sim_card"}
    assert [str(c.name) for c in taught["assemble_sim_card"].body] == [
        "transfer",
        "transfer",
        "Move",
    ]


def test_parameter_generalisation_runs_new_bindings(make_session: SessionFactory) -> None:
    """Teach transfer with the FFC and the platform; call it with the SIM card and the phone."""
    session = make_session()
    run_lines(
        session,
        """transfer the FFC to the platform
move to the FFC
open the pump
move to the platform
close the pump
that's it""",
    )
    turn = session.handle("transfer the SIM card to the phone")
    assert turn.replies[0] == "Executing the transfer skill."
    assert turn.runs and turn.runs[0].ok
    assert session.generation.depth == 0  # no teaching started
    # The XML that ran: the taught steps with the new values on the ports.
    xml = session.library.step_xml(
        ir.Call("transfer", (ir.Arg(ir.Name("sim_card")), ir.Arg(ir.Name("phone"))))
    )
    assert '<SubTree ID="transfer" object="sim_card" destination="phone"/>' in xml
    assert '<SubTree ID="MoveTo" des="{object}"/>' in xml
    doc = parse_string(xml)
    world = make_world("scripted", leaves=doc.declared_leaves())
    result = run(build_tree(doc, world, trace=True), world)
    targets = [r["inputs"]["target"] for r in result.trace or [] if r.get("node") == "exists"]
    assert targets == ["sim_card", "phone"]


@pytest.mark.sim
def test_parameter_generalisation_in_the_cell(make_session: SessionFactory) -> None:
    pytest.importorskip("mujoco")
    session = make_session(world="assembly")
    run_lines(
        session,
        """transfer the FFC to the platform
move to the FFC
open the pump
move to the platform
close the pump
that's it""",
    )
    turn = session.handle("transfer the SIM card to the phone")
    assert turn.runs[0].ok, turn.runs[0]
    world = session.executor._world
    pos, _ = world.part_pose("sim_card")
    assert abs(pos[0] - 0.12) < 0.075 and abs(pos[1] + 0.08) < 0.04  # on the phone
    session.close()
