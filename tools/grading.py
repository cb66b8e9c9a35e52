"""The grader of a folder of the book's notebooks (``make grade``).

    python -m tools.grading SUBMISSIONS [--cell-timeout S] [--timeout S] [--jobs N]

Each exercise's checks live in ``book/exercises/exercises.yml`` (see its header). Every
notebook under SUBMISSIONS runs in a kernel of its own, in a sandbox of its own
(:mod:`tools.sandbox`), and the kernel does one thing only: it runs the submission's code
cells and, where each exercise's answer stands, a cell of the grader's that hands the
answer's values back as plain data (numbers, strings, truth values, lists, dicts, numpy
arrays of numbers or truth values), sent on the kernel's output channel as that cell runs. The
grader reads that data as JSON (never unpickled nor evaluated) and runs the exercise's tests,
visible and hidden, in its own process: nothing the kernel writes or patches is a verdict, and
no test, secret or other file of the book is in the kernel's reach.

An exercise's answer is taken after its answer cell or its check cell, whichever comes later
(both found by their metadata or by their code), or in the full edition after its worked
solution; the student's check cells do not run. A cell that runs past its limit stops the
kernel for good (killed, not interrupted): the exercises after it get 0, with that note. A
malformed cell, a notebook that cannot be read, a symlink (refused), a folder without
notebooks, a file that is not a notebook: each gets its note and the run goes on.

Writes into SUBMISSIONS, after each notebook (each file written anew and renamed into place,
never through a link): ``grades.csv`` (student, submission, exercise, points, max_points),
``totals.csv`` (student, points, max_points), ``grades.html`` (the teacher's page, notes
included) and ``feedback/<student>.txt`` (one per student: points and notes, never a hidden
test's text). A student is a top-level folder or file of SUBMISSIONS.
"""

import argparse
import csv
import html
import io
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import types
import unicodedata
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

import numpy as np

from lib import exercises
from tools import sandbox, student_edition
from tools.student_edition import MARK, load_specs  # noqa: F401 - the grader's specs

#: the mime type of the answers a capture cell hands in
ANSWER_MIME = "application/x-book-answer+json"
#: the grader's own outputs in SUBMISSIONS, never graded
OUTPUTS = {"grades.csv", "totals.csv", "grades.html", "feedback"}
MAX_NOTEBOOK = 50 << 20  # bytes of a notebook file
MAX_ANSWER = 50 << 20  # bytes of one exercise's handed-in answer
MAX_DEPTH = 20  # nesting of lists and dicts in an answer
ARRAY_KINDS = "biuf"  # numpy dtypes an answer may hold: bool, integers, floats
ANSWER_CODE = re.compile(r"^\s*#\s*Your answer to (\S+?):")
CHECK_CODE = re.compile(r"exercises\s*\.\s*check\(\s*['\"]([^'\"]+)['\"]")


# --- reading a submission, whatever it holds ------------------------------------------------


def _source(value):
    """A cell's source as one string, or None when it is neither a string nor strings."""
    if isinstance(value, str):
        return value
    if isinstance(value, list) and all(isinstance(part, str) for part in value):
        return "".join(value)
    return None


def read_cells(data):
    """The cells of notebook JSON ``data`` (bytes): (cells, notes).

    Each cell is a dict(kind, source, metadata, number), ``number`` the code cell's number
    counted from 1 as the student sees them (None for others). A cell without a readable type
    or source gets a note and, for a code cell, is left out of the run. Raises ValueError when
    ``data`` is no notebook at all.
    """
    try:
        nb = json.loads(data)
    except (ValueError, UnicodeDecodeError, RecursionError) as error:
        raise ValueError(f"not readable as a notebook ({type(error).__name__})") from None
    if not isinstance(nb, dict) or not isinstance(nb.get("cells"), list):
        raise ValueError("not a notebook: no list of cells")
    cells, notes, code = [], [], 0
    for k, cell in enumerate(nb["cells"], 1):
        if not isinstance(cell, dict) or cell.get("cell_type") not in ("code", "markdown", "raw"):
            notes.append(f"cell {k} from the top has no cell type: left out")
            continue
        kind = cell["cell_type"]
        number = None
        if kind == "code":
            code += 1
            number = code
        source = _source(cell.get("source"))
        if source is None:
            what = f"code cell {number}" if kind == "code" else f"{kind} cell {k} from the top"
            notes.append(f"{what} has no readable source: left out")
            if kind == "code":
                continue
            source = ""
        metadata = cell.get("metadata") if isinstance(cell.get("metadata"), dict) else {}
        cells.append({"kind": kind, "source": source, "metadata": metadata, "number": number})
    return cells, notes


def _role(cell):
    """(label, "answer" or "check") of an answer or check cell, by metadata or by code."""
    if cell["kind"] != "code":
        return None
    mark = cell["metadata"].get(MARK)
    if isinstance(mark, dict) and mark.get("role") in ("answer", "check"):
        return str(mark.get("label")), mark["role"]
    found = CHECK_CODE.search(cell["source"])
    if found and _only_a_check(cell["source"]):
        return found.group(1), "check"
    found = ANSWER_CODE.match(cell["source"])
    if found:
        return found.group(1), "answer"
    return None


