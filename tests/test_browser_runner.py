"""The browser check's runner (tests/browser.py): how many workers it starts, the random
panel states each page gets whichever worker checks it, the Chromium versions it runs with,
how it fills its pages (tests/browser/*.html), and that every function it calls in a page is
one its scripts (tests/browser/*.js) define."""

from pathlib import Path

import browser
import pytest


@pytest.mark.parametrize("given", ["0", "-1", "two", "1.5", " "])
def test_a_bad_worker_count_is_refused_naming_it(given, monkeypatch):
    monkeypatch.setenv("BROWSER_JOBS", given)
    with pytest.raises(ValueError, match="BROWSER_JOBS"):
        browser.jobs()


@pytest.mark.parametrize("given", ["1", "3", "12"])
def test_a_worker_count_given_is_taken(given, monkeypatch):
    monkeypatch.setenv("BROWSER_JOBS", given)
    assert browser.jobs() == int(given)


@pytest.mark.parametrize("cores", [None, 1, 2, 3, 8])
def test_the_default_is_one_more_than_the_cores_and_at_most_four(cores, monkeypatch):
    monkeypatch.delenv("BROWSER_JOBS", raising=False)
    monkeypatch.setattr(browser.os, "cpu_count", lambda: cores)
    assert browser.jobs() == min((cores or 1) + 1, 4)


def test_each_page_draws_its_own_states_the_same_on_every_run():
    names = ["index", "chapters_01_forward_kinematics", "chapters_05_tangent_bug"]
    first = {n: browser.panel_rng(n).integers(0, 2**62, 8).tolist() for n in names}
    again = {n: browser.panel_rng(n).integers(0, 2**62, 8).tolist() for n in reversed(names)}
    assert first == again
    assert len({tuple(v) for v in first.values()}) == len(names)


@pytest.mark.parametrize("major", range(browser.SUPPORTED[0], browser.SUPPORTED[1] + 1))
def test_the_supported_chromium_versions_are_debian_bookworms_150_to_156(major):
    assert browser.SUPPORTED == (150, 156)
    assert browser.supported(f"{major}.0.7871.100") == major


@pytest.mark.parametrize("version", ["149.0.7827.2", "157.0.1.1", "1.0", "12.0", "1560.0"])
def test_a_chromium_outside_the_range_is_refused_naming_the_range(version):
    with pytest.raises(ValueError, match="supports Chromium 150 to 156"):
        browser.supported(version)


@pytest.mark.parametrize("version", ["", "Chromium 150", "v150.0", "150a.0"])
def test_a_version_that_is_none_is_refused_naming_it(version):
    with pytest.raises(ValueError, match="is not a Chromium version"):
        browser.supported(version)


def test_a_version_that_is_no_string_is_a_type_error():
    with pytest.raises(TypeError, match="version"):
        browser.supported(150)


def test_a_page_is_filled_in_one_pass_and_a_part_is_never_read_for_names():
    import browser_input

    page = browser_input.fill(
        "<title>{name}</title>{body}{unknown}", name="a {body}", body="<p>${name}</p>"
    )
    assert page == "<title>a {body}</title><p>${name}</p>{unknown}"


def test_every_function_the_check_calls_in_the_page_is_defined_in_its_scripts():
    import re

    import browser_input

    tests = Path(browser.__file__).parent
    source = "".join(p.read_text() for p in tests.glob("browser*.py"))
    called = set(re.findall(r'(?:call|wait_for)\([^,()]+(?:\([^()]*\))?, "(\w+)"', source))
    called |= set(re.findall(r"bookCheck\.(\w+)\(", source))
    scripts = "".join(p.read_text() for p in browser_input.SCRIPTS.glob("*.js"))
    defined = set(re.findall(r"^  check\.(\w+) =", scripts, re.M))
    assert len(called) > 40
    assert called <= defined, sorted(called - defined)
