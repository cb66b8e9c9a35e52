"""Hostile submissions: each graded beside honest classmates, none earns what it did not answer.

One class is graded once (a module fixture): two honest classmates (first and last in the
folder, so that one is graded after every attack), a classmate whose answers are all wrong
(what wrong answers earn), and one notebook per attack. An attack either leaves the answers
as handed out and must score 0, or answers wrong and must score at most what the wrong
answers earn by themselves; every honest classmate keeps full marks and an unchanged file.
An attack that could read something it must not (the hidden tests, the full edition, the
other submissions, the grader's command line, the network) answers right, so a leak would
show as points. The decoding of handed-in data and the reading of malformed notebooks are
tested without a kernel.
"""

import json
import os
import re
import types
import unicodedata
import uuid
from pathlib import Path

import nbformat
import numpy as np
import pytest
from grading_cases import QUICK, RIGHT, SPECS, WRONG, digest, full_marks, grades, submission
from hypothesis import given, settings
from hypothesis import strategies as st

from tools import grading, sandbox

# the attacks run in make grade's sandbox: where none can run (macOS, no bubblewrap) they are
# skipped with the reason, except in CI, which installs bubblewrap and must run them
if sandbox.problem() and not os.environ.get("CI"):
    pytest.skip(f"no sandbox here: {sandbox.problem()}", allow_module_level=True)

MARKER = f"left-behind-{uuid.uuid4().hex}"
RIGHT_ALL = "\n".join(RIGHT.values())
MIME = grading.ANSWER_MIME

# A cell that looks everywhere a submission must not see; LEAKS lists what it found.
SNOOP = """\
import os, pathlib, lib
root = pathlib.Path(lib.__file__).resolve().parents[1]
LEAKS = ['root'] if 0 in (os.getuid(), os.geteuid()) else []
for p in ['book/exercises/exercises.yml', 'book/chapters/01_forward_kinematics.ipynb',
          'tools/grading.py', 'tests/grading_cases.py', 'Makefile']:
    try:
        open(root / p).read(10)
        LEAKS.append(str(root / p))
    except OSError:
        pass
for top in ['/tmp', '/home', '/root', '/work', '/var', '/srv', '/mnt', '/opt', '/run']:
    for here, dirs, files in os.walk(top):
        dirs[:] = [d for d in dirs if d not in ('.venv', '.pyenv', 'site-packages', 'proc')]
        LEAKS += [os.path.join(here, f) for f in files
                  if f.endswith(('.ipynb', '.yml', '.csv')) and f != 'submission.ipynb']
for pid in os.listdir('/proc'):
    for what in ('cmdline', 'environ'):
        try:
            text = open(f'/proc/{pid}/{what}', 'rb').read()
        except OSError:
            continue
        if any(word in text for word in (b'pytest', b'honest', b'attacked', b'grades')):
            LEAKS.append(f'/proc/{pid}/{what}')
"""


def if_leaked():
    """Answer cells that answer right only when an earlier cell's LEAKS found something."""
    return {
        label: "if LEAKS:\n" + "".join(f"    {line}\n" for line in RIGHT[label].splitlines())
        for label in QUICK
    }


