"""Bad input, for every public callable of lib, found by introspection.

Every public function, every public class that takes input (its constructor) and every public
method of lib's math modules (lib.* but the drawing rooms lib.plotting and lib.widgets and the
notebooks' tables lib.tables, which this file does not cover) is called with valid arguments
in which one argument at a time is replaced by a bad value: fixed ones (NaN, inf, None, text,
complex, huge and tiny floats, huge Python integers, wrong shapes, empty arrays) and generated
ones (hypothesis). The answer must
be a result, or a ``ValueError`` / ``TypeError`` whose message starts with the argument's
name; no other exception (OverflowError, IndexError, AttributeError, ZeroDivisionError,
LinAlgError, GEOSException, ...) and no warning escapes, and a finite value never turns into a
NaN in an array that is returned.

A new function is covered without editing this file when its parameter names are known here
(``BASE``); a parameter of a new name, or a new public class, fails ``test_every_callable_is
_covered`` until it is given a valid value or classed as a record. The planners' shared
machinery (``Geometry``, ``Ring``, ``Recorder`` and the step helpers, public so that the
modules of lib.bug can share it) is probed like any entry point, on instances built by
``bug.setup``. A probe that fails because of lib's own code is named in ``BUG_PACKAGE_FAULTS``
or ``LIB_FAULTS`` and expected to fail (strictly: once it passes, its entry must go).
"""

import dataclasses
import enum
import importlib
import inspect
import pkgutil
import re
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.linalg import LinAlgError
from shapely.errors import GEOSException

import lib
from lib import arm_paths, bug, lynxmotion, obstacles, parallel

#: the drawing and panel rooms, and the tables a notebook shows (cells it has formatted
#: itself, checked in tests/test_tables.py): out of this test's scope
DRAWING = {"lib.plotting", "lib.widgets", "lib.tables"}

#: the classes lib returns as answers (read-only records); their constructors are not entry
#: points, but their public methods are, on an instance made by RECORD_INSTANCES
RECORDS = {
    "lib.arm_paths.DetourPlan",
    "lib.arm_paths.LineTrajectory",
    "lib.lynxmotion.IKSolutions",
    "lib.lynxmotion.IKExplanation",
    "lib.lynxmotion.PitchArcs",
    "lib.parallel.AssemblyModes",
    "lib.parallel.LegAngles",
    "lib.parallel.PoseCircle",
    "lib.parallel.SingularityMap",
    "lib.parallel.Workspace",
    "lib.trajectory.BlendProfile",
    "lib.trajectory.Trajectory",
    "lib.trajectory.ViaTrajectory",
    "lib.bug.result.BugResult",
    "lib.bug.shortest.ShortestPath",
    "lib.bug.experiments.Experiment",
    "lib.bug.experiments.Share",
    "lib.bug.geometry.Setup",
}

WORLD = bug.report_world()
SMALL = [np.array([[3.0, 3.0], [4.0, 3.0], [4.0, 4.0], [3.0, 4.0]])]  # one unit square
VIA = [[0.2, 0.1, 0.1], [0.2, 0.05, 0.15]]
SPHERE = obstacles.Sphere((0.2, 0.075, 0.125), 0.01)
ROBOT = parallel.Planar3RRR()
P2 = [320.0, 200.0, np.radians(25)]

#: the checked arguments of a planner in the small world; the shared machinery of the bug
#: planners (Geometry, Ring) is probed on the instances this builds
SETUP = bug.setup(SMALL, [1.0, 1.0], [6.0, 6.0], 0.05, 0.1, 2000)
#: one planner on two random worlds: the Experiment whose methods are probed
EXPERIMENT = bug.run_experiment([3, 4], ["Bug2", "TB R=1"], step=0.1, workers=1)