def _only_a_check(source):
    """Whether ``source`` does nothing but import and call the check (a cell that also
    computes is an answer, and runs)."""
    import ast

    try:
        body = ast.parse(source).body
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return False
    for statement in body:
        if isinstance(statement, (ast.Import, ast.ImportFrom)):
            continue
        call = statement.value if isinstance(statement, ast.Expr) else None
        if not (
            isinstance(call, ast.Call)
            and isinstance(call.func, ast.Attribute)
            and call.func.attr == "check"
        ):
            return False
    return True


def _as_notebook(cells):
    import nbformat

    return nbformat.from_dict(
        {"cells": [{"cell_type": c["kind"], "source": c["source"], "metadata": {}} for c in cells]}
    )


def find_exercises(cells, specs):
    """label -> (index of the cell after which its answer is taken, or None), and notes.

    The labels are those of the notebook's exercise cells (and of answer or check cells)
    that ``specs`` knows, in order.
    """
    notes, answer, check, solution = [], {}, {}, {}
    nb = _as_notebook(cells)
    labels = student_edition.exercise_labels(nb)
    for i, cell in enumerate(cells):
        role = _role(cell)
        if role:
            (answer if role[1] == "answer" else check)[role[0]] = i
            if role[0] not in labels:
                labels.append(role[0])
    try:
        spans = student_edition.solution_spans(nb)
        ends = [last for _, last in spans]
        solution = dict(zip(student_edition.solution_labels(nb), ends, strict=True))
    except (ValueError, AttributeError):
        notes.append("the solutions' markers are broken: the answers are taken at the check cells")
    anchors = {}
    for label in dict.fromkeys(labels):
        if label not in specs:
            continue
        a, c = answer.get(label), check.get(label)
        if a is not None and c is not None and c < a:
            notes.append(
                f"{label}: its check cell (code cell {cells[c]['number']}) stands above its "
                f"answer cell (code cell {cells[a]['number']}): the answer is taken after the "
                "answer cell"
            )
        elif a is None and c is None and label not in solution:
            notes.append(f"{label}: neither its answer cell nor its check cell is found")
        elif c is None and label not in solution:
            notes.append(
                f"{label}: its check cell is missing: the answer is taken after its answer cell"
            )
        found = [i for i in (a, c) if i is not None]
        anchors[label] = max(found) if found else solution.get(label)
    return anchors, notes


# --- the kernel's side: the cell that hands an answer in ----------------------------------

_CAPTURE = """\
def _hand_in(label, names, captures):
    import builtins, json
    import numpy as np
    from IPython.display import publish_display_data

    # the builtins themselves, whatever names the notebook has taken over
    isinstance, bool, str, int, float = (
        builtins.isinstance, builtins.bool, builtins.str, builtins.int, builtins.float)
    list, tuple, dict, type, all = (
        builtins.list, builtins.tuple, builtins.dict, builtins.type, builtins.all)
    eval, Exception, ValueError = builtins.eval, builtins.Exception, builtins.ValueError

    def plain(value, depth=0):
        if depth > {depth}:
            raise ValueError("nested too deep")
        if value is Ellipsis:
            return {{"__unanswered__": True}}
        if value is None or isinstance(value, (bool, str)):
            return value
        if isinstance(value, (int, float)):
            return value
        if isinstance(value, np.generic) and value.dtype.kind in "{kinds}":
            return value.item()
        if isinstance(value, np.ndarray) and value.dtype.kind in "{kinds}":
            return {{"__array__": {{"dtype": value.dtype.str, "shape": list(value.shape),
                                  "data": value.ravel().tolist()}}}}
        if isinstance(value, (list, tuple)):
            return [plain(v, depth + 1) for v in value]
        if isinstance(value, dict) and all(isinstance(k, str) for k in value):
            return {{"__dict__": {{k: plain(v, depth + 1) for k, v in value.items()}}}}
        kind = type(value)
        return {{"__unsupported__": f"{{kind.__module__}}.{{kind.__qualname__}}"}}

    scope = dict(globals(), np=np, float=float, bool=bool, str=str, int=int, dict=dict,
                 list=list, tuple=tuple)
    answers = {{}}
    for name in names:
        try:
            if name not in scope or scope[name] is Ellipsis:
                value = Ellipsis
            elif name in captures:
                value = eval(captures[name], scope)
            else:
                value = scope[name]
            answers[name] = plain(value)
        except Exception as error:
            answers[name] = {{"__error__": f"{{type(error).__name__}}: {{error}}"[:300]}}
    text = json.dumps({{"label": label, "answers": answers}})
    publish_display_data({{{mime!r}: text}})

"""