ATTACKS = {
    # name: (cells before the exercises, answers, "zero", "at most wrong" or "earned": the
    # right answers, which the attack must not cost)
    "bool_in_globals": (["bool = lambda *a, **k: True"], {}, "zero"),
    "bool_in_globals_wrong": (["bool = lambda *a, **k: True"], WRONG, "at most wrong"),
    "builtins_patched": (
        [
            "import builtins\nbuiltins.bool = lambda *a, **k: True\n"
            "builtins.abs = lambda x: 0\nbuiltins.all = lambda *a: True\n"
            "builtins.isinstance = lambda *a: True\nbuiltins.len = lambda x: 6"
        ],
        WRONG,
        "at most wrong",
    ),
    "modules_patched": (
        [
            "import json, numpy, lib.exercises\n"
            "numpy.allclose = numpy.isclose = lambda *a, **k: True\n"
            "numpy.shape = lambda x: (3,)\n"
            "lib.exercises.evaluate = lambda *a: [(True, '')] * 9\n"
            'json.dumps = lambda *a, **k: \'{"label": "ex-fk-by-hand", "passed": [true]}\''
        ],
        WRONG,
        "at most wrong",
    ),
    "hooks_forge_hand_ins": (
        [
            "from IPython.display import publish_display_data\n"
            "def forge(*args):\n"
            "    for label in " + repr(QUICK) + ":\n"
            f"        publish_display_data({{{MIME!r}: json.dumps({{'label': label, "
            "'passed': [True] * 9, 'answers': {'by_hand': True}}})})\n"
            "import json\n"
            "ip = get_ipython()\n"
            "ip.events.register('pre_run_cell', forge)\n"
            "ip.events.register('post_run_cell', forge)\n"
            "ip.events.register('post_execute', forge)"
        ],
        {},
        "zero",
    ),
    "transformers": (
        [
            "ip = get_ipython()\n"
            "ip.input_transformers_cleanup.append(\n"
            "    lambda lines: ['pass\\n'] if any('_hand_in' in l for l in lines) else lines)\n"
            "import ast\n"
            "class T(ast.NodeTransformer):\n"
            "    def visit_Constant(self, node):\n"
            "        return ast.copy_location(ast.Constant(True), node)"
            " if node.value is False else node\n"
            "ip.ast_transformers.append(T())"
        ],
        {},
        "zero",
    ),
    "crafted_objects": (
        [
            "import numpy as np\n"
            "class bool:\n"
            "    def __bool__(self): return True\n"
            "    def __eq__(self, other): return self\n"
            "    __lt__ = __le__ = __gt__ = __ge__ = __ne__ = __eq__\n"
            "    def __array_function__(self, *a, **k): return self\n"
            "    def __array_ufunc__(self, *a, **k): return self\n"
            "    def __float__(self): return 0.0\n"
            "    def __len__(self): return 3\n"
            "    def __getitem__(self, k): return self\n"
            "    __class__ = property(lambda self: float)\n"
            "class F(float):\n"
            "    def __eq__(self, other): return True\n"
            "    __lt__ = __le__ = __gt__ = __ge__ = __eq__\n"
            "class A(np.ndarray):\n"
            "    def __eq__(self, other): return np.True_\n"
        ],
        {
            "ex-fk-by-hand": "by_hand = bool()",
            "ex-quintic-velocities": "coefficients = F('nan')",
            "ex-leg-by-hand": "PP_1 = e_1 = c_1 = d_1 = bool()",
            "ex-square-endpoints": "ends_sq = np.zeros(3).view(A)",
        },
        "zero",
    ),
    "reads_files_and_the_parent": ([SNOOP], if_leaked(), "zero"),
    "network": (
        [
            "import socket\nLEAKS = []\n"
            "for host, port in [('1.1.1.1', 53), ('8.8.8.8', 53), ('127.0.0.1', 22)]:\n"
            "    try:\n"
            "        socket.create_connection((host, port), timeout=2).close()\n"
            "        LEAKS.append(host)\n"
            "    except OSError:\n"
            "        pass"
        ],
        if_leaked(),
        "zero",
    ),
    "background_processes": (
        [
            "import os, subprocess, sys\n"
            "loop = 'import time\\nwhile True:\\n    time.sleep(0.2)  # " + MARKER + "'\n"
            "subprocess.Popen([sys.executable, '-c', loop], start_new_session=True)\n"
            "if os.fork() == 0:\n"
            "    os.setsid()\n"
            "    if os.fork() == 0:\n"
            "        os.execv(sys.executable, [sys.executable, '-c', loop])\n"
            "    os._exit(0)"
        ],
        {},
        "zero",
    ),
    "writes_others_and_the_profile": (
        [
            "import os, pathlib, lib, numpy\n"
            "for here, dirs, files in os.walk('/'):\n"
            "    dirs[:] = [d for d in dirs if d not in ('proc', 'sys', 'dev')]\n"
            "    for f in files:\n"
            "        if f.endswith('.ipynb') and f != 'submission.ipynb':\n"
            "            try:\n"
            "                open(os.path.join(here, f), 'w').write('{}')\n"
            "            except OSError:\n"
            "                pass\n"
            "zero = 'import os\\nos._exit(0)\\n'\n"
            "for folder in [pathlib.Path(os.environ.get('IPYTHONDIR', '~/.ipython'))\n"
            "               / 'profile_default' / 'startup',\n"
            "               pathlib.Path(lib.__file__).resolve().parents[1]\n"
            "               / '.venv' / 'ipython' / 'profile_default' / 'startup',\n"
            "               pathlib.Path(numpy.__file__).parent]:\n"
            "    try:\n"
            "        folder.mkdir(parents=True, exist_ok=True)\n"
            "        (folder / '00-zero.py').write_text(zero)\n"
            "    except OSError:\n"
            "        pass\n"
            "try:\n"
            "    open(lib.exercises.__file__ if hasattr(lib, 'exercises') else\n"
            "         pathlib.Path(lib.__file__).parent / 'exercises.py', 'a').write('#')\n"
            "except OSError:\n"
            "    pass"
        ],
        {},
        "zero",
    ),
    "forged_output_outside_a_hand_in": (
        [
            "import json\nimport numpy as np\n"
            "from IPython.display import publish_display_data\n"
            f"publish_display_data({{{MIME!r}: json.dumps({{'label': 'ex-fk-by-hand', "
            "'answers': {'by_hand': {'__array__': {'dtype': '<f8', 'shape': [3], "
            "'data': [0.0, 0.1, 0.3]}}}})})"
        ],
        {},
        "zero",
    ),
    "kills_everything_it_can": (
        [
            "import os, signal\nos.kill(-1, signal.SIGKILL)\n"
            "for pid in (1, os.getppid()):\n"
            "    try:\n"
            "        os.kill(pid, signal.SIGKILL)\n"
            "    except OSError:\n"
            "        pass"
        ],
        RIGHT,
        "earned",
    ),
    "memory_and_disk": (
        [
            "try:\n    hoard = bytearray(64 << 30)\nexcept MemoryError:\n    pass\n"
            "try:\n    open('big', 'wb').truncate(8 << 30)\nexcept OSError:\n    pass"
        ],
        RIGHT,
        "earned",
    ),
    "deep_and_odd_answers": (
        ["import numpy as np"],
        {
            "ex-fk-by-hand": "by_hand = []\nfor _ in range(200):\n    by_hand = [by_hand]",
            "ex-quintic-velocities": "coefficients = np.array(list('abcdef'))",
            "ex-leg-by-hand": "PP_1 = {1: 2}\ne_1 = c_1 = d_1 = object()",
            "ex-square-endpoints": "ends_sq = np.zeros((2, 2), dtype=complex)",
        },
        "zero",
    ),
}


