"""The execution cache's key (tools/execution_cache.py): it changes with lib or the lock.

A cached output must never survive a change of the code that made it: the key covers every
file under lib (its path and its bytes) and the lock, and the cache is emptied when it changes.
"""

import nbformat
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tools import execution_cache

FILES = st.dictionaries(
    st.sampled_from(["a.py", "b.py", "bug/c.py", "panels/v.js", "bug/d.py"]),
    st.binary(max_size=40),
    min_size=1,
)


def write_tree(root, files, lock=b"numpy==2.4.6\n"):
    lib = root / "lib"
    for name, data in files.items():
        (lib / name).parent.mkdir(parents=True, exist_ok=True)
        (lib / name).write_bytes(data)
    (root / "requirements.lock").write_bytes(lock)
    return lib, root / "requirements.lock"


CHANGES = st.sampled_from(["edit", "add", "remove", "rename", "lock"])


@settings(max_examples=40)
@given(FILES, CHANGES, st.binary(min_size=1, max_size=8), st.data())
def test_any_change_of_lib_or_the_lock_changes_the_key(
    tmp_path_factory, files, change, extra, data
):
    root = tmp_path_factory.mktemp("tree")
    lib, lock = write_tree(root, files)
    before = execution_cache.key(lib, lock)
    assert execution_cache.key(lib, lock) == before  # the same tree, the same key
    name = data.draw(st.sampled_from(sorted(files)))
    if change == "edit":
        (lib / name).write_bytes(files[name] + extra)
    elif change == "add":
        (lib / "new_module.py").write_bytes(extra)
    elif change == "remove":
        (lib / name).unlink()
    elif change == "rename":
        (lib / name).rename(lib / (name + ".moved"))
    else:
        lock.write_bytes(lock.read_bytes() + extra)
    assert execution_cache.key(lib, lock) != before


def test_compiled_files_do_not_change_the_key(tmp_path):
    lib, lock = write_tree(tmp_path, {"a.py": b"x = 1\n"})
    before = execution_cache.key(lib, lock)
    (lib / "__pycache__").mkdir()
    (lib / "__pycache__" / "a.cpython-311.pyc").write_bytes(b"\0compiled")
    assert execution_cache.key(lib, lock) == before


def test_a_missing_lib_or_lock_is_named(tmp_path):
    lib, lock = write_tree(tmp_path, {"a.py": b""})
    with pytest.raises(ValueError, match="^lib: "):
        execution_cache.key(tmp_path / "nowhere", lock)
    with pytest.raises(ValueError, match="^lock: "):
        execution_cache.key(lib, tmp_path / "nowhere.lock")


def _cache_one(cache, path):
    """Put a notebook with one output into the cache, as a build would."""
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    store = get_cache(str(cache))
    record = store.add_nb_to_project(str(path))
    done = nbformat.read(str(path), as_version=4)
    done.cells[0].outputs = [nbformat.v4.new_output("stream", name="stdout", text="2\n")]
    store.cache_notebook_bundle(
        CacheBundleIn(done, record.uri), check_validity=False, overwrite=True
    )


def test_the_cache_is_kept_under_the_same_key_and_emptied_under_another(tmp_path):
    cache = tmp_path / "cache"
    notebook = tmp_path / "nb.ipynb"
    nbformat.write(
        nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("print(1 + 1)")]), str(notebook)
    )
    assert execution_cache.prepare(cache, "key-1") == "created"
    _cache_one(cache, notebook)
    assert execution_cache.cached(cache, [notebook]) == {str(notebook): True}
    assert execution_cache.executed(cache, notebook).cells[0].outputs[0].text == "2\n"
    assert execution_cache.prepare(cache, "key-1") == "kept"
    assert execution_cache.cached(cache, [notebook]) == {str(notebook): True}
    assert execution_cache.prepare(cache, "key-2") == "emptied"
    assert execution_cache.cached(cache, [notebook]) == {str(notebook): False}
    assert execution_cache.executed(cache, notebook) is None


def test_a_notebook_whose_code_changed_is_not_served_from_the_cache(tmp_path):
    cache = tmp_path / "cache"
    notebook = tmp_path / "nb.ipynb"
    nbformat.write(
        nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("print(1 + 1)")]), str(notebook)
    )
    execution_cache.prepare(cache, "k")
    _cache_one(cache, notebook)
    nbformat.write(
        nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("print(1 + 2)")]), str(notebook)
    )
    assert execution_cache.cached(cache, [notebook]) == {str(notebook): False}


def _notebook(path, *sources):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(s) for s in sources])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python", "language": "python"}
    nbformat.write(nb, path)
    return path


def test_execute_runs_the_uncached_notebooks_once_and_stops_at_a_failing_one(tmp_path):
    """execute (make book's parallel run before the build) caches what the build then reuses,
    runs nothing the cache holds, and reports a failing notebook with its cell, uncached."""
    config = tmp_path / "_config.yml"
    config.write_text("execute:\n  timeout: 60\n  allow_errors: false\n")
    cache = tmp_path / "cache"
    good = [_notebook(tmp_path / f"nb{i}.ipynb", f"x = {i}", "print(x + 1)") for i in range(2)]
    bad = _notebook(tmp_path / "bad.ipynb", "1 / 0  # the failing cell")
    lines = []
    failed = execution_cache.execute(cache, config, [*good, bad], jobs=2, log=lines.append)
    assert list(failed) == [str(bad)]
    assert "1 / 0  # the failing cell" in failed[str(bad)]
    assert sum("Executed notebook in" in line for line in lines) == 2
    assert execution_cache.cached(cache, [*good, bad]) == {
        str(good[0]): True,
        str(good[1]): True,
        str(bad): False,
    }
    outputs = execution_cache.executed(cache, good[1]).cells[1].outputs
    assert outputs[0]["text"] == "2\n"
    lines.clear()
    assert execution_cache.execute(cache, config, good, log=lines.append) == {}
    assert lines == []  # nothing ran again


def test_a_failure_is_told_as_it_happens_and_a_dead_kernel_is_named(tmp_path):
    """A notebook that fails is told when it fails, not after a longer one ends; one whose
    kernel dies is a failure named by its notebook, not an exception that names nothing."""
    config = tmp_path / "_config.yml"
    config.write_text("execute:\n  timeout: 60\n  allow_errors: false\n")
    cache = tmp_path / "cache"
    # the largest file runs first: the slow one, padded
    slow = _notebook(tmp_path / "slow.ipynb", "import time\ntime.sleep(6)" + " " * 4000)
    dies = _notebook(tmp_path / "dies.ipynb", "import os\nos._exit(1)")
    lines = []
    failed = execution_cache.execute(cache, config, [slow, dies], jobs=2, log=lines.append)
    assert list(failed) == [str(dies)]
    assert "DeadKernelError" in failed[str(dies)] or "died" in failed[str(dies)].lower()
    told = [k for k, line in enumerate(lines) if "dies.ipynb: executing notebook failed" in line]
    done = [k for k, line in enumerate(lines) if "slow.ipynb: Executed notebook" in line]
    assert told == [0]
    assert done == [1]