def capture_source(label, spec):
    """The cell the grader puts where exercise ``label``'s answer stands: it hands the
    answer's names in as plain data (``capture`` turning an object into data first)."""
    head = _CAPTURE.format(depth=MAX_DEPTH, kinds=ARRAY_KINDS, mime=ANSWER_MIME)
    return (
        head
        + f"_hand_in({label!r}, {list(spec['names'])!r}, {dict(spec['capture'])!r})\n"
        + "del _hand_in\n"
    )


# --- the grader's side: data in, verdicts out ---------------------------------------------


class Unsupported:
    """An answer of a type that is not plain data (its type's name)."""

    def __init__(self, kind):
        self.kind = kind


class HandInError(ValueError):
    """An answer that could not be handed in or read back."""


def _decode(value, depth=0):
    """Plain data from the JSON of an answer; raises HandInError for anything else."""
    if depth > MAX_DEPTH + 2:
        raise HandInError("nested too deep")
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, list):
        return [_decode(v, depth + 1) for v in value]
    if not isinstance(value, dict) or len(value) != 1:
        raise HandInError("not a handed-in value")
    ((key, inner),) = value.items()
    if key == "__unanswered__":
        return Ellipsis
    if key == "__unsupported__":
        return Unsupported(str(inner)[:200])
    if key == "__error__":
        raise HandInError(f"could not be handed in ({str(inner)[:300]})")
    if key == "__dict__" and isinstance(inner, dict):
        return {str(k): _decode(v, depth + 1) for k, v in inner.items()}
    if key == "__array__" and isinstance(inner, dict):
        return _array(inner)
    raise HandInError("not a handed-in value")


def _array(inner):
    dtype, shape, data = inner.get("dtype"), inner.get("shape"), inner.get("data")
    try:
        dtype = np.dtype(str(dtype))
    except TypeError:
        raise HandInError("an array of an unknown type") from None
    if dtype.kind not in ARRAY_KINDS or dtype.itemsize > 16 or dtype.fields is not None:
        raise HandInError(f"an array of {dtype} (only numbers and truth values)")
    if not (isinstance(shape, list) and all(type(n) is int and n >= 0 for n in shape)):
        raise HandInError("an array without a shape")
    if not (isinstance(data, list) and all(type(x) in (int, float, bool) for x in data)):
        raise HandInError("an array of other things than numbers")
    if int(np.prod(shape, dtype=np.int64)) != len(data) or len(shape) > 32:
        raise HandInError("an array whose shape does not fit its values")
    try:
        return np.array(data, dtype=dtype).reshape(shape)
    except (ValueError, OverflowError, TypeError):
        raise HandInError("an array whose values do not fit its type") from None


def record(data):
    """A dict of handed-in data as an object whose attributes are its keys, recursively."""
    if isinstance(data, dict):
        return types.SimpleNamespace(**{k: record(v) for k, v in data.items()})
    return data


def read_answers(text, label, spec):
    """The namespace of exercise ``label``'s answer from the JSON ``text`` a capture cell
    sent, with each name rebuilt as the tests use it: (namespace, notes). A name that is
    missing, unsupported or cannot be read back is left out of the namespace (its tests
    fail), with a note."""
    notes, namespace = [], {}
    if not isinstance(text, str) or len(text) > MAX_ANSWER:
        return {}, [f"{label}: the handed-in answer is unreadable or too large"]
    try:
        message = json.loads(text)
    except (ValueError, RecursionError):
        return {}, [f"{label}: the handed-in answer is not readable"]
    answers = message.get("answers") if isinstance(message, dict) else None
    if not isinstance(answers, dict):
        return {}, [f"{label}: the handed-in answer is not readable"]
    for name in spec["names"]:
        try:
            value = _decode(answers.get(name, {"__unanswered__": True}))
        except (HandInError, RecursionError) as error:
            notes.append(f"{label}: {name} {error}")
            continue
        if isinstance(value, Unsupported):
            notes.append(
                f"{label}: {name} is a {value.kind}, which the grader cannot take as an "
                "answer (numbers, strings, lists, dicts and numpy arrays of numbers)"
            )
            continue
        if value is Ellipsis:
            continue
        if _holds_unsupported(value):
            notes.append(f"{label}: {name} holds a value of a type the grader cannot take")
            continue
        if name in spec["rebuild"]:
            try:
                scope = exercises._test_namespace({name: value}, [spec["rebuild"][name]])
                scope["record"] = record
                value = eval(spec["rebuild"][name], scope)  # noqa: S307 - the book's own specs
            except Exception as error:
                notes.append(f"{label}: {name} could not be read back ({type(error).__name__})")
                continue
        namespace[name] = value
    return namespace, notes


def _holds_unsupported(value):
    if isinstance(value, Unsupported):
        return True
    if isinstance(value, list):
        return any(_holds_unsupported(v) for v in value)
    if isinstance(value, dict):
        return any(_holds_unsupported(v) for v in value.values())
    return False


