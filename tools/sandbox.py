"""The sandbox each graded notebook's kernel runs in: bubblewrap (``bwrap``) on Linux.

A kernel started through :func:`command` sees, read-only, the system's programs and libraries
(``/usr``, ``/etc``), the Python it runs on, the venv and lib's own folder, and nothing else
of the machine: not the book (its chapters, the hidden tests in ``book/exercises``), not the
grader's files, not the other submissions, not ``/tmp`` or any home. Its one writable place is
``home`` (a throw-away folder holding a copy of its one submission, its profile, its
temporary files), beside the folder of its sockets. It has no network (a loopback of its
own), its own process namespace (every process it starts is killed when the kernel is: the
sandbox's first process dies with the grader's launcher, and the namespace with it), and
limits on memory, processes, CPU time and file size. Run as root (CI), the kernel gives up
root for a user id of its own (:data:`UIDS`) before it starts, so that the process limit
holds.

Where bubblewrap cannot run (not installed, no user namespaces, macOS), :func:`problem` says
why; the grader then refuses to run unless told ``GRADE_UNSANDBOXED=1``, when the kernel runs
as a plain process under the same limits, a fresh profile and a fresh working folder, but
sees and may write everything its user may.
"""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

#: the sandbox's home, inside: the copy of the submission, the profile, temporary files
HOME = "/home/student"
#: as root, each kernel runs as a user id of its own drawn from this range (no account has
#: it): its processes count alone against the process limit, and no two sandboxes, nor any
#: other program of the machine, share a user
UIDS = range(200_000, 1_200_000)
#: the kernel's resource limits: address space [bytes], processes and threads, CPU [s], the
#: size of one written file [bytes]
LIMITS = {"memory": 8 << 30, "processes": 128, "cpu": 3600, "file_size": 1 << 30}

# Run inside the sandbox before the kernel: the limits (hard, so the kernel cannot raise them
# again), root given up where the grader runs as root, then the kernel itself.
PRELUDE = """\
import json, os, resource, sys
limits = json.loads(sys.argv[1])
for what, value in (
    (resource.RLIMIT_AS, limits["memory"]),
    (resource.RLIMIT_NPROC, limits["processes"]),
    (resource.RLIMIT_CPU, limits["cpu"]),
    (resource.RLIMIT_FSIZE, limits["file_size"]),
    (resource.RLIMIT_CORE, 0),
):
    resource.setrlimit(what, (value, value))
if os.getuid() == 0 and limits["drop_root"]:
    os.setgroups([])
    os.setgid(limits["uid"])
    os.setuid(limits["uid"])
os.execv(sys.argv[2], sys.argv[2:])
"""


def bwrap():
    """The path of bwrap, or None."""
    return shutil.which("bwrap")


def problem():
    """None when a notebook can be sandboxed here, else why not (one sentence)."""
    if sys.platform != "linux":
        return f"bubblewrap runs on Linux only (this is {sys.platform})"
    if bwrap() is None:
        return "bubblewrap (bwrap) is not installed"
    try:
        run = subprocess.run(
            [*_namespaces(), "--ro-bind", "/", "/", "--", "/bin/true"],
            capture_output=True,
            text=True,
            timeout=30,
        )
    except (OSError, subprocess.TimeoutExpired) as error:
        return f"bwrap does not run: {error}"
    if run.returncode != 0:
        return f"bwrap cannot make a sandbox here: {run.stderr.strip() or run.returncode}"
    return None


def _namespaces():
    root = os.geteuid() == 0
    return [
        bwrap(),
        "--die-with-parent",
        "--new-session",
        "--unshare-pid",
        "--unshare-net",
        "--unshare-ipc",
        "--unshare-uts",
        "--unshare-cgroup-try",
        # as root, no user namespace: the kernel gives up root itself (PRELUDE); otherwise one
        *([] if root else ["--unshare-user"]),
    ]


def _with_parents(path, made):
    """bwrap arguments that make every missing parent of ``path`` a readable folder."""
    args = []
    for parent in reversed(Path(path).parents):
        if str(parent) != "/" and str(parent) not in made:
            made.add(str(parent))
            args += ["--perms", "0755", "--dir", str(parent)]
    return args


def readable():
    """The folders the kernel must read besides the system's: Python, the venv, lib."""
    import lib

    folders = {Path(sys.base_prefix).resolve(), Path(sys.prefix).absolute()}
    folders.add(Path(lib.__file__).resolve().parent)
    return sorted(folders)