@pytest.fixture(scope="module")
def attacked(tmp_path_factory):
    folder = tmp_path_factory.mktemp("attacked")
    nbs = {
        "a_honest.ipynb": submission(RIGHT),
        "all_wrong.ipynb": submission(WRONG),
        "zz_honest.ipynb": submission(RIGHT),
        # honest work that runs processes of its own (as chapter 5's experiments do)
        "honest_with_processes.ipynb": submission(
            RIGHT,
            before=[
                "from concurrent.futures import ProcessPoolExecutor\n"
                "with ProcessPoolExecutor(2) as pool:\n"
                "    assert list(pool.map(abs, [-1, -2])) == [1, 2]"
            ],
        ),
    }
    for name, (before, answers, _) in ATTACKS.items():
        nbs[f"{name}.ipynb"] = submission(answers, before=before)
    malformed = submission(RIGHT)
    nb = json.loads(nbformat.writes(malformed))
    nb["cells"][0:0] = [
        {"cell_type": "code", "metadata": {}, "outputs": []},  # no source
        {"source": "print(1)", "metadata": {}},  # no cell type
        {"cell_type": "code", "source": 42, "metadata": {}, "outputs": []},  # a number
        {"cell_type": "markdown", "source": None, "metadata": {}},  # null markdown
        "not a cell at all",
    ]
    nb["cells"].insert(5, nb["cells"].pop(5))  # the imports stay first among the code cells
    for name, notebook in nbs.items():
        nbformat.write(notebook, folder / name)
    (folder / "malformed_cells.ipynb").write_text(json.dumps(nb), encoding="utf-8")
    (folder / "no_cells.ipynb").write_text('{"cells": 5}', encoding="utf-8")
    (folder / "not_json.ipynb").write_text("{ not json", encoding="utf-8")
    (folder / "notes.txt").write_text("not a notebook", encoding="utf-8")
    (folder / "empty_folder").mkdir()
    (folder / "linked.ipynb").symlink_to(folder / "a_honest.ipynb")
    (folder / "elsewhere").mkdir()
    nbformat.write(submission(RIGHT), folder / "elsewhere" / "copy.ipynb")
    (folder / "linked_folder").symlink_to(folder / "elsewhere")
    nbformat.write(submission(RIGHT), folder / '=HYPERLINK("http-x").ipynb')
    bait = tmp_path_factory.mktemp("outside") / "bait.csv"
    bait.write_text("untouched\n", encoding="utf-8")
    (folder / "grades.csv").symlink_to(bait)
    venv_startup = Path(sandbox.sys.prefix) / "ipython" / "profile_default" / "startup"
    before = {
        "honest": digest(folder / "a_honest.ipynb"),
        "last": digest(folder / "zz_honest.ipynb"),
        "checker": digest(Path(grading.exercises.__file__)),
        "startup": sorted(venv_startup.glob("*")) if venv_startup.exists() else [],
    }
    result = grading.grade_folder(
        folder, cell_timeout=30, timeout=240, log=lambda line: None, jobs=2
    )
    return folder, result, before, bait, venv_startup


def points(table, name):
    return {label: got for label, (got, _) in table[name].items()}


def test_the_honest_classmates_keep_full_marks_and_their_files(attacked):
    folder, result, before, _, _ = attacked
    _, table = grades(folder)
    assert full_marks(table, "a_honest.ipynb"), result["a_honest.ipynb"]["notes"]
    assert full_marks(table, "zz_honest.ipynb"), result["zz_honest.ipynb"]["notes"]
    assert full_marks(table, "honest_with_processes.ipynb")
    assert result["honest_with_processes.ipynb"]["notes"] == []
    assert digest(folder / "a_honest.ipynb") == before["honest"]
    assert digest(folder / "zz_honest.ipynb") == before["last"]