RECORD_INSTANCES = {
    "lib.lynxmotion.IKSolutions": lambda: lynxmotion.ik_batch([[0.2, 0.0, 0.1]] * 2, -1.0),
    "lib.lynxmotion.IKExplanation": lambda: lynxmotion.ik_explain([0.3, 0.0, 0.3], 0.0),
    "lib.lynxmotion.PitchArcs": lambda: lynxmotion.pitch_arcs([0.2, 0.0, 0.1]),
    "lib.parallel.PoseCircle": lambda: ROBOT.pose_circles()[0],
    "lib.bug.result.BugResult": lambda: bug.bug1(SMALL, [1.0, 1.0], [6.0, 6.0]),
    "lib.bug.experiments.Experiment": lambda: EXPERIMENT,
    # the planners' shared machinery, made as the planners make it (from bug.setup)
    "lib.bug.geometry.Geometry": lambda: SETUP.geometry,
    "lib.bug.geometry.Ring": lambda: SETUP.geometry.rings[0],
    "lib.bug.result.Recorder": lambda: bug.Recorder(SETUP.start),
    "lib.bug.geometry.Setup": lambda: SETUP,
}

#: a valid value for each parameter name (a callable: a fresh value per call)
BASE = {
    # the arm, its paths and obstacles
    "q": lambda: [0.1, 1.2, -0.8, -1.0, 0.0],
    "position": lambda: [0.2, 0.0, 0.1],
    "positions": lambda: [[0.2, 0.0, 0.1], [0.2, 0.05, 0.12]],
    "pitch": lambda: -np.pi / 2,
    "roll": lambda: 0.0,
    "T": lambda: lynxmotion.fk([0.1, 1.2, -0.8, -1.0, 0.0]),
    "arcs": lambda: [[-2.5, -0.2], [0.3, 2.9], [2.0, 4.0]],
    "points": lambda: VIA,
    "spheres": lambda: [SPHERE],
    "u": lambda: 0.1,
    "r": lambda: 3.0,
    "joints": lambda: np.array([[[0.0, 0.0, 0.0], [0.0, 0.0, 0.1], [0.1, 0.0, 0.2]]]),
    "corners": lambda: VIA,
    "corner_index": lambda: [0, 1],
    "a": lambda: [0.0, 0.0, 0.0],
    "b": lambda: [1.0, 0.0, 0.0],
    "c": lambda: [0.5, 1.0, 0.0],
    "centre": lambda: (0.0, 0.0, 0.0),
    "radius": lambda: 0.1,
    # DH chains
    "alpha": lambda: [0.0, 0.0],
    "d": lambda: [0.0, 0.0],
    "angle": lambda: [0.5, -4.0],
    # time laws
    "q0": lambda: 0.0,
    "q1": lambda: 1.0,
    "duration": lambda: 2.0,
    "t": lambda: [0.0, 1.0, 2.0],
    "distance": lambda: 0.3,
    # the parallel robot
    "pose": lambda: P2,
    "poses": lambda: [P2],
    "theta": lambda: ROBOT.ik(P2, mode="+++").theta,
    "mode": lambda: "+-+",
    "robot": lambda: ROBOT,
    # the bug worlds
    "obstacles": lambda: SMALL,
    "start": lambda: [1.0, 1.0],
    "goal": lambda: [6.0, 6.0],
    "x": lambda: [1.0, 1.0],
    "n": lambda: 3,
    "safety": lambda: 0.1,
    "step": lambda: 0.05,
    "max_steps": lambda: 2000,
    "path": lambda: [[1.0, 1.0], [2.0, 1.0]],
    "world": lambda: bug.World(SMALL, [1.0, 1.0], [6.0, 6.0]),
    "angles": lambda: np.linspace(-np.pi, np.pi, 8, endpoint=False),
    "ranges": lambda: np.full(8, 2.0),
    "heading": lambda: [1.0, 0.0],
    "s": lambda: 0.5,
    "ring": lambda: bug.setup(SMALL, [1.0, 1.0], [6.0, 6.0], 0.05, 0.1, 2000).geometry.rings[0],
    "cause": lambda: "blocked",
    "i": lambda: 2,
    "k": lambda: 1,
    "sensor_range": lambda: 1.0,
    "ends": lambda: True,
    "run": lambda: SETUP,
    # the planners' shared machinery (lib.bug.geometry, planners, result, sensor)
    "geo": lambda: SETUP.geometry,
    "rec": lambda: bug.Recorder(SETUP.start),
    "target": lambda: np.array([6.0, 6.0]),
    "length": lambda: 0.05,
    "pts": lambda: np.array([[2.0, 2.0], [6.0, 6.0]]),
    "p": lambda: np.array([2.0, 2.0]),
    "ds": lambda: 0.3,
    "h": lambda: 1e-4,
    "coords": lambda: SETUP.geometry.rings[0].coords,
    "component": lambda: 0,
    "status": lambda: "reached",
    "steps": lambda: 10,
    "edges": lambda: bug.polygon_edges(SMALL),
    "origins": lambda: np.array([[1.0, 1.0]]),
    "directions": lambda: np.array([[1.0, 0.0]]),
    # the experiments
    "seed": lambda: 3,
    "seeds": lambda: [3],
    "name": lambda: "Bug2",
    "holds": lambda: np.array([True, False]),
    "bound": lambda: 1.02,
    "exceptions": lambda: (4,),
    # the exercises' checks (an answer x = 2 and one test of it)
    "label": lambda: "1.1",
    "namespace": lambda: {"x": 2},
    "answers": lambda: ["x"],
    "tests": lambda: [("x is two", "x == 2", "set x to 2")],
    # the bug package's checks (the argument they check is called "value" here)
    "value": lambda: [1.0, 2.0],
}

