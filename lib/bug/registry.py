"""The planner set of chapter 5, the sensing ranges it tries, and ``run_planners``.

One registry for the chapter, the panels and the tests: ``PLANNERS`` maps a name to a planner
``f(obstacles, start, goal, **options)`` and ``SENSING_RANGES`` lists the ranges R of Tangent
Bug's runs (``"TB R=<R>"`` in ``PLANNERS``).
"""

from collections.abc import Iterable
from functools import partial

import numpy as np

from lib.bug.checks import sensor_range as check_range
from lib.bug.planners import bug1, bug2
from lib.bug.tangent import tangent_bug
from lib.bug.worlds import World

SENSING_RANGES = (0.0, 0.5, 1.0, 2.0, np.inf)
"""The sensing ranges R of Tangent Bug's runs: tactile, three finite ones and unlimited."""


def tb_name(sensor_range):
    """The registry name of Tangent Bug with range R: ``"TB R=1"``, ``"TB R=inf"``."""
    sensor_range = check_range(sensor_range)
    return f"TB R={sensor_range:g}"


PLANNERS = {
    "Bug1": bug1,
    "Bug2": bug2,
    **{tb_name(r): partial(tangent_bug, sensor_range=r) for r in SENSING_RANGES},
}
"""The planner set of chapter 5: name -> ``planner(obstacles, start, goal, **options)``."""


def run_planners(world, names=None, **options):
    """Run the planners ``names`` (all of ``PLANNERS`` by default) on a ``World``, with the
    same ``options`` (step, safety, max_steps): name -> ``BugResult``.

    >>> from lib.bug.worlds import empty_world
    >>> sorted(run_planners(empty_world(), ["Bug1", "TB R=inf"]))
    ['Bug1', 'TB R=inf']
    """
    if not isinstance(world, World):
        raise TypeError(f"world must be a World, got {world!r:.80}")
    if isinstance(names, str) or not (names is None or isinstance(names, Iterable)):
        raise TypeError(f"names must be a sequence of planner names, got {names!r:.80}")
    names = list(PLANNERS) if names is None else list(names)
    unknown = [name for name in names if not isinstance(name, str) or name not in PLANNERS]
    if unknown:
        raise ValueError(f"names must be taken from {list(PLANNERS)}, got {unknown}")
    return {
        name: PLANNERS[name](world.obstacles, world.start, world.goal, **options) for name in names
    }
