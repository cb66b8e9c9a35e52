"""The browser check's runner (tests/browser.py): how many workers it starts, and the random
panel states each page gets whichever worker checks it."""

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
