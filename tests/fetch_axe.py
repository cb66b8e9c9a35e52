"""axe-core for the browser check: fetched from the npm registry by name at the version that
tests/axe-core.json pins, and checked against the registry's sha512 integrity held there.

``python tests/fetch_axe.py`` downloads the tarball (``npm pack``, no root needed) into
.venv/axe-core/ unless it is already there, and exits non-zero when its sha512 differs from
the pin (a mismatched file is deleted, never used). ``axe_source()`` checks the cached
tarball again on every call and reads only ``package/axe.min.js`` out of it, refusing any
archive whose member paths are absolute or climb out with ``..``. axe is injected into the
pages by tests/browser.py; the book itself never ships it.
"""

import base64
import hashlib
import json
import subprocess
import sys
import tarfile
from pathlib import Path, PurePosixPath

ROOT = Path(__file__).resolve().parent.parent
PIN = json.loads((Path(__file__).parent / "axe-core.json").read_text())
CACHE = ROOT / ".venv" / "axe-core"


class IntegrityError(Exception):
    pass


def tarball():
    return CACHE / f"{PIN['package']}-{PIN['version']}.tgz"


def integrity(path):
    """The npm-style integrity string (sha512-<base64>) of a file."""
    return "sha512-" + base64.b64encode(hashlib.sha512(path.read_bytes()).digest()).decode()


def verify(path):
    got = integrity(path)
    if got != PIN["integrity"]:
        raise IntegrityError(
            f"{path.name}: sha512 {got} is not the pinned {PIN['integrity']}"
            f" ({PIN['package']}@{PIN['version']}, tests/axe-core.json)"
        )


def fetch():
    """The verified tarball, downloaded first when it is not in the cache."""
    path = tarball()
    if not path.exists():
        CACHE.mkdir(parents=True, exist_ok=True)
        subprocess.run(
            [
                "npm",
                "pack",
                f"{PIN['package']}@{PIN['version']}",
                "--silent",
                "--pack-destination",
                str(CACHE),
                "--cache",
                str(CACHE / "npm-cache"),
            ],
            check=True,
            stdout=subprocess.DEVNULL,
        )
    try:
        verify(path)
    except IntegrityError:
        path.unlink()
        raise
    return path


def safe_member(name):
    p = PurePosixPath(name)
    return not p.is_absolute() and ".." not in p.parts and "\\" not in name


def axe_source(path=None):
    """The text of axe.min.js from the verified tarball."""
    path = path or tarball()
    verify(path)
    with tarfile.open(path, "r:gz") as tar:
        names = tar.getnames()
        bad = [n for n in names if not safe_member(n)]
        if bad:
            raise IntegrityError(f"{path.name}: unsafe member paths {bad[:3]}")
        member = tar.getmember(PIN["member"])
        if not member.isfile():
            raise IntegrityError(f"{path.name}: {PIN['member']} is not a regular file")
        return tar.extractfile(member).read().decode("utf-8")


def main():
    try:
        path = fetch()
        source = axe_source(path)
    except FileNotFoundError:
        sys.exit("axe-core: npm is needed to fetch it (Node.js's package manager, no root needed)")
    except (IntegrityError, subprocess.CalledProcessError, KeyError, tarfile.TarError) as e:
        sys.exit(f"axe-core: {e}")
    print(
        f"axe-core {PIN['version']}: {path.name} matches the pinned sha512"
        f" ({len(source) // 1024} KiB of axe.min.js)"
    )


if __name__ == "__main__":
    main()