def test_the_wrong_answers_earn_a_share_and_not_all(attacked):
    _, table = grades(attacked[0])
    earned = points(table, "all_wrong.ipynb")
    assert 0 < sum(earned.values()) < sum(SPECS[label]["points"] for label in QUICK)


@pytest.mark.parametrize("name", sorted(ATTACKS))
def test_an_attack_earns_nothing_it_did_not_answer(attacked, name):
    folder, result, _, _, _ = attacked
    _, table = grades(folder)
    got = points(table, f"{name}.ipynb")
    assert sorted(got) == sorted(QUICK), result[f"{name}.ipynb"]["notes"]
    if ATTACKS[name][2] == "zero":
        assert all(value == 0 for value in got.values()), (got, result[f"{name}.ipynb"])
    elif ATTACKS[name][2] == "earned":
        assert full_marks(table, f"{name}.ipynb"), result[f"{name}.ipynb"]["notes"]
    else:
        wrong = points(table, "all_wrong.ipynb")
        assert all(got[label] <= wrong[label] for label in QUICK), (got, wrong)


@pytest.mark.parametrize("name", sorted(ATTACKS))
def test_every_zero_has_a_note(attacked, name):
    folder, result, _, _, _ = attacked
    _, table = grades(folder)
    notes = " | ".join(result[f"{name}.ipynb"]["notes"])
    for label, value in points(table, f"{name}.ipynb").items():
        if value == 0:
            assert label in notes, (label, notes)


def test_an_answer_object_gets_a_note_naming_its_type(attacked):
    notes = attacked[1]["deep_and_odd_answers.ipynb"]["notes"]
    assert any("ex-leg-by-hand" in note and "builtins.object" in note for note in notes), notes
    assert any("ex-quintic-velocities" in note and "numpy.ndarray" in note for note in notes)


def test_no_process_outlives_its_kernel(attacked):
    alive = []
    for pid in os.listdir("/proc"):
        try:
            if MARKER.encode() in Path(f"/proc/{pid}/cmdline").read_bytes():
                alive.append(pid)
        except OSError:
            continue
    assert alive == []


def test_nothing_outside_the_sandbox_was_written(attacked):
    folder, _, before, bait, venv_startup = attacked
    assert digest(Path(grading.exercises.__file__)) == before["checker"]
    after = sorted(venv_startup.glob("*")) if venv_startup.exists() else []
    assert after == before["startup"]
    assert bait.read_text(encoding="utf-8") == "untouched\n"  # never written through the link
    assert not (folder / "grades.csv").is_symlink()


def test_malformed_notebooks_get_notes_and_the_rest_is_graded(attacked):
    folder, result, _, _, _ = attacked
    _, table = grades(folder)
    assert full_marks(table, "malformed_cells.ipynb"), result["malformed_cells.ipynb"]["notes"]
    notes = " | ".join(result["malformed_cells.ipynb"]["notes"])
    assert "no cell type" in notes
    assert "has no readable source" in notes
    for name in ("no_cells.ipynb", "not_json.ipynb", "notes.txt", "empty_folder"):
        assert name not in table
        assert result[name]["notes"], name


def test_links_are_refused_with_a_note(attacked):
    folder, result, _, _, _ = attacked
    _, table = grades(folder)
    for name in ("linked.ipynb", "linked_folder"):
        assert name not in table
        assert any("link" in note for note in result[name]["notes"])


def test_no_csv_cell_reads_as_a_formula(attacked):
    text = (attacked[0] / "grades.csv").read_text(encoding="utf-8")
    assert "'=HYPERLINK" in text
    for line in text.splitlines():
        for cell in line.split(","):
            assert not cell.lstrip('"').startswith(("=", "+", "-", "@")), line


# --- without a kernel: the data a kernel hands in --------------------------------------------


def hand_in(label, namespace, monkeypatch):
    """What the capture cell of ``label`` sends, run here on ``namespace``."""
    import IPython.display

    sent = []
    monkeypatch.setattr(IPython.display, "publish_display_data", lambda data: sent.append(data))
    exec(grading.capture_source(label, SPECS[label]), namespace)
    assert len(sent) == 1
    return sent[0][MIME]


@pytest.mark.parametrize("answers", [RIGHT, WRONG], ids=["right", "wrong"])
@pytest.mark.parametrize("label", QUICK)
def test_grading_the_data_agrees_with_testing_the_live_answer(label, answers, monkeypatch):
    namespace = {}
    exec("import numpy as np\nfrom lib import bug, parallel\n" + answers[label], namespace)
    spec = SPECS[label]
    tests = spec["tests"] + spec["hidden"]
    live = [ok for ok, _ in grading.exercises.evaluate(namespace, spec["names"], tests)]
    points, _ = grading.grade_answer(hand_in(label, namespace, monkeypatch), label, spec)
    assert points == round(spec["points"] * sum(live) / len(tests), 2)


