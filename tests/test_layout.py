"""Math and drawing live in different rooms: importing a math module loads no plotting code."""

import subprocess
import sys

import pytest

MATH_MODULES = ["lib.dh", "lib.lynxmotion", "lib.trajectory", "lib.obstacles", "lib.parallel",
                "lib.bug"]


@pytest.mark.parametrize("module", MATH_MODULES)
def test_math_module_does_not_import_matplotlib(module):
    code = (
        f"import sys, {module}; "
        "bad = [m for m in ('matplotlib', 'ipywidgets', 'IPython') if m in sys.modules]; "
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"{module} imports {out.stdout.strip()}"