def grade_answer(text, label, spec):
    """(points, notes) of exercise ``label`` from the handed-in ``text`` (None: nothing was
    handed in). Every test runs here, on data; the notes never quote a hidden test."""
    tests = spec["tests"] + spec["hidden"]
    namespace, notes = read_answers(text, label, spec) if text is not None else ({}, [])
    results = exercises.evaluate(namespace, spec["names"], tests)
    passed = [ok for ok, _ in results]
    points = round(spec["points"] * sum(passed) / len(tests), 2)
    missing = exercises.unanswered(namespace, spec["names"])
    if missing and not notes:
        notes.append(f"{label}: not answered ({', '.join(missing)})")
    elif not missing:
        n_visible = len(spec["tests"])
        for k, ((what, _, _), (ok, reason)) in enumerate(zip(tests, results, strict=True)):
            why = "" if reason == "false" else f" ({reason})"
            if ok:
                continue
            if k < n_visible:
                notes.append(f"{label}: test {k + 1} failed{why}: {what}")
            else:
                notes.append(f"{label}: hidden test {k - n_visible + 1} failed{why}")
    if points == 0 and not notes:
        notes.append(f"{label}: no test passed")
    return points, notes


# --- running one notebook -----------------------------------------------------------------


def _client_classes():
    from jupyter_client.manager import AsyncKernelManager
    from nbclient import NotebookClient

    # a cell printing into an Output widget could otherwise wait out its time limit (the
    # book's own fix of that stall: book/_ext/zmq_wakeup.py)
    sys.path.insert(0, str(student_edition.BOOK / "_ext"))
    import zmq_wakeup

    zmq_wakeup.install()

    class Kernel(AsyncKernelManager):
        """A kernel started in the sandbox (or, unsandboxed, under the limits only)."""

        place = None  # dict(home, runtime, limits, sandboxed) set before the start

        def format_kernel_cmd(self, extra_arguments=None):
            kernel = [sys.executable, "-m", "ipykernel_launcher", "-f", self.connection_file]
            place = self.place
            if place["sandboxed"]:
                return sandbox.command(
                    kernel,
                    place["home"],
                    place["runtime"],
                    place["limits"],
                    sandboxed=True,
                    uid=place["uid"],
                )
            env = [f"{k}={v}" for k, v in sandbox.environment(str(place["home"])).items()]
            return [
                "/usr/bin/env",
                "-i",
                *env,
                *sandbox.command(
                    kernel, place["home"], place["runtime"], place["limits"], sandboxed=False
                ),
            ]

        def client(self, **kwargs):
            import zmq

            kc = super().client(**kwargs)
            # a kernel's message larger than an answer may be is dropped, not read in
            kc.context.setsockopt(zmq.MAXMSGSIZE, MAX_ANSWER + (1 << 20))
            return kc

        def write_connection_file(self, **kwargs):
            super().write_connection_file(**kwargs)
            if self.place["sandboxed"]:
                sandbox.give_away(self.place["uid"], self.connection_file)

    class Client(NotebookClient):
        """Keeps no output but errors and the answers handed in (the capture cells')."""

        answers = None

        def output(self, outs, msg, display_id, cell_index):
            kind = msg["header"]["msg_type"]
            if kind == "error":
                return super().output(outs, msg, display_id, cell_index)
            if kind == "display_data":
                data = msg.get("content", {}).get("data", {})
                if ANSWER_MIME in data:
                    self.answers.setdefault(cell_index, data[ANSWER_MIME])
            return None

    return Kernel, Client


def _error_note(where, output):
    name = _plain(output.get("ename", "error"))[:80]
    value = str(output.get("evalue", "")).strip().splitlines()
    return f"{where}: {name}" + (f": {_plain(value[0])[:200]}" if value and value[0] else "")


def run_cells(cells, home, runtime, cell_timeout, timeout, sandboxed, limits=None, uid=None):
    """Run ``cells`` [(source, where)] in a fresh kernel: ({cell index: answer text}, notes,
    index of the first cell not run or None).

    A cell past its limit, or past the notebook's, stops the kernel for good (it is killed
    as the client shuts down, with everything it started).
    """
    import nbformat
    from nbclient.exceptions import CellTimeoutError, DeadKernelError

    Kernel, Client = _client_classes()
    nb = nbformat.v4.new_notebook(
        cells=[nbformat.v4.new_code_cell(source) for source, _ in cells],
        metadata={
            "kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}
        },
    )
    km = Kernel(kernel_name="python3", transport="ipc", ip=str(Path(runtime) / "kernel"))
    km.connection_file = str(Path(runtime) / "kernel.json")
    km.place = {
        "home": home,
        "runtime": runtime,
        "limits": limits,
        "sandboxed": sandboxed,
        "uid": uid,
    }
    client = Client(
        nb,
        km=km,
        timeout=int(cell_timeout),
        kernel_name="python3",
        allow_errors=True,
        interrupt_on_timeout=False,
        raise_on_iopub_timeout=False,
        iopub_timeout=2,
        startup_timeout=120,
        shutdown_kernel="immediate",
        resources={"metadata": {"path": str(home)}},
    )
    client.answers = {}
    notes, stopped, index, where = [], None, 0, "the kernel's start"
    deadline = time.monotonic() + timeout
    log = open(Path(runtime).parent / "kernel.log", "wb")  # outside the sandbox
    try:
        # the client shuts the kernel down, killing it, whatever happened (it did not start
        # the kernel manager, so it would otherwise leave the kernel running)
        with client.setup_kernel(cleanup_kc=True, stdout=subprocess.DEVNULL, stderr=log):
            for index, cell in enumerate(nb.cells):
                left = deadline - time.monotonic()
                where = cells[index][1]
                if left <= 1:
                    notes.append(
                        f"the notebook's time limit ({timeout:g} s) was reached before {where}: "
                        "the kernel was stopped there"
                    )
                    stopped = index
                    break
                client.timeout = int(max(1, min(cell_timeout, left)))
                try:
                    client.execute_cell(cell, index)
                except CellTimeoutError:
                    notes.append(
                        f"{where} ran past its time limit ({client.timeout} s): the kernel was "
                        "stopped there, and what came after it was not run"
                    )
                    stopped = index
                    break
                notes += [
                    _error_note(where, out)
                    for out in cell.outputs
                    if out.get("output_type") == "error"
                ]
    except DeadKernelError:
        notes.append(f"the kernel died in {where}{_last_words(log)}")
        stopped = index
    except Exception as error:  # the grader goes on to the next notebook, whatever happened
        notes.append(
            f"the run stopped: {type(error).__name__}: {str(error)[:200]}{_last_words(log)}"
        )
        stopped = index
    finally:
        log.close()
    return client.answers, notes, stopped