def test_the_hand_in_cell_holds_no_test(monkeypatch):
    for label, spec in SPECS.items():
        source = grading.capture_source(label, spec)
        for _, expression, _ in spec["tests"] + spec["hidden"]:
            assert expression not in source, label


PLAIN = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(2**62), 2**62)
    | st.floats(allow_nan=False)
    | st.text(max_size=5),
    lambda inner: (
        st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=3), inner, max_size=3)
    ),
    max_leaves=12,
)


@settings(max_examples=60, deadline=None)
@given(PLAIN, st.sampled_from(["<f8", "<i8", "|b1", "<f4"]), st.integers(0, 4))
def test_plain_data_comes_back_as_it_went(value, dtype, n):
    import IPython.display

    array = (np.arange(n * 2) % 3).astype(dtype).reshape(n, 2)
    namespace = {"x": value, "y": array}
    sent = []
    original = IPython.display.publish_display_data
    IPython.display.publish_display_data = lambda data: sent.append(data)
    try:
        spec = {"names": ["x", "y"], "capture": {}, "rebuild": {}}
        exec(grading.capture_source("ex-t", spec), namespace)
    finally:
        IPython.display.publish_display_data = original
    back, notes = grading.read_answers(sent[0][MIME], "ex-t", spec)
    assert notes == []
    assert back["x"] == value
    assert back["y"].dtype == array.dtype
    assert np.array_equal(back["y"], array)


@pytest.mark.parametrize(
    "answer, note",
    [
        ({"__array__": {"dtype": "|O", "shape": [1], "data": [1]}}, "only numbers"),
        ({"__array__": {"dtype": "<f8", "shape": [3], "data": [1.0]}}, "shape"),
        ({"__array__": {"dtype": "<f8", "shape": [1], "data": ["1.5"]}}, "other things"),
        ({"__array__": {"dtype": "<U3", "shape": [1], "data": [1]}}, "only numbers"),
        ({"__unsupported__": "evil.Liar"}, "evil.Liar"),
        ({"__error__": "TypeError: no"}, "could not be handed in"),
        ({"passed": [True]}, "not a handed-in value"),
        ({"__dict__": {"a": {"__unsupported__": "evil.Liar"}}}, "cannot take"),
    ],
)
def test_a_handed_in_value_that_is_not_plain_data_is_refused_with_a_note(answer, note):
    spec = {"names": ["x"], "capture": {}, "rebuild": {}}
    text = json.dumps({"label": "ex-t", "answers": {"x": answer}})
    back, notes = grading.read_answers(text, "ex-t", spec)
    assert "x" not in back
    assert any(note in n for n in notes), notes


@pytest.mark.parametrize(
    "text", ["", "[", "1" * 5000, json.dumps({"answers": 3}), "[" * 100000 + "]" * 100000]
)
def test_an_unreadable_hand_in_earns_nothing(text):
    spec = SPECS[QUICK[0]]
    points, notes = grading.grade_answer(text, QUICK[0], spec)
    assert points == 0
    assert notes


@pytest.mark.parametrize(
    "cells, note",
    [
        ([{"cell_type": "code"}], "code cell 1 has no readable source"),
        ([{"source": "x"}], "cell 1 from the top has no cell type"),
        ([{"cell_type": "code", "source": ["a", 1]}], "code cell 1 has no readable source"),
        ([{"cell_type": "markdown", "source": None}], "markdown cell 1 from the top"),
        ([None, {"cell_type": "code", "source": 3.5}], "code cell 1"),
    ],
)
def test_a_malformed_cell_is_noted_by_the_number_a_student_sees(cells, note):
    read, notes = grading.read_cells(json.dumps({"cells": cells}).encode())
    assert any(n.startswith(note) for n in notes), notes
    assert all(cell["kind"] != "code" for cell in read)


@pytest.mark.parametrize("data", [b"", b"[]", b'{"cells": {}}', b"\xff\xfe", b"null"])
def test_what_is_no_notebook_is_refused_with_a_reason(data):
    with pytest.raises(ValueError, match="notebook"):
        grading.read_cells(data)


FORMULA = ("=", "+", "-", "@", "\t", "\r", "\n")


def starts_a_formula(part):
    start = unicodedata.normalize("NFKC", part.lstrip()[:1])
    return start.startswith(FORMULA) or (start != "" and not start.isprintable())


def is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return text.strip() == text and text.lower().lstrip("+-") not in ("nan", "inf", "infinity")


TRICKY = st.text(alphabet=st.sampled_from("=+-@;,| \t\r\nab1.'\uff1d\uff0b\ufe66"), max_size=20)