def environment(home):
    """The kernel's whole environment: a fresh profile and caches under ``home``."""
    return {
        "PATH": f"{Path(sys.executable).parent}:/usr/local/bin:/usr/bin:/bin",
        "HOME": home,
        "TMPDIR": f"{home}/.tmp",
        "IPYTHONDIR": f"{home}/.ipython",
        "MPLCONFIGDIR": f"{home}/.matplotlib",
        "JUPYTER_CONFIG_DIR": f"{home}/.jupyter",
        "JUPYTER_DATA_DIR": f"{home}/.jupyter/data",
        "JUPYTER_RUNTIME_DIR": f"{home}/.jupyter/runtime",
        "PYTHONNOUSERSITE": "1",
        "PYDEVD_DISABLE_FILE_VALIDATION": "1",
        "LANG": "C.UTF-8",
        # one thread of numerical work per kernel: the grader runs a kernel per core
        "OPENBLAS_NUM_THREADS": "1",
        "OMP_NUM_THREADS": "1",
        "MKL_NUM_THREADS": "1",
    }


def prepare_home(home):
    """Fill the fresh folder ``home`` (outside path) with an empty profile (no history, no
    startup files) and matplotlib's font list (built once, not per notebook)."""
    home = Path(home)
    for sub in (".tmp", ".ipython/profile_default", ".matplotlib", ".jupyter/runtime"):
        (home / sub).mkdir(parents=True, exist_ok=True)
    (home / ".ipython" / "profile_default" / "ipython_kernel_config.py").write_text(
        "c.HistoryManager.enabled = False\n", encoding="utf-8"
    )
    try:
        import matplotlib

        for font_list in Path(matplotlib.get_cachedir()).glob("fontlist-*.json"):
            shutil.copyfile(font_list, home / ".matplotlib" / font_list.name)
    except Exception:  # no font list to share: the kernel builds its own
        pass


def new_uid():
    """A user id for one sandbox's kernel, as root (:data:`UIDS`)."""
    import secrets

    return UIDS[secrets.randbelow(len(UIDS))]


def give_away(uid, *paths):
    """As root, hand ``paths`` (recursively) to ``uid``, whom the sandboxed kernel runs as."""
    if os.geteuid() != 0:
        return
    for top in paths:
        os.lchown(top, uid, uid)
        for folder, _, files in os.walk(top):
            os.chown(folder, uid, uid)
            for name in files:
                os.lchown(os.path.join(folder, name), uid, uid)


def command(kernel, home, runtime, limits=None, sandboxed=True, uid=None):
    """The command that starts ``kernel`` (an argv list) under the limits, in the sandbox.

    ``home`` is the outside folder that becomes the sandbox's home ``HOME`` (its only
    writable place with ``runtime``, the folder of the kernel's sockets and connection file,
    seen at the same path inside); as root, the kernel runs as ``uid``. Unsandboxed, the
    kernel runs as a plain process under the limits.
    """
    uid = UIDS[0] if uid is None else uid
    limits = {**LIMITS, **(limits or {}), "uid": uid, "drop_root": sandboxed}
    start = [sys.executable, "-c", PRELUDE, json.dumps(limits)]
    if not sandboxed:
        return [*start, *kernel]
    args, made = _namespaces(), set()
    for name in ("bin", "lib", "lib64", "sbin"):
        path = Path("/") / name
        if path.is_symlink():
            args += ["--symlink", os.readlink(path), str(path)]
        elif path.is_dir():
            args += ["--ro-bind", str(path), str(path)]
    args += ["--ro-bind", "/usr", "/usr", "--ro-bind", "/etc", "/etc"]
    made.update({"/usr", "/etc", "/bin", "/lib", "/lib64", "/sbin"})
    for folder in readable():
        if not str(folder).startswith(("/usr/", "/etc/")):
            args += _with_parents(folder, made) + ["--ro-bind", str(folder), str(folder)]
            made.add(str(folder))
    # shared memory of its own (multiprocessing's semaphores live there), 256 MB at most
    args += ["--proc", "/proc", "--dev", "/dev"]
    args += ["--size", str(256 << 20), "--perms", "1777", "--tmpfs", "/dev/shm"]
    args += _with_parents(HOME, made) + ["--bind", str(home), HOME]
    args += _with_parents(runtime, made) + ["--bind", str(runtime), str(runtime)]
    args += ["--remount-ro", "/", "--chdir", HOME, "--clearenv"]
    for key, value in environment(HOME).items():
        args += ["--setenv", key, value]
    if os.geteuid() == 0:
        args += ["--cap-add", "CAP_SETUID", "--cap-add", "CAP_SETGID"]
    return [*args, "--", *start, *kernel]
