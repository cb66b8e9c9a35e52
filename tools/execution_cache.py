"""The cache of executed notebooks, kept only while what they ran against is unchanged.

The book executes its notebooks through jupyter-cache (``execute_notebooks: cache`` in
``_config.yml``), which keys each notebook on its code cells: an unchanged notebook is not run
again, and ``make pdf`` takes the outputs that ``make book`` computed. A notebook's outputs
also depend on lib and on the installed packages, which jupyter-cache does not see. So the
cache folder carries a key, a hash of lib's files and of ``requirements.lock``, and is emptied
before a build whenever that key has changed: a cached output is never older than the code
that made it.

The build itself executes the notebooks it does not find in the cache one after another.
``execute`` runs them beforehand, as many at a time as there are cores (jupyter-cache's own
executors would not install the stall's fix, ``zmq_wakeup``, in their workers), exactly as
myst-nb would (``single_nb_execution`` in the notebook's folder, under the ``execute`` settings
of ``_config.yml``), and caches each one the way myst-nb does; the build then finds them all.
A notebook that fails stops ``execute`` with the error, which names the notebook and the cell.

Usage (the Makefile's book, book-student and pdf targets)::

    python -m tools.execution_cache prepare CACHE          # before a build
    python -m tools.execution_cache execute CACHE CONFIG NB.ipynb...  # run the uncached
    python -m tools.execution_cache report CACHE NB.ipynb...  # which will run, which not
"""

import hashlib
import json
import os
import shutil
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
KEY_FILE = "lib-and-lock.sha256"
TIMES_FILE = ".execution-times.json"  # beside the cache: each notebook's last run [s]
SKIP = {"__pycache__", ".ipynb_checkpoints"}


def key(lib=ROOT / "lib", lock=ROOT / "requirements.lock"):
    """Hash of every file under ``lib`` (path and content) and of the lock file."""
    lib, lock = Path(lib), Path(lock)
    if not lib.is_dir():
        raise ValueError(f"lib: {lib} is not a folder")
    if not lock.is_file():
        raise ValueError(f"lock: {lock} is not a file")
    digest = hashlib.sha256()
    files = sorted(
        p
        for p in lib.rglob("*")
        if p.is_file() and not SKIP & set(p.relative_to(lib).parts[:-1]) and p.suffix != ".pyc"
    )
    for path in files + [lock]:
        name = path.relative_to(lib).as_posix() if path != lock else "<lock>"
        data = path.read_bytes()
        digest.update(f"{name}\0{len(data)}\0".encode())
        digest.update(data)
    return digest.hexdigest()


def prepare(cache, current):
    """Empty ``cache`` unless it was filled under the key ``current``; return what was done."""
    cache = Path(cache)
    stamp = cache / KEY_FILE
    if stamp.is_file() and stamp.read_text().strip() == current:
        return "kept"
    state = "emptied" if cache.exists() else "created"
    if cache.exists():
        shutil.rmtree(cache)
    cache.mkdir(parents=True)
    stamp.write_text(current + "\n")
    return state


def executed(cache, path):
    """The notebook at ``path`` with the outputs the cache holds for its code, or None.

    (myst-nb's own copy in ``_build/jupyter_execute`` keeps the source's empty outputs when
    the outputs come from the cache, so the checks read them here.)"""
    import nbformat
    from jupyter_cache import get_cache

    try:
        _, notebook = get_cache(str(cache)).merge_match_into_notebook(
            nbformat.read(str(path), as_version=4)
        )
    except KeyError:
        return None
    return notebook


def cached(cache, notebooks):
    """For each notebook, whether the cache holds its executed outputs (same code cells)."""
    return {str(path): executed(cache, path) is not None for path in notebooks}


def _execute_one(path, timeout, allow_errors):
    """Execute the notebook at ``path`` as myst-nb's cache mode does: (notebook, seconds, error)."""
    import nbformat
    from jupyter_cache.executors.utils import single_nb_execution

    sys.path.insert(0, str(ROOT / "book" / "_ext"))  # the stall's fix is the book's own
    import zmq_wakeup

    zmq_wakeup.install()
    path = Path(path).resolve()
    notebook = nbformat.read(str(path), as_version=4)
    try:
        result = single_nb_execution(
            notebook,
            cwd=str(path.parent),
            allow_errors=allow_errors,
            timeout=timeout,
            meta_override=True,
        )
    except Exception as error:  # a kernel that died or never started: named, not raised
        return notebook, 0.0, f"{type(error).__name__}: {error}"
    return notebook, result.time, result.exc_string if result.err is not None else None