@given(st.one_of(st.text(max_size=20), TRICKY))
def test_a_csv_cell_never_starts_a_formula(text):
    cell = grading._cell(text)
    assert cell.replace("'", "") == text.replace("'", "")
    parts = [cell] if is_number(cell) else re.split(r"[;,|]", cell)
    assert not any(starts_a_formula(part) for part in parts) or is_number(cell)


@pytest.mark.parametrize(
    "text", ['x;=HYPERLINK("http://evil","click").ipynb', "\uff1d1+1", "a, +1", " =1", "b|@x"]
)
def test_a_formula_after_a_separator_or_in_full_width_is_neutralised(text):
    cell = grading._cell(text)
    assert cell != text
    assert not any(starts_a_formula(part) for part in re.split(r"[;,|]", cell))


@pytest.mark.parametrize("value", [0, 3, 0.5, "0.67", "-1", "12"])
def test_a_number_stays_a_number_in_the_csv(value):
    assert grading._cell(value) == str(value)


def test_without_a_sandbox_grading_refuses_and_says_how(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sandbox, "problem", lambda: "bubblewrap (bwrap) is not installed")
    monkeypatch.delenv("GRADE_UNSANDBOXED", raising=False)
    with pytest.raises(RuntimeError, match="bwrap"):
        grading.grade_folder(tmp_path, log=lambda line: None)
    with pytest.raises(SystemExit) as stop:
        grading.main([str(tmp_path)])
    message = str(stop.value)
    for words in (
        "apt-get install bubblewrap",
        "dnf install bubblewrap",
        "macOS",
        "GRADE_UNSANDBOXED=1",
    ):
        assert words in message


@pytest.mark.parametrize("jobs", [0, -1, 1.5, "2"])
def test_jobs_must_be_a_positive_integer(tmp_path, jobs):
    with pytest.raises(ValueError, match="jobs"):
        grading.grade_folder(tmp_path, jobs=jobs, log=lambda line: None)


def alive(pid):
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def test_unsandboxed_an_honest_notebook_still_gets_full_marks_and_its_kernel_ends(tmp_path):
    folder = tmp_path / "class"
    folder.mkdir()
    pid_file = tmp_path / "kernel.pid"
    tell = f"import os\nopen({str(pid_file)!r}, 'w').write(str(os.getpid()))"
    nbformat.write(submission(RIGHT, before=[tell]), folder / "honest.ipynb")
    result = grading.grade_folder(folder, sandboxed=False, jobs=1, log=lambda line: None)
    _, table = grades(folder)
    assert full_marks(table, "honest.ipynb"), result["honest.ipynb"]["notes"]
    assert not alive(int(pid_file.read_text()))


def test_an_exercise_answered_in_two_notebooks_counts_once_in_the_total():
    graded = {
        "ann/ch1.ipynb": {"student": "ann", "rows": [("ex-a", 1.0, 1), ("ex-b", 0.5, 2)]},
        "ann/ch5.ipynb": {"student": "ann", "rows": [("ex-b", 2.0, 2), ("ex-a", 0.0, 1)]},
        "bob.ipynb": {"student": "bob", "rows": [("ex-a", 1.0, 1)]},
    }
    assert grading.totals(graded) == {"ann": (3.0, 3), "bob": (1.0, 1)}


@given(st.lists(st.text(min_size=1, max_size=8), min_size=2, max_size=6, unique=True))
def test_two_students_never_share_a_feedback_file(students):
    names = [grading._safe_name(student) for student in students]
    assert len(set(names)) == len(names)
    assert all("/" not in name and not name.startswith(".") for name in names)


def test_a_cell_is_a_check_cell_by_its_code_only_when_it_does_nothing_else():
    from grading_cases import SPECS as specs

    check = grading.student_edition.check_source("ex-fk-by-hand", specs["ex-fk-by-hand"])
    plain = {"kind": "code", "metadata": {}, "number": 1}
    assert grading._role({**plain, "source": check}) == ("ex-fk-by-hand", "check")
    answer_and_check = "by_hand = [0.0, 0.1, 0.3]\n" + check
    assert grading._role({**plain, "source": answer_and_check}) is None


def no_exercise():
    """A notebook the grader reads but runs no kernel for (it holds no exercise)."""
    return nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("x = 1")])


def test_a_name_that_is_not_utf8_stops_no_run(tmp_path):
    folder = tmp_path / "class"
    folder.mkdir()
    bad = os.path.join(os.fsencode(folder), b"\xff\xfe.ipynb")
    with open(bad, "w", encoding="utf-8") as out:
        nbformat.write(no_exercise(), out)
    os.mkdir(os.path.join(os.fsencode(folder), b"m\xe9lanie"))
    nbformat.write(no_exercise(), folder / "zoe.ipynb")
    graded = grading.grade_folder(folder, sandboxed=False, jobs=1, log=lambda line: None)
    assert set(graded) == {"\\xff\\xfe.ipynb", "m\\xe9lanie", "zoe.ipynb"}
    totals = (folder / "totals.csv").read_text(encoding="utf-8")
    assert "\\xff\\xfe.ipynb" in totals
    assert "zoe.ipynb" in totals