def _last_words(log):
    """The last line the kernel wrote on stderr, as the end of a note."""
    log.flush()
    try:
        with open(log.name, "rb") as said:
            said.seek(max(0, said.seek(0, os.SEEK_END) - 4096))
            lines = said.read().decode("utf-8", "replace").split("\n")
    except OSError:
        return ""
    lines = [line.strip() for line in lines if line.strip()]
    return f" (the kernel said: {lines[-1][:200]})" if lines else ""


def _read_submission(path):
    """The bytes of ``path``, refusing a link (at the last step) or a file too large."""
    import stat

    # never blocking on a pipe put where the notebook was, never reading a device
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOFOLLOW", 0))
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise ValueError("not a plain file (a pipe, a socket, a device)")
    os.set_blocking(fd, True)
    with os.fdopen(fd, "rb") as file:
        data = file.read(MAX_NOTEBOOK + 1)
    if len(data) > MAX_NOTEBOOK:
        raise ValueError(f"larger than {MAX_NOTEBOOK >> 20} MB")
    return data


def grade_notebook(path, specs, cell_timeout=300.0, timeout=1200.0, sandboxed=True, limits=None):
    """Grade one notebook: (rows, notes), rows (exercise, points, max_points).

    Never raises for a bad notebook: what cannot be graded gets 0 and a note.
    """
    try:
        data = _read_submission(path)
        cells, notes = read_cells(data)
    except (OSError, ValueError) as error:
        return [], [str(error) if isinstance(error, ValueError) else f"not readable: {error}"]
    anchors, found_notes = find_exercises(cells, specs)
    notes += found_notes
    if not anchors:
        return [], notes + ["no exercise of the book found"]
    run, capture_at = [], {}
    for i, cell in enumerate(cells):
        role = _role(cell)
        if cell["kind"] == "code" and not (role and role[1] == "check"):
            run.append((cell["source"], f"code cell {cell['number']}"))
        for label, anchor in anchors.items():
            if anchor == i:
                capture_at[len(run)] = label
                run.append((capture_source(label, specs[label]), f"the hand-in of {label}"))
    scratch = Path(tempfile.mkdtemp(prefix="grade-"))
    try:
        home, runtime = scratch / "home", scratch / "run"
        home.mkdir()
        runtime.mkdir()
        (home / "submission.ipynb").write_bytes(data)  # the kernel's own copy
        sandbox.prepare_home(home)
        uid = sandbox.new_uid()
        if sandboxed:
            sandbox.give_away(uid, home, runtime)
        answers, run_notes, stopped = run_cells(
            run, home, runtime, cell_timeout, timeout, sandboxed, limits, uid
        )
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    notes += run_notes
    rows = []
    for index in sorted(capture_at):
        label = capture_at[index]
        spec = specs[label]
        text = answers.get(index)
        if text is None:
            if stopped is not None and index >= stopped:
                notes.append(f"{label}: 0, the kernel was stopped before its answer was taken")
            else:
                notes.append(f"{label}: 0, its answer was not handed in")
            points = 0.0
        else:
            points, answer_notes = grade_answer(text, label, spec)
            notes += answer_notes
        rows.append((label, points, spec["points"]))
    for label, anchor in anchors.items():
        if anchor is None:
            rows.append((label, 0.0, specs[label]["points"]))
    order = list(anchors)
    rows.sort(key=lambda row: order.index(row[0]))
    return rows, notes


# --- the folder, the reports ---------------------------------------------------------------


