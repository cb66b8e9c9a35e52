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