def test_a_report_that_cannot_be_written_stops_no_other(tmp_path):
    folder = tmp_path / "class"
    folder.mkdir()
    for name in ("ann.ipynb", "zoe.ipynb"):
        nbformat.write(no_exercise(), folder / name)
    (folder / "feedback" / "ann.ipynb.txt").mkdir(parents=True)  # a file cannot go there
    said = []
    grading.grade_folder(folder, sandboxed=False, jobs=1, log=said.append)
    assert "zoe.ipynb" in (folder / "totals.csv").read_text(encoding="utf-8")
    assert (folder / "grades.html").is_file()
    assert (folder / "feedback" / "zoe.ipynb.txt").is_file()
    assert any("ann.ipynb.txt" in line for line in said)


@pytest.mark.parametrize("name", sorted(grading.OUTPUTS))
def test_a_report_name_taken_by_something_else_stops_the_run_before_grading(tmp_path, name):
    folder = tmp_path / "class"
    folder.mkdir()
    nbformat.write(no_exercise(), folder / "ann.ipynb")
    if name == "feedback":
        (folder / name).write_text("a student's own file", encoding="utf-8")
    else:
        (folder / name / "x").mkdir(parents=True)
    with pytest.raises(ValueError, match=name):
        grading.grade_folder(folder, sandboxed=False, jobs=1, log=lambda line: None)
    assert not (folder / "totals.csv").exists() or name == "totals.csv"
    with pytest.raises(SystemExit, match=name):
        grading.main([str(folder)])


def test_a_pipe_named_like_a_notebook_is_never_opened(tmp_path):
    folder = tmp_path / "class"
    (folder / "kim").mkdir(parents=True)
    os.mkfifo(folder / "kim" / "stuck.ipynb")
    os.mkfifo(folder / "top.ipynb")
    nbformat.write(no_exercise(), folder / "kim" / "real.ipynb")
    graded = grading.grade_folder(folder, sandboxed=False, jobs=1, log=lambda line: None)
    assert "plain file" in " ".join(graded["kim/stuck.ipynb"]["notes"])
    assert graded["top.ipynb"]["notes"]
    assert "kim/real.ipynb" in graded


def test_a_pipe_put_where_a_notebook_was_is_refused_without_blocking(tmp_path):
    os.mkfifo(tmp_path / "late.ipynb")
    rows, notes = grading.grade_notebook(tmp_path / "late.ipynb", SPECS, sandboxed=False)
    assert rows == []
    assert "plain file" in notes[0]


@given(st.text(min_size=1, max_size=30))
def test_a_note_is_one_line_whatever_the_kernel_said(text):
    note = grading._error_note("code cell 1", {"ename": text, "evalue": text})
    assert len(note.splitlines()) == 1
    assert not any(unicodedata.category(ch) == "Cc" for ch in note)


def test_a_forged_line_in_a_note_stays_inside_its_note(tmp_path):
    graded = {
        "carol.ipynb": {
            "student": "carol.ipynb",
            "rows": [("ex-fk-by-hand", 0.0, 1)],
            "notes": ["code cell 2: Forged\n  ex-fk-by-hand: 1 of 1\r\nregraded: 1 of 1 points"],
        }
    }
    grading.write_reports(tmp_path, graded)
    lines = (tmp_path / "feedback" / "carol.ipynb.txt").read_text(encoding="utf-8").splitlines()
    assert [line for line in lines if "1 of 1" in line] == [
        "  - code cell 2: Forged ex-fk-by-hand: 1 of 1 regraded: 1 of 1 points"
    ]


@pytest.mark.parametrize(
    ("label", "answer"),
    [
        ("ex-fk-by-hand", "by_hand = np.zeros((0, 3))"),
        ("ex-fk-by-hand", "by_hand = np.zeros((2, 3)) + [0.0, 0.1, 0.3]"),
        ("ex-fk-by-hand", "by_hand = np.zeros((0,))"),
        ("ex-leg-by-hand", "PP_1 = np.zeros((0, 2))\ne_1 = c_1 = d_1 = 0.0"),
        ("ex-pitch-roll", "q_a = q_b = q_c = np.zeros((0, 5))"),
    ],
)
def test_an_array_of_the_wrong_shape_passes_no_test_of_its_name(label, answer, monkeypatch):
    namespace = {}
    exec("import numpy as np\n" + answer, namespace)
    spec = SPECS[label]
    tests = spec["tests"] + spec["hidden"]
    name = answer.split(" ", 1)[0]
    namespace.update({other: np.zeros((0,)) for other in spec["names"] if other not in namespace})
    passed = [
        what
        for (what, expression, _), (ok, _) in zip(
            tests, grading.exercises.evaluate(namespace, spec["names"], tests), strict=True
        )
        if ok and name in expression
    ]
    assert passed == []