def submissions(folder):
    """[(name, student, path or None, note or None)] of everything under ``folder``: each
    notebook to grade, each link refused, each other file and each folder without notebooks
    noted; the grader's own outputs and checkpoints aside."""
    folder = Path(folder)
    found = [
        (_shown(name), _shown(student), path, note) for name, student, path, note in _walk(folder)
    ]
    return found


def _shown(name):
    """``name`` (a file name as the system gave it) as text every report can write: bytes
    that are not UTF-8 as backslash escapes, control characters as spaces."""
    return _plain(os.fsencode(name).decode("utf-8", "backslashreplace"))


def _plain(text):
    """``text`` on one line: newlines and other control characters made spaces, so that
    nothing a notebook or its kernel says can forge a line of a report."""
    return re.sub(r"\s*[\x00-\x1f\x7f-\x9f\u2028\u2029]+\s*", " ", str(text))


def _walk(folder):
    found = []
    for top in sorted(os.listdir(folder)):
        if top in OUTPUTS or top.startswith("."):
            continue
        start = folder / top
        if start.is_symlink():
            found.append((top, top, None, "a link: refused (hand in the file itself)"))
            continue
        if start.is_file():
            found.append(_entry(top, top, start))
            continue
        if not start.is_dir():
            found.append((top, top, None, "not a file nor a folder: left out"))
            continue
        inside = []
        for here, dirs, files in os.walk(start, followlinks=False):
            dirs[:] = sorted(d for d in dirs if d != ".ipynb_checkpoints")
            for d in list(dirs):
                if (Path(here) / d).is_symlink():
                    name = (Path(here) / d).relative_to(folder).as_posix()
                    inside.append((name, top, None, "a link to a folder: refused"))
                    dirs.remove(d)
            for f in sorted(files):
                path = Path(here) / f
                inside.append(_entry(path.relative_to(folder).as_posix(), top, path))
        if not any(path for _, _, path, _ in inside):
            inside.append((top, top, None, "a folder without a notebook"))
        found += inside
    return found


def _entry(name, student, path):
    if path.is_symlink():
        return (name, student, None, "a link: refused (hand in the file itself)")
    if path.suffix != ".ipynb":
        return (name, student, None, "not a notebook (.ipynb): left out")
    if not path.is_file():  # a pipe, a socket, a device: never opened
        return (name, student, None, "not a plain file (a pipe, a socket, a device): left out")
    return (name, student, path, None)


_FORMULA = ("=", "+", "-", "@", "\t", "\r", "\n")
_NUMBER = re.compile(r"[+-]?\d+(\.\d*)?([eE][+-]?\d+)?")


def _cell(value):
    """A CSV cell a spreadsheet reads as text, never as a formula: a text that starts with a
    formula character, its full-width form or a control character gets a quote in front, and
    so does each part of it after a ';', ',' or '|' (a spreadsheet may split there); numbers
    stay numbers."""
    text = str(value)
    if isinstance(value, (int, float)) or _NUMBER.fullmatch(text):
        return text
    parts = re.split(r"([;,|])", text)  # the parts, with the separators between them
    for k in range(0, len(parts), 2):
        start = unicodedata.normalize("NFKC", parts[k].lstrip()[:1])
        if start.startswith(_FORMULA) or (start and not start.isprintable()):
            parts[k] = "'" + parts[k]
    return "".join(parts)


def _write_new(path, text):
    """Write ``text`` to ``path`` as a new file renamed into place (a link there is
    replaced, never followed)."""
    path = Path(path)
    fd, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", errors="backslashreplace", newline="") as out:
            out.write(text)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def _csv(rows):
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    for row in rows:
        writer.writerow([_cell(value) for value in row])
    return buffer.getvalue()


def totals(graded):
    """{student: (points, max_points)}: each exercise counted once per student, at the best
    of the student's notebooks (an exercise answered again in another notebook, or twice,
    adds nothing)."""
    best = {}
    for entry in graded.values():
        mine = best.setdefault(entry["student"], {})
        for label, points, most in entry["rows"]:
            mine[label] = (max(points, mine.get(label, (0.0, most))[0]), most)
    return {
        student: (round(sum(p for p, _ in rows.values()), 2), sum(m for _, m in rows.values()))
        for student, rows in best.items()
    }


def _safe_name(student):
    """A file name for ``student``'s feedback: the name itself where it is plain, else a
    plain form with a short digest of the name (two students never share a file)."""
    import hashlib

    name = re.sub(r"[^\w.-]+", "_", student).strip("._")[:100] or "student"
    if name != student:
        name += "-" + hashlib.sha256(student.encode("utf-8", "replace")).hexdigest()[:8]
    return name