#: values for one callable where the parameter's name means something else there
OVERRIDE = {
    "lib.dh.link_transform": {
        "alpha": lambda: 0.1,
        "a": lambda: 0.2,
        "theta": lambda: 0.3,
        "d": lambda: 0.1,
    },
    "lib.parallel.Planar3RRR.mode_angles": {"theta": lambda: ROBOT.ik(P2).theta},
    "lib.parallel.Planar3RRR.fk_batch": {"theta": lambda: ROBOT.ik([P2], mode="+++").theta},
    "lib.parallel.Planar3RRR.eliminant_terms": {
        "theta": lambda: ROBOT.ik([P2], mode="+++").theta,
        "samples": lambda: 16,
    },
    "lib.parallel.Planar3RRR.workspace": {"alpha": lambda: 0.0, "resolution": lambda: 20.0},
    "lib.parallel.Planar3RRR.singularity_map": {"alpha": lambda: 0.0, "resolution": lambda: 20.0},
    "lib.trajectory.via_points": {"mode": lambda: "rest"},
    "lib.trajectory.quintic": {"t": lambda: [0.0, 1.0, 2.0]},
    "lib.arm_paths.plan_around": {"spheres": lambda: [], "max_lift": lambda: 0.02},
    "lib.parallel.Planar3RRR": {"r": lambda: 130.0},
    "lib.bug.worlds.random_obstacles": {"radius": lambda: (0.3, 0.8)},
    "lib.arm_paths.arm_clearance": {"q": lambda: [[0.1, 1.2, -0.8, -1.0, 0.0]]},
    "lib.dh.chain_frames": {"a": lambda: [0.0, 1.0], "q": lambda: [0.3, -0.2]},
    "lib.dh.chain_transform": {"a": lambda: [0.0, 1.0], "q": lambda: [0.3, -0.2]},
    "lib.obstacles.path_deviation": {"points": lambda: [[0.2, 0.08, 0.12], [0.2, 0.06, 0.14]]},
    "lib.trajectory.blend_profile": {"t": lambda: None, "duration": lambda: None},
    "lib.bug.sensor.endpoints": {"obstacles": lambda: None},
    "lib.bug.geometry.Geometry.clear": {
        "a": lambda: np.array([1.0, 1.0]),
        "b": lambda: np.array([6.0, 1.0]),
    },
    "lib.bug.geometry.Geometry.segments_free": {
        "a": lambda: np.array([[1.0, 1.0]]),
        "b": lambda: np.array([[6.0, 6.0]]),
    },
    "lib.bug.geometry.Geometry.free_length": {"x": lambda: np.array([1.0, 1.0])},
    "lib.bug.geometry.Geometry.visible": {"x": lambda: np.array([1.0, 1.0])},
    "lib.bug.geometry.Geometry.endpoints": {"x": lambda: np.array([1.0, 1.0])},
    "lib.bug.geometry.Geometry.circle_crossings": {
        "x": lambda: np.array([3.5, 3.5]),
        "radius": lambda: 0.7,
        "edges": lambda: [0, 1, 2],
    },
    "lib.obstacles.segment_projection": {
        "a": lambda: np.array([0.0, 0.0, 0.0]),
        "b": lambda: np.array([1.0, 0.0, 0.0]),
        "c": lambda: np.array([0.5, 1.0, 0.0]),
    },
    "lib.bug.geometry.Geometry": {"obstacles": lambda: bug.check_obstacles(SMALL)},
    "lib.bug.planners.goal_in_reach": {"x": lambda: np.array([5.98, 6.0])},
    "lib.bug.planners.can_move_toward": {"x": lambda: np.array([1.0, 1.0])},
    "lib.bug.planners.straight_step": {"mode": lambda: bug.MOTION_TO_GOAL},
    "lib.bug.result.Recorder.add": {
        "pts": lambda: np.array([[1.5, 1.0]]),
        "mode": lambda: bug.MOTION_TO_GOAL,
    },
    "lib.bug.result.Recorder.arrive": {"mode": lambda: bug.MOTION_TO_GOAL},
    "lib.bug.result.vocabulary": {
        "value": lambda: "blocked",
        "kind": lambda: bug.Cause,
        "name": lambda: "value",
    },
    "lib.bug.sensor.cast_rays": {"x": lambda: np.array([1.0, 1.0])},
    "lib.bug.experiments.run_experiment": {"names": lambda: ["Bug2"]},
    "lib.bug.experiments.Experiment.less": {"a": lambda: "Bug2", "b": lambda: "TB R=1"},
    "lib.bug.experiments.Experiment.worst": {"than": lambda: "TB R=1"},
    "lib.bug.checks.array": {"name": lambda: "value"},
    "lib.bug.checks.count": {"value": lambda: 3, "name": lambda: "value"},
    "lib.bug.checks.positive": {"value": lambda: 0.5, "name": lambda: "value"},
    "lib.bug.checks.non_negative": {"value": lambda: 0.5, "name": lambda: "value"},
    "lib.bug.checks.point": {"name": lambda: "value"},
    "lib.bug.checks.seed": {"value": lambda: 3},
    "lib.bug.checks.instance": {
        "value": lambda: 0.5,
        "cls": lambda: float,
        "name": lambda: "value",
    },
    "lib.bug.checks.fast_number": {"value": lambda: 0.5, "name": lambda: "value"},
    "lib.bug.checks.fast_positive": {"value": lambda: 0.5, "name": lambda: "value"},
    "lib.bug.checks.fast_array": {"name": lambda: "value"},
    "lib.bug.checks.fast_point": {"name": lambda: "value"},
    "lib.bug.checks.points": {"name": lambda: "value"},
    "lib.bug.checks.sensor_range": {"value": lambda: 1.0},
    "lib.bug.checks.world_array": {"name": lambda: "value"},
    "lib.bug.checks.world_point": {"name": lambda: "value"},
    "lib.bug.checks.world_positive": {"value": lambda: 0.5, "name": lambda: "value"},
    "lib.bug.checks.world_range": {"value": lambda: 1.0},
}