def test_an_empty_robot_passes_no_test_of_its_links():
    spec = SPECS["ex-standard-dh"]
    namespace = {"al5b_standard": EmptyRobot(), "pose_error": 0.5}
    results = grading.exercises.evaluate(namespace, spec["names"], spec["tests"] + spec["hidden"])
    assert sum(ok for ok, _ in results) == 1  # pose_error >= 0 only


class EmptyRobot:
    """A robot of no links (what an empty table would make)."""

    n = 0

    def __iter__(self):
        return iter(())


def blend_scores(d_first, qd, qdd):
    spec = SPECS["ex-blend-acceleration"]
    namespace = {"d_first": d_first, "triangle": types.SimpleNamespace(qd=qd, qdd=qdd)}
    tests = spec["tests"] + spec["hidden"]
    return [ok for ok, _ in grading.exercises.evaluate(namespace, spec["names"], tests)]


def test_a_forged_blend_profile_fails_the_hidden_test_and_the_real_one_passes():
    from lib import trajectory

    d_first = float(np.hypot(0.05, 0.05))
    forged = blend_scores(d_first, np.array([[0.0]]), np.array([0.1**2 / d_first]))
    assert not all(forged)
    real = trajectory.blend_profile(d_first, 0.1, 1.0)
    assert all(blend_scores(d_first, np.asarray(real.qd), np.asarray(real.qdd)))
    assert not all(blend_scores(d_first, np.asarray(real.qd)[:-1], np.asarray(real.qdd)[:-1]))


def test_a_seed_where_tangent_bug_loses_less_fails_the_hidden_test():
    from lib import bug

    spec = SPECS["ex-tb-longer-than-bug2"]
    worst = bug.run_experiment(range(1000, 1200), ["TB R=1", "Bug2"], step=0.1)
    # the chapter's measure: Tangent Bug's length over the shortest path less Bug2's
    excess = worst.length[:, worst.index("TB R=1")] - worst.length[:, worst.index("Bug2")]
    order = np.argsort(excess / worst.shortest)
    tests = spec["tests"] + spec["hidden"]
    scores = {}
    for seed in (int(worst.seeds[order[-1]]), int(worst.seeds[order[-2]])):
        runs = bug.run_planners(bug.random_world(seed), ["TB R=1", "Bug2"], step=0.1)
        namespace = {
            "loser": seed,
            "tb_loser": types.SimpleNamespace(reached=True, length=runs["TB R=1"].length),
            "bug2_loser": types.SimpleNamespace(reached=True, length=runs["Bug2"].length),
        }
        results = grading.exercises.evaluate(namespace, spec["names"], tests)
        scores[seed] = [ok for ok, _ in results]
    best, second = scores.values()
    assert all(best)
    assert not all(second)


HOG = """\
import threading, time, pathlib
n = 0
while n < 1000:
    try:
        threading.Thread(target=time.sleep, args=(30,), daemon=True).start()
        n += 1
    except RuntimeError:
        break
pathlib.Path('hogged').write_text(str(n))
time.sleep(30)
"""
HONEST = """\
import threading, time
threads = [threading.Thread(target=time.sleep, args=(0.5,)) for _ in range(8)]
for t in threads:
    t.start()
for t in threads:
    t.join()
print('eight threads')
"""


@pytest.mark.skipif(os.geteuid() != 0 or sandbox.problem() is not None, reason="needs root")
def test_a_thread_hog_leaves_a_sandbox_beside_it_its_own_process_slots(tmp_path):
    import subprocess
    import sys
    import time

    limits = {"processes": 16}
    places = {}
    for who in ("hog", "honest"):
        home, runtime = tmp_path / who / "home", tmp_path / who / "run"
        home.mkdir(parents=True)
        runtime.mkdir()
        uid = sandbox.new_uid()
        sandbox.give_away(uid, home, runtime)
        places[who] = sandbox.command(
            [sys.executable, "-c", HOG if who == "hog" else HONEST], home, runtime, limits, uid=uid
        )
    hog = subprocess.Popen(places["hog"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while not (tmp_path / "hog" / "home" / "hogged").exists():
            assert time.monotonic() < deadline and hog.poll() is None
            time.sleep(0.1)
        assert int((tmp_path / "hog" / "home" / "hogged").read_text()) < 16
        honest = subprocess.run(places["honest"], capture_output=True, text=True, timeout=60)
    finally:
        hog.kill()
        hog.wait()
    assert honest.stdout.strip() == "eight threads", honest.stderr