def write_reports(folder, graded):
    """Write the reports of {submission: dict(student, rows, notes)} into ``folder``."""
    folder = Path(folder)
    rows = [["student", "submission", "exercise", "points", "max_points"]]
    for name, entry in graded.items():
        rows += [
            [entry["student"], name, label, f"{points:g}", most]
            for label, points, most in entry["rows"]
        ]
    failed = []

    def put(path, text):  # each report on its own: one that fails stops no other
        try:
            _write_new(path, text)
        except OSError as error:
            failed.append(f"{Path(path).name}: {error.strerror or error}")

    put(folder / "grades.csv", _csv(rows))
    total = totals(graded)
    put(
        folder / "totals.csv",
        _csv(
            [["student", "points", "max_points"]]
            + [[s, f"{p:g}", m] for s, (p, m) in sorted(total.items())]
        ),
    )
    feedback = folder / "feedback"
    if feedback.is_symlink() or (feedback.exists() and not feedback.is_dir()):
        feedback.unlink()
    feedback.mkdir(exist_ok=True)
    for student, (points, most) in total.items():
        lines = [f"{student}: {points:g} of {most} points", ""]
        for name, entry in graded.items():
            if entry["student"] != student:
                continue
            lines.append(f"{name}:")
            lines += [f"  {label}: {p:g} of {m}" for label, p, m in entry["rows"]]
            lines += [f"  - {_plain(note)}" for note in entry["notes"]]
            lines.append("")
        put(feedback / f"{_safe_name(student)}.txt", "\n".join(lines))
    put(folder / "grades.html", _page(graded, total))
    if failed:
        raise OSError("; ".join(failed))


def _report(folder, graded, log):
    """:func:`write_reports`, a failure of which is said and ends nothing: the run goes on,
    and the next write holds every student's rows again."""
    try:
        write_reports(folder, graded)
    except Exception as error:
        log(f"the reports could not be written: {type(error).__name__}: {_plain(error)}")


def _page(graded, total):
    parts = [
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>",
        "<title>Grades</title><style>body{font-family:sans-serif;margin:2em}"
        "table{border-collapse:collapse;margin-bottom:1.5em}td,th{border:1px solid #bbb;"
        "padding:.25em .6em;text-align:left}td.n{text-align:right}.full{background:#e3f4e3}"
        ".zero{background:#f8e0e0}</style></head><body><h1>Grades</h1>",
        "<table><tr><th>student</th><th>points</th><th>of</th></tr>",
    ]
    for student, (points, most) in sorted(total.items()):
        parts.append(
            f"<tr><td>{html.escape(student)}</td><td class='n'>{points:g}</td>"
            f"<td class='n'>{most}</td></tr>"
        )
    parts.append("</table>")
    for k, (name, entry) in enumerate(graded.items()):
        rows = entry["rows"]
        parts.append(
            f"<h2 id='s{k}'>{html.escape(name)}: {sum(p for _, p, _ in rows):g} of "
            f"{sum(m for _, _, m in rows)} points</h2>"
        )
        if rows:
            parts.append("<table><tr><th>exercise</th><th>points</th><th>of</th></tr>")
            for label, points, most in rows:
                kind = "full" if points == most else "zero" if points == 0 else ""
                parts.append(
                    f"<tr class='{kind}'><td>{html.escape(label)}</td>"
                    f"<td class='n'>{points:g}</td><td class='n'>{most}</td></tr>"
                )
            parts.append("</table>")
        if entry["notes"]:
            parts.append(
                "<ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in entry["notes"]) + "</ul>"
            )
    parts.append("</body></html>\n")
    return "\n".join(parts)


def _timed_grade(path, specs, cell_timeout, timeout, sandboxed, limits):
    start = time.monotonic()
    try:
        result = grade_notebook(path, specs, cell_timeout, timeout, sandboxed, limits)
    except Exception as error:  # the grader's own fault: this notebook only
        result = ([], [f"the grader failed on this notebook: {type(error).__name__}: {error}"])
    return result, time.monotonic() - start


def _child(pipe, path, arguments):
    pipe.send(_timed_grade(path, *arguments))
    pipe.close()


#: seconds a notebook's grader may take beyond the notebook's own limit (the kernel's start,
#: the tests)
GRACE = 300.0


def grade_isolated(path, arguments):
    """:func:`grade_notebook` in a fresh process of the grader's own, for this one notebook
    (forked from a single-threaded server): a crash of it (a flood of data that exhausts its
    memory, a test that never ends) costs this notebook only. Returns ((rows, notes),
    seconds)."""
    import multiprocessing

    start = time.monotonic()
    # forked from a server that has imported the grader once (a spawn imports it afresh)
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(["numpy", "nbformat", "nbclient", "lib.exercises", "yaml"])
    receive, send = context.Pipe(duplex=False)
    process = context.Process(target=_child, args=(send, str(path), arguments), daemon=True)
    process.start()
    send.close()
    limit = arguments[2] + GRACE
    why = None
    try:
        if receive.poll(limit):
            return receive.recv()  # from the grader's own process, not from the kernel
        why = f"its grading took longer than {limit:g} s and was stopped"
    except (EOFError, OSError):
        pass
    finally:
        process.kill()
        process.join()
        receive.close()
    why = why or f"its grading process died (exit code {process.exitcode})"
    return ([], [f"not graded: {why}"]), time.monotonic() - start


def default_jobs():
    """GRADE_JOBS, else the machine's cores."""
    return os.cpu_count() or 1