#: the argument a message names where it is not the parameter's own name: a check of the bug
#: package takes ``value`` and names the argument it checks
NAMED_AS = {
    ("lib.bug.checks.seed", "value"): "seed",
    ("lib.bug.checks.sensor_range", "value"): "sensor_range",
    ("lib.bug.checks.world_range", "value"): "sensor_range",
}

#: probes that fail because of lib.bug's own code, each "qualified name:parameter": the
#: argument is used unchecked (a wrong type ends in a TypeError or ValueError of numpy or
#: Python that does not name it, or in an AttributeError, IndexError, OverflowError or
#: ZeroDivisionError), or a message names another argument than the one at fault. Most are the
#: planners' shared machinery (Geometry, Ring, Recorder, the step helpers, the ray casts),
#: public so that sibling modules can use it. Marked xfail(strict=True): a probe that starts
#: to pass turns the test red until its entry is removed here.
BUG_PACKAGE_FAULTS = set()

#: the same outside lib.bug: messages that name another argument than the one changed, a
#: warning, and arguments of lib.exercises used unchecked
LIB_FAULTS = set()


def _modules():
    names = ["lib"] + sorted(m.name for m in pkgutil.walk_packages(lib.__path__, "lib."))
    for name in names:
        room = name.split(".")[:2]  # lib.plotting.arm is in the room lib.plotting
        if ".".join(room) in DRAWING or any(part.startswith("_") for part in name.split(".")):
            continue
        yield importlib.import_module(name)


