"""Every drawing and animation of the book, one module by subject. Math lives in the other
rooms of lib; this package only draws.

- :mod:`lib.plotting.arm`: the AL5B, its workspace, solution-count maps, profiles and paths;
- :mod:`lib.plotting.parallel`: the planar 3-RRR robot, its modes, workspaces, singularities;
- :mod:`lib.plotting.bug`: bug worlds, range scans, planners' paths, grids of runs;
- :mod:`lib.plotting.flowchart`: flowcharts of algorithms;
- :mod:`lib.plotting.player`: the animations and their HTML player;
- :mod:`lib.plotting.style`: the book's one figure style, which importing this package makes
  matplotlib's settings, for lib's figures and the notebooks' own alike.

Drawing functions take an axis and return their artists, so an animation or a slider can move
them in place; they never call ``plt.figure`` or ``plt.show``. Every name is re-exported here,
so a notebook writes ``plotting.draw_arm`` whatever module holds it.
"""

from lib.plotting.arm import (
    ARM_COLOUR,
    AXIS_COLOURS,
    COUNT_COLOURS,
    REACH,
    animate_arm,
    animate_workspace_sweep,
    arm_figure,
    configurations_figure,
    count_map,
    count_maps_figure,
    draw_arm,
    draw_frame,
    draw_spheres,
    paths_figure,
    profiles_figure,
    setup_arm_axes,
    update_arm,
    workspace_figure,
)
from lib.plotting.bug import (
    CAUSE_MARKERS,
    MODE_COLOURS,
    OBSTACLE_COLOUR,
    SHORTEST_COLOUR,
    animate_bug,
    draw_path,
    draw_scan,
    draw_shortest,
    draw_world,
    mode_legend,
    paths_grid_figure,
    update_scan,
)
from lib.plotting.flowchart import (
    FLOW_KINDS,
    TANGENT_BUG_FLOW,
    flowchart,
    flowchart_figure,
)
from lib.plotting.parallel import (
    LEG_COLOURS,
    PLATFORM_COLOUR,
    animate_parallel,
    assemblies_figure,
    draw_parallel,
    draw_pose_circle,
    parallel_modes_figure,
    pose_circle_figure,
    singularity_figure,
    workspaces_figure,
)
from lib.plotting.player import (
    Animation,
    animation_html,
)
from lib.plotting.style import apply as _apply_style

# the book's figure style, for every figure made from here on (lib's and the notebooks'); the
# import above also makes the module ``style`` an attribute of this package
_apply_style()

__all__ = [
    "style",
    "Animation",
    "animation_html",
    "AXIS_COLOURS",
    "ARM_COLOUR",
    "REACH",
    "setup_arm_axes",
    "draw_frame",
    "draw_arm",
    "update_arm",
    "arm_figure",
    "configurations_figure",
    "draw_spheres",
    "animate_arm",
    "workspace_figure",
    "animate_workspace_sweep",
    "COUNT_COLOURS",
    "count_map",
    "count_maps_figure",
    "profiles_figure",
    "paths_figure",
    "LEG_COLOURS",
    "PLATFORM_COLOUR",
    "draw_parallel",
    "draw_pose_circle",
    "pose_circle_figure",
    "parallel_modes_figure",
    "assemblies_figure",
    "workspaces_figure",
    "singularity_figure",
    "animate_parallel",
    "MODE_COLOURS",
    "CAUSE_MARKERS",
    "OBSTACLE_COLOUR",
    "SHORTEST_COLOUR",
    "draw_world",
    "draw_scan",
    "update_scan",
    "draw_path",
    "draw_shortest",
    "mode_legend",
    "paths_grid_figure",
    "animate_bug",
    "FLOW_KINDS",
    "flowchart",
    "flowchart_figure",
    "TANGENT_BUG_FLOW",
]
