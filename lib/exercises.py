"""Checks of the book's exercises: tests run against the answers a notebook holds.

An exercise's answer is a set of named variables in the notebook; each test is a Python
expression over those names (and over numpy and lib, imported afresh for the test) that must
evaluate to True. The student edition calls :func:`check` under each answer cell; the book's
grader calls :func:`evaluate` with the same tests and hidden ones besides, in its own process,
on the answers the student's kernel handed in as data.

A name still holding the placeholder ``...`` (or not defined at all) is unanswered: its
tests are not run and count as failed.
"""

import importlib
import re
from collections.abc import Mapping

# What every test may use by name, imported afresh so that an answer cannot shadow it
MODULES = {
    "np": "numpy",
    "shapely": "shapely",
    "dh": "lib.dh",
    "lynxmotion": "lib.lynxmotion",
    "trajectory": "lib.trajectory",
    "obstacles": "lib.obstacles",
    "arm_paths": "lib.arm_paths",
    "parallel": "lib.parallel",
    "bug": "lib.bug",
    "rtb": "roboticstoolbox",
}


def _test_namespace(namespace, expressions):
    """``namespace`` with the modules of MODULES that ``expressions`` name (only those: the
    toolbox alone takes seconds to import)."""
    scope = dict(namespace)
    used = set(re.findall(r"[A-Za-z_]\w*", " ".join(expressions)))
    scope.update(
        {name: importlib.import_module(module) for name, module in MODULES.items() if name in used}
    )
    return scope


def _is_true(value):
    """Whether ``value`` is Python's True or numpy's: nothing else counts as a pass (an object
    of a class merely named bool, a truthy array, a number)."""
    import numpy as np

    return value is True or (type(value) is np.bool_ and value.item() is True)


def _answers(answers):
    """``answers`` as a list of variable names, or a named error."""
    if isinstance(answers, str) or not isinstance(answers, (list, tuple)):
        raise TypeError("answers must be a list of variable names (strings)")
    if not all(isinstance(a, str) for a in answers):
        raise TypeError("answers must be a list of variable names (strings)")
    if not answers:
        raise ValueError("answers must name at least one variable")
    return list(answers)


def _namespace(namespace):
    if not isinstance(namespace, Mapping):
        raise TypeError("namespace must be a mapping of names, such as globals()")
    return namespace


def _validated(namespace, answers, tests):
    namespace, answers = _namespace(namespace), _answers(answers)
    if isinstance(tests, (str, bytes)) or not isinstance(tests, (list, tuple)):
        raise TypeError("tests must be a list of (what, expression, hint) triples")
    tests = list(tests)
    if not tests:
        raise ValueError("tests must hold at least one test")
    for test in tests:
        if (
            not isinstance(test, (list, tuple))
            or len(test) != 3
            or not all(isinstance(part, str) for part in test)
        ):
            raise TypeError("tests must hold (what, expression, hint) triples of strings")
    return answers, tests


def unanswered(namespace, answers):
    """The names of ``answers`` that ``namespace`` lacks or that still hold ``...``."""
    namespace, answers = _namespace(namespace), _answers(answers)
    return [name for name in answers if namespace.get(name, Ellipsis) is Ellipsis]


def evaluate(namespace, answers, tests):
    """Run ``tests`` against ``namespace``; returns one (passed, reason) pair per test.

    ``answers`` names the answer's variables; ``tests`` holds (what, expression, hint)
    triples. A test passes when its expression evaluates to True (a Python or numpy bool);
    anything else, an exception included, fails it, and the reason says which. When an answer
    is missing every test fails with the reason "not answered". Raises TypeError for a
    ``namespace`` that is not a mapping, TypeError or ValueError for malformed ``answers`` or
    ``tests``.
    """
    answers, tests = _validated(namespace, answers, tests)
    missing = unanswered(namespace, answers)
    if missing:
        return [(False, "not answered: " + ", ".join(missing))] * len(tests)
    scope = _test_namespace(namespace, [expression for _, expression, _ in tests])
    results = []
    for _, expression, _ in tests:
        try:
            value = eval(expression, dict(scope))  # noqa: S307 - the book's own tests
        except Exception as error:  # a wrong answer may break a test in any way
            results.append((False, f"the test raised {type(error).__name__}"))
            continue
        passed = _is_true(value)
        results.append((passed, "" if passed else "false"))
    return results


def check(label, namespace, answers, tests):
    """Print, for each test of exercise ``label``, passed or failed with its hint.

    ``namespace`` is the notebook's ``globals()``; ``answers`` and ``tests`` as in
    :func:`evaluate`. Returns None (the verdict is the printed text).
    """
    if not isinstance(label, str):
        raise TypeError("label must be the exercise's label, a string")
    answers, tests = _validated(namespace, answers, tests)
    results = evaluate(namespace, answers, tests)
    missing = unanswered(namespace, answers)
    if missing:
        print(
            f"Exercise {label}: not answered yet. Replace the ... of "
            f"{', '.join(missing)} in the answer cell above, run it, then run this cell."
        )
        return None
    for number, ((what, _, hint), (passed, reason)) in enumerate(
        zip(tests, results, strict=True), 1
    ):
        if passed:
            print(f"test {number} passed: {what}")
        else:
            why = "" if reason == "false" else f" ({reason})"
            print(f"test {number} failed{why}: {what}\n    hint: {hint}")
    print(f"{sum(p for p, _ in results)} of {len(results)} tests passed")
    return None