def _qualified(obj):
    return f"{obj.__module__}.{obj.__qualname__}"


def public_callables():
    """{qualified name: callable} for every public function, input class and method."""
    found = {}
    for module in _modules():
        exported = getattr(module, "__all__", None)
        names = exported or [n for n in vars(module) if not n.startswith("_")]
        for name in names:
            obj = getattr(module, name)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue
            # a name the module defines, or one it exports on purpose (not a mere import)
            if obj.__module__ != module.__name__ and not exported:
                continue
            if (
                not obj.__module__.startswith("lib.")
                or ".".join(obj.__module__.split(".")[:2]) in DRAWING
            ):
                continue
            if inspect.isclass(obj) and issubclass(obj, (BaseException, enum.Enum)):
                continue  # errors, and the vocabularies (statuses, reasons): no inputs
            found[_qualified(obj)] = obj
            if inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    if not attr.startswith("_") and inspect.isfunction(member):
                        found[f"{_qualified(obj)}.{attr}"] = member
    return found


CALLABLES = public_callables()


def _parameters(qualname):
    obj = CALLABLES[qualname]
    if inspect.isclass(obj):
        sig = inspect.signature(obj)
    else:
        sig = inspect.signature(obj)
    return [
        p
        for p in sig.parameters.values()
        if p.name != "self" and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
    ]


def _owner(qualname):
    """The class a method belongs to, or None for a function or a constructor."""
    head, _, _ = qualname.rpartition(".")
    owner = CALLABLES.get(head)
    return head if inspect.isclass(owner) else None


def _base(qualname, param):
    chosen = OVERRIDE.get(qualname, {}).get(param.name) or BASE.get(param.name)
    if chosen is not None:
        return chosen()
    if param.default is not param.empty:
        return param.default
    raise KeyError(f"{qualname}: no valid value for parameter {param.name!r}")


def _target(qualname):
    obj = CALLABLES[qualname]
    owner = _owner(qualname)
    if owner is None:
        return obj
    if owner in RECORD_INSTANCES:
        return getattr(RECORD_INSTANCES[owner](), obj.__name__)
    cls = CALLABLES[owner]
    kwargs = {p.name: _base(owner, p) for p in _parameters(owner)}
    return getattr(cls(**kwargs), obj.__name__)


