"""Bug planners in polygon worlds: range sensor, Bug1, Bug2, Tangent Bug and the shortest safe
path (report ch. 3).

A world is a list of polygon obstacles, each a ``(k, 2)`` array of vertices, plus a start and
a goal; lengths are in the world's own unit. Obstacles may touch or overlap: the robot then
meets their union. The rooms:

- ``worlds``: ``World``, the named worlds, the random obstacle generator and the
  elongated convex obstacles (``elongated_convex_world``);
- ``sensor``: the exact ray-cast ``scan``, the report's sampled sensor (``sampled_scan``) and
  the intervals of continuity (``endpoints``);
- ``checks``: the input checks of the bug package (on top of ``lib._checks``);
- ``geometry``: the obstacles grown by the safety distance (``Geometry``, ``Ring``), the
  checked arguments of a planner (``setup`` -> ``Setup``), ``clearance`` of a path;
- ``planners``: the robot model every planner shares, ``bug1``, ``bug2``;
- ``tangent``: ``tangent_bug``;
- ``shortest``: ``shortest_path``, the yardstick;
- ``registry``: ``PLANNERS``, ``SENSING_RANGES`` and ``run_planners``;
- ``result``: ``BugResult``, ``Recorder`` and the vocabulary (StrEnums): ``Mode``, ``Cause``
  (of a mode switch), ``Status`` (how a run ended), ``Phase`` (a planner's state within a mode).

Everything public is re-exported here: ``from lib import bug; bug.tangent_bug(...)``.
"""

from lib.bug.checks import check_obstacles
from lib.bug.geometry import (
    QUAD_SEGS,
    WORK_LIMIT,
    Geometry,
    Ring,
    Setup,
    clearance,
    clearance_tolerance,
    safety_rings,
    setup,
)
from lib.bug.planners import bug1, bug2, can_move_toward, direction_rule, goal_in_reach
from lib.bug.registry import PLANNERS, SENSING_RANGES, run_planners, tb_name
from lib.bug.result import (
    BLOCKED,
    BOUNDARY_FOLLOWING,
    CAUSES,
    LEAVE_CONDITION,
    LOCAL_MINIMUM,
    LOOP_CLOSED,
    MOTION_TO_GOAL,
    BugResult,
    Cause,
    Mode,
    Phase,
    Recorder,
    Status,
)
from lib.bug.sensor import cast_rays, endpoints, polygon_edges, ray_hits, sampled_scan, scan
from lib.bug.shortest import ShortestPath, shortest_path
from lib.bug.tangent import tangent_bug
from lib.bug.worlds import (
    WORLDS,
    World,
    elongated_convex_world,
    empty_world,
    enclosed_world,
    random_obstacles,
    report_world,
    trap_world,
    wall_world,
)

__all__ = [
    "BLOCKED",
    "BOUNDARY_FOLLOWING",
    "CAUSES",
    "LEAVE_CONDITION",
    "LOCAL_MINIMUM",
    "LOOP_CLOSED",
    "MOTION_TO_GOAL",
    "PLANNERS",
    "QUAD_SEGS",
    "SENSING_RANGES",
    "WORK_LIMIT",
    "WORLDS",
    "BugResult",
    "Cause",
    "Geometry",
    "Mode",
    "Phase",
    "Recorder",
    "Ring",
    "Setup",
    "ShortestPath",
    "Status",
    "World",
    "bug1",
    "bug2",
    "can_move_toward",
    "cast_rays",
    "check_obstacles",
    "clearance",
    "clearance_tolerance",
    "direction_rule",
    "elongated_convex_world",
    "empty_world",
    "enclosed_world",
    "endpoints",
    "goal_in_reach",
    "polygon_edges",
    "random_obstacles",
    "ray_hits",
    "report_world",
    "run_planners",
    "safety_rings",
    "sampled_scan",
    "scan",
    "setup",
    "shortest_path",
    "tangent_bug",
    "tb_name",
    "trap_world",
    "wall_world",
]
from lib.bug.experiments import Experiment, Share, random_world, run_experiment

__all__ += ["Experiment", "Share", "random_world", "run_experiment"]