def execute(cache, config, notebooks, jobs=None, log=print):
    """Execute and cache those of ``notebooks`` the cache does not hold, ``jobs`` at a time
    (default: one per core); ``config`` is the book's ``_config.yml``. Returns the notebooks
    that failed, each with its error (none cached)."""
    import yaml
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    settings = yaml.safe_load(Path(config).read_text(encoding="utf-8")).get("execute", {})
    timeout, allow_errors = settings.get("timeout", 30), settings.get("allow_errors", False)
    found = cached(cache, notebooks)
    todo = [path for path in notebooks if not found[str(path)]]
    failed = {}
    if not todo:
        return failed
    jobs = max(1, min(jobs or os.cpu_count() or 1, len(todo)))
    # the longest first (by their last run, else the largest file first), so that the others
    # fill the other cores meanwhile; the times outlive an emptied cache
    times_file = Path(cache).parent / TIMES_FILE
    try:
        last = json.loads(times_file.read_text())
    except (OSError, ValueError):
        last = {}
    todo.sort(
        key=lambda path: (-last.get(Path(path).name, float("inf")), -Path(path).stat().st_size)
    )
    db = get_cache(str(cache))
    with ProcessPoolExecutor(jobs) as pool:
        runs = {pool.submit(_execute_one, str(path), timeout, allow_errors): path for path in todo}
        # each as it finishes: a failure is told at once, and the notebooks not yet started
        # are not run (the build stops on it anyway)
        for run in as_completed(runs):
            path = runs[run]
            if run.cancelled():
                continue
            notebook, seconds, error = run.result()
            if error is not None:
                failed[str(path)] = error
                log(f"{path}: executing notebook failed\n{error}")
                for other in runs:
                    other.cancel()
                continue
            # what myst-nb does with a notebook it executed, so that the build matches it
            record = db.add_nb_to_project(str(Path(path).resolve()))
            db.cache_notebook_bundle(
                CacheBundleIn(notebook, record.uri, data={"execution_seconds": seconds}),
                check_validity=False,
                overwrite=True,
            )
            log(f"{path}: Executed notebook in {seconds:.2f} seconds")
            last[Path(path).name] = round(seconds, 2)
    times_file.parent.mkdir(parents=True, exist_ok=True)
    times_file.write_text(json.dumps(last, indent=1, sort_keys=True) + "\n")
    return failed


def main(argv):
    if len(argv) < 2 or argv[0] not in ("prepare", "report", "execute"):
        sys.exit(__doc__)
    command, cache = argv[0], Path(argv[1])
    if command == "prepare":
        state = prepare(cache, key())
        reason = {
            "kept": "lib and the lock are unchanged since it was filled",
            "emptied": "lib or the lock changed since it was filled",
            "created": "there was none",
        }[state]
        print(f"execution cache {cache}: {state} ({reason})")
        return
    # report and execute trust the cache only under the current key, whoever calls them
    state = prepare(cache, key())
    if state != "kept":
        print(f"execution cache {cache}: {state} (lib or the lock changed, or there was none)")
    if command == "execute":
        if len(argv) < 3:
            sys.exit(__doc__)
        failed = execute(cache, argv[2], [Path(p) for p in argv[3:]])
        if failed:
            sys.exit(f"{len(failed)} notebooks failed: {', '.join(sorted(failed))}")
        return
    found = cached(cache, argv[2:])
    reused = [Path(p).stem for p, hit in found.items() if hit]
    run = [Path(p).stem for p, hit in found.items() if not hit]
    print(
        f"reusing the executed outputs of {len(reused)} of {len(found)} notebooks"
        f" from {cache}" + (f": {', '.join(reused)}" if reused else "")
    )
    if run:
        print(f"executing {len(run)} notebooks whose code or lib changed: {', '.join(run)}")


if __name__ == "__main__":
    main(sys.argv[1:])