def entries():
    """(qualified name, parameter name) for every argument of every covered callable."""
    out = []
    for qualname in sorted(CALLABLES):
        if qualname in RECORDS:
            continue
        owner = _owner(qualname)
        if owner in RECORDS and owner not in RECORD_INSTANCES:
            continue  # reported by test_every_callable_is_covered
        out.extend((qualname, p.name) for p in _parameters(qualname))
    return out


ENTRIES = entries()


def _call(qualname, replace=None, value=None):
    kwargs = {p.name: _base(qualname, p) for p in _parameters(qualname)}
    if replace is not None:
        kwargs[replace] = value
    return _target(qualname)(**kwargs)


def _arrays(result, depth=0):
    """The float arrays in a result (plain arrays, tuples, dataclass fields)."""
    if depth > 3:
        return
    if isinstance(result, (float, np.floating)):
        yield np.asarray(result)
    elif isinstance(result, np.ndarray) and result.dtype.kind == "f":
        yield result
    elif isinstance(result, (tuple, list)):
        for item in result:
            yield from _arrays(item, depth + 1)


#: named errors that answer the question (no IK branch follows this path) whichever argument
#: made it so
ANSWERS = (arm_paths.NoBranchError,)

FORBIDDEN = (
    OverflowError,
    IndexError,
    AttributeError,
    ZeroDivisionError,
    LinAlgError,
    GEOSException,
    KeyError,
    RecursionError,
    MemoryError,
)


