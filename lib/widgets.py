"""Interactive panels for the notebooks, built on :mod:`lib.plotting`.

Sliders are in whole degrees, with limits that are multiples of the step so the browser's
snapping never moves a value. A panel redraws through ``interactive_output``; the first
drawing is made when the panel is built, so the static book shows it.
"""

import ipywidgets as w
import matplotlib.pyplot as plt
import numpy as np

from lib import lynxmotion, plotting


def joint_sliders(q0_deg=(0, 90, -90, -45, 0), step=1):
    """One integer slider per joint, in degrees, over :data:`lib.lynxmotion.LIMITS`."""
    q0_deg = np.asarray(q0_deg, dtype=float)
    if q0_deg.shape != (lynxmotion.N_JOINTS,):
        raise ValueError(f"q0_deg must have shape (5,), got shape {q0_deg.shape}")
    limits = np.round(np.degrees(lynxmotion.LIMITS)).astype(int)
    sliders = {}
    for i, ((lo, hi), value) in enumerate(zip(limits, q0_deg, strict=True)):
        if not lo <= value <= hi:
            raise ValueError(f"q0_deg[{i}] = {value} lies outside the range [{lo}, {hi}] deg")
        sliders[f"q{i + 1}"] = w.IntSlider(
            value=int(round(value)), min=int(lo), max=int(hi), step=step,
            description=f"q{i + 1} [deg]", continuous_update=False,
            style={"description_width": "70px"}, layout=w.Layout(width="360px"),
        )
    return sliders


def arm_panel(q0_deg=(0, 90, -90, -45, 0)):
    """Joint sliders q1..q5 that redraw the AL5B with its frames and print the tool pose.

    Returns the ``ipywidgets.HBox`` to display.
    """
    sliders = joint_sliders(q0_deg)

    def show(**q_deg):
        q = np.radians([q_deg[f"q{i + 1}"] for i in range(lynxmotion.N_JOINTS)])
        p = lynxmotion.position(q)
        psi = np.degrees(lynxmotion.pitch(q))
        fig, _, _ = plotting.arm_figure(q, figsize=(5.0, 4.6))
        fig.suptitle(f"p = ({p[0]:.4f}, {p[1]:.4f}, {p[2]:.4f}) m,  pitch = {psi:.0f} deg",
                     fontsize=10)
        plt.show()

    out = w.interactive_output(show, sliders)
    return w.HBox([w.VBox(list(sliders.values())), out])
