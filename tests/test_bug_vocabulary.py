"""One vocabulary: every status, cause, mode and phase of the bug planners and every kind of a
panel's control is a StrEnum member, equal to the string the chapters and the panels' JSON
read, and checked where a result is made."""

import json
from enum import StrEnum

import numpy as np
import pytest

from lib import bug, parallel, widgets

OLD_STRINGS = {
    bug.Mode: {"motion-to-goal", "boundary-following"},
    bug.Cause: {"local minimum", "blocked", "leave condition", "loop closed"},
    bug.Status: {"reached", "unreachable", "step limit"},
    widgets.ControlKind: {"slider", "select", "choice"},
}


@pytest.mark.parametrize("kind", list(OLD_STRINGS), ids=lambda k: k.__name__)
def test_each_vocabulary_is_a_strenum_of_the_strings_the_book_reads(kind):
    assert issubclass(kind, StrEnum)
    assert {str(m) for m in kind} == OLD_STRINGS[kind]
    assert all(m == str(m) for m in kind)


def test_the_module_names_are_the_members_themselves():
    assert bug.MOTION_TO_GOAL is bug.Mode.MOTION_TO_GOAL
    assert bug.BOUNDARY_FOLLOWING is bug.Mode.BOUNDARY_FOLLOWING
    assert bug.CAUSES == tuple(bug.Cause)
    assert bug.LEAVE_CONDITION is bug.Cause.LEAVE_CONDITION


def test_modes_names_one_thing_only():
    assert not hasattr(bug, "MODES")  # the planners' modes are bug.Mode
    assert len(parallel.MODES) == 8  # MODES: the 3-RRR's working modes
    assert all(len(m) == 3 for m in parallel.MODES)


def test_each_phase_adds_segments_of_one_mode():
    toward = {bug.Phase.TOWARD_GOAL, bug.Phase.LEAVING}
    for phase in bug.Phase:
        expected = bug.Mode.MOTION_TO_GOAL if phase in toward else bug.Mode.BOUNDARY_FOLLOWING
        assert phase.mode is expected
    # no phase shares a string with a mode or a cause: one name for one thing
    names = [set(map(str, k)) for k in (bug.Phase, bug.Mode, bug.Cause, bug.Status)]
    assert sum(len(n) for n in names) == len(set().union(*names))


@pytest.mark.parametrize("name", ["Bug1", "Bug2", "TB R=0", "TB R=1", "TB R=inf"])
@pytest.mark.parametrize("world", ["wall", "trap", "enclosed"])
def test_the_planners_answer_in_members(name, world):
    r = bug.run_planners(bug.WORLDS[world](), [name])[name]
    assert type(r.status) is bug.Status
    assert all(type(m) is bug.Mode for m in r.modes)
    assert all(type(c) is bug.Cause for c in r.causes)
    assert len(r.causes) == len(r.switches)


def test_the_shortest_path_answers_in_members_and_checks_its_status():
    w = bug.wall_world()
    r = bug.shortest_path(w.obstacles, w.start, w.goal)
    assert r.status is bug.Status.REACHED
    with pytest.raises(ValueError, match="^status must be reached or unreachable"):
        bug.ShortestPath(np.zeros((0, 2)), "step limit")
    with pytest.raises(ValueError, match="^status must be one of"):
        bug.ShortestPath(np.zeros((0, 2)), "lost")
    with pytest.raises(ValueError, match="^path must hold at least two points"):
        bug.ShortestPath(np.zeros((0, 2)), "reached")


def test_a_control_kind_is_checked_and_its_json_keeps_the_string():
    c = widgets.Control("w", "world", "wall", kind="select", options=("wall", "trap"))
    assert c.kind is widgets.ControlKind.SELECT
    assert json.loads(json.dumps(c.spec()))["kind"] == "select"
    with pytest.raises(ValueError, match="^kind must be one of"):
        widgets.Control("w", "world", "wall", kind="dial")
    with pytest.raises(TypeError, match="^kind must be a ControlKind"):
        widgets.Control("w", "world", "wall", kind=3)


def test_a_recorder_refuses_an_unknown_mode_and_cause():
    rec = bug.Recorder((0.0, 0.0))
    with pytest.raises(ValueError, match="^mode must be one of"):
        rec.add((1.0, 0.0), "flying")
    with pytest.raises(ValueError, match="^cause must be one of"):
        rec.switch("tired")