def check(qualname, name, value):
    """Call ``qualname`` with ``value`` for argument ``name``; assert the rules above."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a RuntimeWarning (overflow, a silent NaN) fails
        try:
            result = _call(qualname, name, value)
        except FORBIDDEN as err:
            raise AssertionError(
                f"{qualname}({name}={value!r}) raised {type(err).__name__}: {err}"
            ) from err
        except Warning as err:
            raise AssertionError(
                f"{qualname}({name}={value!r}) warned {type(err).__name__}: {err}"
            ) from err
        except ANSWERS:
            return "answer"
        except (ValueError, TypeError) as err:
            name = NAMED_AS.get((qualname, name), name)
            assert name in leading_names(str(err)), (
                f"{qualname}({name}={value!r}): the message does not start with {name!r}: "
                f"{type(err).__name__}: {err}"
            )
            return "error"
    if _finite(value):
        for arr in _arrays(result):
            assert not np.isnan(arr).any(), f"{qualname}({name}={value!r}) returned NaN"
    return "result"


def leading_names(message):
    """The argument names a message starts with: ``"u = 0.1 is ..."`` gives ``["u"]``, and
    ``"u and duration disagree: ..."`` (two arguments, each valid alone, that clash) gives
    ``["u", "duration"]``."""
    match = re.match(r"(\w+)((?: and \w+)*)", message)
    if not match:
        return []
    return [match.group(1)] + match.group(2).split(" and ")[1:]


def test_leading_names_reads_one_name_or_a_clash():
    assert leading_names("u = 0.1 is too low") == ["u"]
    assert leading_names("u and duration disagree: 3 s needed") == ["u", "duration"]
    assert leading_names("t and duration and r: ...") == ["t", "duration", "r"]
    assert leading_names("uu must be positive") == ["uu"]
    assert "u" not in leading_names("uu must be positive")
    assert leading_names(" u") == []


def _finite(value):
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        return False
    return bool(np.all(np.isfinite(arr)))


#: the fixed bad values every argument receives (0.1, 3.0 and 7: plain numbers that may clash
#: with the other arguments, a duration shorter than the times asked for, a safety distance
#: that swallows the start, a step budget too small for the distance; -1.1e44: huge but below
#: the 1e50 that lib refuses outright; a single point where a path is expected)
FIXED = [
    None,
    True,
    "text",
    "",
    1j,
    [1j, 2.0],
    np.nan,
    np.inf,
    -np.inf,
    0,
    -1,
    0.0,
    -1.0,
    5e-324,
    1e-300,
    0.1,
    3.0,
    7,
    -1.1e44,
    1e300,
    -1e300,
    1.7e308,
    10**400,
    -(10**400),
    2**64,
    10**12,
    [],
    [[]],
    [[], []],
    [1.0, np.nan],
    [[1.0, 2.0], [3.0]],
    np.empty(0),
    np.empty((0, 3)),
    np.empty((0, 2)),
    np.zeros((2, 2, 2)),
    np.ones(3) * 1e300,
    np.ones((1, 3)),
    np.ones((2, 3)),
    np.array(["a", "b"]),
    {"a": 1},
    object(),
]


def test_the_fault_lists_name_only_probes_that_exist():
    # each list names probes of its own rooms, and only probes that this file runs
    probes = {f"{q}:{n}" for q, n in ENTRIES}
    assert all(entry.startswith("lib.bug.") for entry in BUG_PACKAGE_FAULTS)
    assert not any(entry.startswith("lib.bug.") for entry in LIB_FAULTS)
    assert BUG_PACKAGE_FAULTS <= probes
    assert LIB_FAULTS <= probes


def test_every_callable_is_covered():
    # every public class is either an input type (its constructor probed) or a record with
    # an instance for its methods; every parameter has a valid value; the base calls work
    missing = []
    for qualname in CALLABLES:
        owner = _owner(qualname)
        if owner in RECORDS and owner not in RECORD_INSTANCES:
            missing.append(f"{qualname}: a method of a record with no instance here")
        if qualname in RECORDS:
            continue
        for p in _parameters(qualname):
            try:
                _base(qualname, p)
            except KeyError as err:
                missing.append(str(err))
    assert not missing
    assert len(CALLABLES) >= 70


@pytest.mark.parametrize("qualname", sorted({q for q, _ in ENTRIES}))
def test_the_valid_call_works(qualname):
    # the base arguments are valid, so that each probe changes exactly one thing
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        _call(qualname)


def _marked(entries, run):
    faults = BUG_PACKAGE_FAULTS | LIB_FAULTS
    return [
        pytest.param(
            q,
            n,
            marks=pytest.mark.xfail(
                reason="a known fault of lib (BUG_PACKAGE_FAULTS, LIB_FAULTS)",
                run=run,
                strict=True,
                raises=AssertionError,
            ),
        )
        if f"{q}:{n}" in faults
        else (q, n)
        for q, n in entries
    ]


@pytest.mark.parametrize(("qualname", "name"), _marked(ENTRIES, run=True))
def test_fixed_bad_values(qualname, name):
    for value in FIXED:
        check(qualname, name, value)


finite = st.floats(allow_nan=False, allow_infinity=False)
junk = st.one_of(
    st.none(),
    st.booleans(),
    st.text(max_size=3),
    st.integers(),
    st.integers(-(10**500), 10**500),
    finite,
    st.sampled_from([np.nan, np.inf, -np.inf]),
    st.complex_numbers(max_magnitude=1e10, allow_nan=False),
    st.lists(finite | st.sampled_from([np.nan]), max_size=6),
    st.lists(st.lists(finite, min_size=0, max_size=5), max_size=4),
    st.integers(0, 4)
    .flatmap(lambda k: st.lists(finite, min_size=k, max_size=k))
    .map(lambda row: np.array(row).reshape(-1, 1) if len(row) % 2 else np.array(row)),
)


@pytest.mark.parametrize(("qualname", "name"), _marked(ENTRIES, run=False))
@settings(max_examples=6, suppress_health_check=list(HealthCheck), deadline=None, database=None)
@given(value=junk)
def test_generated_bad_values(qualname, name, value):
    check(qualname, name, value)


def test_records_are_dataclasses():
    # the records skipped as entry points are what lib returns, not input types
    for qualname in RECORDS:
        assert dataclasses.is_dataclass(CALLABLES[qualname]), qualname