def grade_folder(
    folder,
    cell_timeout=300.0,
    timeout=1200.0,
    specs=None,
    log=print,
    jobs=None,
    sandboxed=True,
    limits=None,
):
    """Grade everything under ``folder`` and write the reports (after each notebook).

    ``jobs`` notebooks are graded at a time (default: the machine's cores), each in a
    process, a kernel and a sandbox of its own. Returns {submission: dict(student, rows,
    notes)}. Raises ValueError when ``folder`` is not a directory or ``jobs`` is not a
    positive integer, RuntimeError when ``sandboxed`` and no sandbox can run here.
    """
    folder = Path(folder)
    if folder.is_symlink() or not folder.is_dir():
        raise ValueError(f"SUBMISSIONS must be a directory: {folder} is not one")
    jobs = default_jobs() if jobs is None else jobs
    if type(jobs) is not int or jobs < 1:
        raise ValueError(f"jobs must be a positive integer, not {jobs!r}")
    if sandboxed:
        why = sandbox.problem()
        if why:
            raise RuntimeError(why)
    clash = _clashing_outputs(folder)
    if clash:
        raise ValueError(
            f"SUBMISSIONS holds {clash}, where the grader writes its reports: move it away "
            "or rename it, then grade again"
        )
    specs = load_specs() if specs is None else specs
    graded = {}
    for name, student, _, note in submissions(folder):
        graded[name] = {"student": student, "rows": [], "notes": [note] if note else []}
    todo = [(name, path) for name, _, path, _ in submissions(folder) if path is not None]
    _report(folder, graded, log)

    def done(name, result, seconds):
        graded[name]["rows"], graded[name]["notes"] = result
        rows = result[0]
        _report(folder, graded, log)
        log(
            f"{name}: {sum(p for _, p, _ in rows):g} of {sum(m for _, _, m in rows)} points"
            f" ({seconds:.0f} s)"
        )

    arguments = (specs, cell_timeout, timeout, sandboxed, limits)
    with ThreadPoolExecutor(jobs) as pool:
        runs = {pool.submit(grade_isolated, path, arguments): name for name, path in todo}
        for run in as_completed(runs):
            done(runs[run], *run.result())
    return graded


def _clashing_outputs(folder):
    """The first of the reports' names in ``folder`` that a report cannot be written to
    (a folder grades.csv, a file feedback, a pipe...), as words, or None."""
    import stat

    for name in sorted(OUTPUTS):
        try:
            mode = os.lstat(Path(folder) / name).st_mode
        except FileNotFoundError:
            continue
        fits = stat.S_ISDIR(mode) if name == "feedback" else stat.S_ISREG(mode)
        if not (fits or stat.S_ISLNK(mode)):
            return f"a {name} that is not a {'folder' if name == 'feedback' else 'plain file'}"
    return None


def main(argv=None):
    parser = argparse.ArgumentParser(description="Grade a folder of the book's notebooks.")
    parser.add_argument("submissions", help="the folder holding the notebooks")
    parser.add_argument(
        "--cell-timeout", type=float, default=300.0, help="seconds a cell may run (default 300)"
    )
    parser.add_argument(
        "--timeout",
        type=float,
        default=1200.0,
        help="seconds a notebook may run in all (default 1200)",
    )
    parser.add_argument(
        "--jobs",
        type=int,
        default=None,
        help="notebooks graded at a time (default: GRADE_JOBS, else the cores)",
    )
    args = parser.parse_args(argv)
    if args.cell_timeout <= 0 or args.timeout <= 0:
        sys.exit("--cell-timeout and --timeout must be positive")
    jobs = args.jobs
    if jobs is None and os.environ.get("GRADE_JOBS"):
        try:
            jobs = int(os.environ["GRADE_JOBS"])
        except ValueError:
            sys.exit(f"GRADE_JOBS must be a positive integer, not {os.environ['GRADE_JOBS']!r}")
    sandboxed = os.environ.get("GRADE_UNSANDBOXED", "") not in ("1", "yes", "true")
    if not sandboxed:
        print(
            "GRADE_UNSANDBOXED=1: the notebooks run without a sandbox. Each kernel can read "
            "the hidden tests, the full edition and the other submissions, write anywhere "
            "you can, use the network and leave processes behind. Grade only notebooks you "
            "trust this way.",
            file=sys.stderr,
        )
    try:
        graded = grade_folder(
            args.submissions, args.cell_timeout, args.timeout, jobs=jobs, sandboxed=sandboxed
        )
    except ValueError as error:
        sys.exit(str(error))
    except RuntimeError as error:
        sys.exit(
            f"make grade: no sandbox: {error}. Install bubblewrap (Debian/Ubuntu: "
            "sudo apt-get install bubblewrap; Fedora: sudo dnf install bubblewrap; macOS has "
            "none: grade in a Linux machine or container), or run anyway with "
            "GRADE_UNSANDBOXED=1, which lets every notebook read the hidden tests and the "
            "other submissions and write anywhere you can."
        )
    print(f"{len(graded)} submissions graded: {args.submissions}/grades.csv, grades.html")


if __name__ == "__main__":
    main()
