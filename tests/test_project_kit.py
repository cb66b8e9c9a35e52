"""What a newcomer relies on: the licences, the contributor's guide, the hooks, the citation
file and the changelog, each checked against the files and tools it describes.

The guide's make targets, file paths and cheap command blocks are taken from the guide itself,
so a renamed file or target fails here instead of misleading a reader. The hooks are run on
generated notebooks and files whose verdict follows from the rule they enforce.
"""

import datetime
import os
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import nbformat
import numpy as np
import pytest
import yaml
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output

import lib

ROOT = Path(__file__).parents[1]
GUIDE = ROOT / "CONTRIBUTING.md"
GOLDEN_TAGS = ("keep_output", "nbval-check-output")


# Paths the guide names that only a build makes.
BUILT = ("book/_build/",)

# cffconvert is installed into .venv from requirements-nodeps.lock, without its declared
# dependencies (its pin jsonschema < 4 conflicts with the book's packages; it runs with 4)
CFFCONVERT = Path(sys.executable).with_name("cffconvert")


def read(path):
    return Path(path).read_text(encoding="utf-8")


# --- the Makefile and the guide's text --------------------------------------------------

TARGET_LINE = re.compile(r"^([A-Za-z][\w.-]*(?:[ \t]+[A-Za-z][\w.-]*)*)[ \t]*:(?![=:])", re.M)
FENCE = re.compile(r"^(?:<!-- (\w+):[^\n]*-->\n)?```(\w*)\n(.*?)^```$", re.M | re.S)
SPAN = re.compile(r"(`+)(.+?)\1", re.S)
MAKE = re.compile(r"(?:^|[\s;&|(])make ([a-z][\w-]*)")
PATH_TOKEN = re.compile(r"\.?[\w*-]+(?:[./][\w*-]+)*/?")
SUFFIXES = {".md", ".py", ".js", ".yml", ".yaml", ".toml", ".txt", ".cff", ".ipynb", ".sty"}


def makefile_targets():
    """The names of the explicit targets, read from the Makefile's rule lines."""
    return {n for m in TARGET_LINE.finditer(read(ROOT / "Makefile")) for n in m.group(1).split()}


def blocks(text):
    """(marker, language, body) of every fenced block; marker is the word of an HTML comment
    on the line above the fence (``<!-- cheap: ... -->``), or None."""
    return [(m.group(1), m.group(2), m.group(3)) for m in FENCE.finditer(text)]


def code_texts(text):
    """The inline code spans of the prose and the lines of every fenced block, without the
    comments of those lines."""
    prose = FENCE.sub("", text)
    spans = [m.group(2).strip() for m in SPAN.finditer(prose)]
    lines = [line.split(" #")[0] for _, _, body in blocks(text) for line in body.splitlines()]
    return spans + lines


def make_targets_named(text):
    return {t for chunk in code_texts(text) for t in MAKE.findall(chunk)}


def path_tokens(text):
    """The words of a text that name a file, a folder or a pattern of them: a word that holds
    a slash or a *, ends with a known suffix, is a dot-file or is the Makefile."""
    found = set()
    for word in text.split():
        token = word.lstrip("(\"'").rstrip(")],;:.\"'")
        if not PATH_TOKEN.fullmatch(token) or token.startswith("-"):
            continue
        if (
            "/" in token
            or ("*" in token and not token.startswith("*"))
            or Path(token).suffix in SUFFIXES
            or (token.startswith(".") and token[1:].isalpha())
            or token == "Makefile"
        ):
            found.add(token)
    return found


def paths_named(text):
    """Every file or folder the code spans and blocks of a Markdown text name."""
    return {token for chunk in code_texts(text) for token in path_tokens(chunk)}


def test_the_target_parser_finds_every_phony_target():
    makefile = read(ROOT / "Makefile").replace("\\\n", " ")  # join continued lines
    phony = [n for m in re.finditer(r"^\.PHONY:(.*)$", makefile, re.M) for n in m.group(1).split()]
    assert phony
    assert set(phony) <= makefile_targets()


def test_the_target_parser_reads_rules_and_not_variables():
    makefile = "A := 1\nB ?= 2\nx y: z\n\t@echo no: target\n$(S): w\nc:\n.PHONY: x\n"
    targets = {n for m in TARGET_LINE.finditer(makefile) for n in m.group(1).split()}
    assert targets == {"x", "y", "c"}


def test_every_make_target_the_guide_names_exists():
    named = make_targets_named(read(GUIDE))
    assert {"test", "book", "book-student", "pdf", "test-browser", "lab"} <= named
    missing = named - makefile_targets()
    assert not missing, f"CONTRIBUTING.md names make targets the Makefile lacks: {missing}"


def test_every_path_the_guide_names_exists():
    named = paths_named(read(GUIDE))
    assert {"lib/panels/model.js", "book/appendix/errata.md", ".ci/run"} <= named
    for path in sorted(named):
        if path.startswith(BUILT):
            continue
        if "*" in path:
            assert list(ROOT.glob(path)), f"CONTRIBUTING.md names {path}, which matches nothing"
        else:
            assert (ROOT / path).exists(), f"CONTRIBUTING.md names {path}, which is missing"


def test_the_path_finder_takes_paths_and_leaves_other_code():
    text = (
        "Run `.venv/bin/ruff check lib tests` on `lib/dh.py`, see `README.md` and the\n"
        "`Makefile`; `lib.plotting`, `make test`, `-p no:xdist` and ``{glue:text}`x:.1f` ``\n"
        "are not paths.\n```bash\nls book/chapters/*.ipynb  # not/a/path\n```\n"
    )
    assert paths_named(text) == {
        ".venv/bin/ruff",
        "lib/dh.py",
        "README.md",
        "Makefile",
        "book/chapters/*.ipynb",
    }


def clean_env():
    """The environment without pytest's own variables, for a pytest run inside this one."""
    return {k: v for k, v in os.environ.items() if not k.startswith("PYTEST_")}


def test_the_guide_marks_cheap_blocks_and_they_run():
    cheap = [body for marker, _, body in blocks(read(GUIDE)) if marker == "cheap"]
    assert cheap, "CONTRIBUTING.md marks no command block as cheap"
    for body in cheap:
        run = subprocess.run(
            ["bash", "-euo", "pipefail", "-c", body],
            cwd=ROOT,
            env=clean_env(),
            capture_output=True,
            text=True,
            timeout=600,
        )
        assert run.returncode == 0, f"{body}\n{run.stdout[-3000:]}\n{run.stderr[-3000:]}"


def test_the_guide_lists_what_ci_runs_in_its_order():
    ci = [body for marker, _, body in blocks(read(GUIDE)) if marker == "ci"]
    assert len(ci) == 1
    # .ci/run runs each make target as `step make ...` (timed)
    runs = [line.strip().removeprefix("step ") for line in read(ROOT / ".ci" / "run").splitlines()]
    assert ci[0].splitlines() == [line for line in runs if line.startswith("make ")]


def test_make_test_runs_the_hooks_on_every_file():
    recipe = read(ROOT / "Makefile").split("\ntest:", 1)[1].split("\n\n", 1)[0]
    assert "$(BIN)/pre-commit run --all-files" in recipe


# --- the licences -----------------------------------------------------------------------


def test_the_code_licence_is_mit():
    text = read(ROOT / "LICENSE")
    assert text.startswith("MIT License\n\nCopyright (c) 2026 The book's contributors\n")
    assert 'THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND' in text


def test_the_text_licence_is_cc_by_4():
    text = read(ROOT / "LICENSE-text")
    assert "Creative Commons Attribution 4.0 International" in text
    assert "https://creativecommons.org/licenses/by/4.0/legalcode" in text


def licence_entries():
    """The paths and patterns that LICENSE-text lists under each licence."""
    text = read(ROOT / "LICENSE-text").split("Which licence applies to what", 1)[1]
    parts = re.split(r"\n(?:MIT|Neither)\b.*:\n", text)
    assert len(parts) == 3, "LICENSE-text lists CC BY 4.0, then MIT, then neither"
    return dict(zip(("cc", "mit", "neither"), map(path_tokens, parts), strict=True))


def covered(path, entries):
    for entry in entries:
        if entry.endswith("/") and path.startswith(entry):
            return True
        if "*" in entry and Path(path).match(entry):
            return True
        if path == entry:
            return True
    return False


def tracked_files():
    run = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return [p for p in run.stdout.splitlines() if p]


def test_every_path_the_licence_names_exists():
    entries = licence_entries()
    assert "lib/" in entries["mit"]
    assert "book/intro.md" in entries["cc"]
    for part in ("cc", "mit"):
        for entry in sorted(entries[part]):
            matches = list(ROOT.glob(entry)) if "*" in entry else [ROOT / entry]
            assert matches, f"LICENSE-text lists {entry}, which matches nothing"
            assert all(p.exists() for p in matches), f"LICENSE-text lists {entry}: missing"


def test_every_tracked_file_falls_under_a_licence():
    entries = licence_entries()
    listed = entries["cc"] | entries["mit"]
    files = tracked_files()
    assert "lib/dh.py" in files
    uncovered = [p for p in files if p not in ("LICENSE", "LICENSE-text")]
    uncovered = [p for p in uncovered if not covered(p, listed)]
    assert not uncovered, f"say under which licence these fall, in LICENSE-text: {uncovered}"


def test_readme_and_front_page_say_which_licence_is_which():
    for path in (ROOT / "README.md", ROOT / "book" / "intro.md"):
        text = read(path)
        assert "CC BY 4.0" in text, path.name
        assert "MIT" in text, path.name
        assert "`LICENSE-text`" in text, path.name


# --- the hooks --------------------------------------------------------------------------


def hooks():
    config = yaml.safe_load(read(ROOT / ".pre-commit-config.yaml"))
    return {h["id"]: h for repo in config["repos"] for h in repo["hooks"]}, config["repos"]


def test_every_hook_is_local_and_runs_a_tool_of_the_venv():
    by_id, repos = hooks()
    assert [r["repo"] for r in repos] == ["local"]
    assert set(by_id) == {"ruff-check", "ruff-format", "nbstripout", "golden-outputs-only"}
    for hook in by_id.values():
        assert hook["language"] == "system", hook["id"]
        assert hook["entry"].startswith(".venv/bin/"), hook["id"]
        assert (ROOT / hook["entry"].split()[0]).exists(), hook["id"]
    assert "additional_dependencies" not in str(by_id)


def test_the_format_hook_checks_the_chapters_too():
    hook = hooks()[0]["ruff-format"]
    assert hook["types_or"] == ["python", "jupyter"]
    assert re.match(hook["files"], "book/chapters/01_forward_kinematics.ipynb")
    assert re.match(hook["files"], "book/_ext/print_edition.py")
    assert re.match(hook["files"], "tools/grading.py")
    assert not re.match(hook["files"], "book/intro.md")


def entry(hook_id):
    return hooks()[0][hook_id]["entry"].split()


FAULTS = ("output in a plain cell", "one tag only", "golden cell without output", "no golden")


def random_notebook(rng):
    """A chapter-like notebook: 2 to 6 plain code cells without outputs and 1 to 3 golden cells
    with a stored output, at random places; half of them then get one fault of FAULTS."""
    n_plain, n_golden = int(rng.integers(2, 7)), int(rng.integers(1, 4))
    golden = set(rng.choice(n_plain + n_golden, n_golden, replace=False).tolist())
    cells = [new_markdown_cell("# A chapter")]
    for i in range(n_plain + n_golden):
        cell = new_code_cell(f"print({i})", execution_count=i + 1)
        if i in golden:
            cell.metadata["tags"] = list(GOLDEN_TAGS)
            cell.outputs = [text_output(rng, i)]
        cells.append(cell)
    code = cells[1:]
    fault = FAULTS[int(rng.integers(len(FAULTS)))] if rng.random() < 0.5 else None
    pick = int(rng.choice(sorted(golden)))
    if fault == "output in a plain cell":
        plain = [c for j, c in enumerate(code) if j not in golden]
        plain[int(rng.integers(len(plain)))].outputs = [text_output(rng, 0)]
    elif fault == "one tag only":
        code[pick].metadata["tags"] = [GOLDEN_TAGS[int(rng.integers(2))]]
    elif fault == "golden cell without output":
        code[pick].outputs = []
    elif fault == "no golden":
        for j in golden:
            del code[j].metadata["tags"]
            code[j].outputs = []
    nb = new_notebook(cells=cells)
    for i, cell in enumerate(nb.cells):
        cell.id = str(i)  # nbstripout's own numbering of cell ids
    return nb


def text_output(rng, i):
    if rng.random() < 0.5:
        return new_output("stream", name="stdout", text=f"{i}\n")
    return new_output("execute_result", data={"text/plain": str(i)}, execution_count=i + 1)


def cell_tags(cell):
    return set(cell.get("metadata", {}).get("tags", []))


def stripped(nb):
    """nbstripout --keep-count keeps the outputs of cells tagged keep_output, and only those."""
    return all(not c.outputs or "keep_output" in cell_tags(c) for c in nb.cells[1:])


def golden_only(nb):
    """The book's rule: outputs only in golden cells, a golden cell has both tags and a stored
    output, and there is at least one."""
    code = nb.cells[1:]
    golden = [c for c in code if cell_tags(c)]
    return (
        bool(golden)
        and all(cell_tags(c) == set(GOLDEN_TAGS) and c.outputs for c in golden)
        and all(not c.outputs for c in code if not cell_tags(c))
    )


NOTEBOOK_SEEDS = range(40)


def generated_notebooks(folder):
    folder.mkdir(parents=True, exist_ok=True)
    made = {}
    for seed in NOTEBOOK_SEEDS:
        nb = random_notebook(np.random.default_rng(seed))
        path = folder / f"nb{seed:02d}.ipynb"
        nbformat.write(nb, path)
        made[path] = nb
    return made


def test_the_nbstripout_hook_refuses_outputs_outside_kept_cells_and_rewrites_nothing(tmp_path):
    made = generated_notebooks(tmp_path)
    before = {path: path.read_bytes() for path in made}
    command = [str(ROOT / entry("nbstripout")[0]), *entry("nbstripout")[1:]]
    run = subprocess.run([*command, *map(str, made)], capture_output=True, text=True)
    refused = set(re.findall(r"^Dry run: would have stripped (\S+)$", run.stdout, re.M))
    for path, nb in made.items():
        assert (str(path) not in refused) == stripped(nb), path.name
        assert path.read_bytes() == before[path], path.name
    assert refused
    assert len(refused) < len(made)
    assert run.returncode == 1


def test_the_golden_hook_holds_every_notebook_to_the_books_rule(tmp_path):
    # the hook runs tests/test_notebooks.py on book/chapters: run it on a copy of that test
    # beside generated chapters, with the project's pytest settings and .venv
    for name in ("tests/test_notebooks.py", "tests/conftest.py", "pyproject.toml"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / name, tmp_path / name)
    (tmp_path / ".venv").symlink_to(ROOT / ".venv")
    made = generated_notebooks(tmp_path / "book" / "chapters")
    run = subprocess.run(
        [*entry("golden-outputs-only"), "-rA"],
        cwd=tmp_path,
        env=clean_env(),
        capture_output=True,
        text=True,
        timeout=600,
    )
    results = re.findall(r"^(PASSED|FAILED) \S+\[(nb\d\d\.ipynb)\]", run.stdout, re.M)
    assert {name for _, name in results} == {p.name for p in made}, run.stdout[-3000:]
    failed = {name for verdict, name in results if verdict == "FAILED"}
    for path, nb in made.items():
        assert (path.name not in failed) == golden_only(nb), path.name
    assert failed
    assert len(failed) < len(made)
    assert run.returncode == 1


def test_the_format_hook_refuses_unformatted_code_and_rewrites_nothing(tmp_path):
    rng = np.random.default_rng(7)
    outcomes = []
    for case in range(12):
        spaced = rng.random(4) < 0.3  # a line written x=1 instead of x = 1
        path = tmp_path / f"m{case:02d}.py"
        path.write_text("".join(f"x{i}=1\n" if s else f"x{i} = 1\n" for i, s in enumerate(spaced)))
        before = path.read_bytes()
        run = subprocess.run(
            [str(ROOT / entry("ruff-format")[0]), *entry("ruff-format")[1:], str(path)],
            capture_output=True,
            text=True,
        )
        assert (run.returncode == 0) == (not spaced.any()), path.read_text()
        assert path.read_bytes() == before
        outcomes.append(run.returncode == 0)
    assert any(outcomes)
    assert not all(outcomes)


# --- versions, the changelog and the citation file --------------------------------------

VERSION_HEADING = re.compile(r"^## \[(\d+)\.(\d+)\.(\d+)\] - (\d{4}-\d{2}-\d{2})$")


def changelog_versions():
    """(version tuple, date) of every version heading, in the file's order."""
    found = []
    for line in read(ROOT / "CHANGELOG.md").splitlines():
        if line.startswith("## "):
            m = VERSION_HEADING.match(line)
            assert m or line == "## [Unreleased]", f"not a Keep a Changelog heading: {line}"
            if m:
                version = tuple(int(g) for g in m.groups()[:3])
                found.append((version, datetime.date.fromisoformat(m.group(4))))
    return found


def citation():
    return yaml.safe_load(read(ROOT / "CITATION.cff"))


def dotted(version):
    return ".".join(map(str, version))


def test_changelog_versions_are_newest_first():
    versions = changelog_versions()
    assert versions
    pairs = list(zip(versions, versions[1:], strict=False))
    assert all(newer[0] > older[0] for newer, older in pairs)
    assert all(newer[1] >= older[1] for newer, older in pairs)


def test_pyproject_follows_the_newest_changelog_entry():
    project = tomllib.loads(read(ROOT / "pyproject.toml"))["project"]
    assert project["version"] == dotted(changelog_versions()[0][0])


def test_the_library_follows_the_newest_changelog_entry():
    assert lib.__version__ == dotted(changelog_versions()[0][0])


def test_the_citation_follows_the_newest_changelog_entry():
    newest, date = changelog_versions()[0]
    cff = citation()
    assert cff["version"] == dotted(newest)
    assert cff["date-released"] == date.isoformat()


def test_the_citation_names_no_person():
    assert citation()["authors"] == [{"name": "The book's contributors"}]


@pytest.fixture(scope="module")
def cffconvert():
    """The venv's cffconvert; runs it with the given arguments."""
    assert CFFCONVERT.is_file(), "cffconvert is not in the venv: run make"
    env = dict(os.environ)

    def run(*args):
        command = [str(CFFCONVERT), *map(str, args)]
        return subprocess.run(command, env=env, capture_output=True, text=True, timeout=120)

    def verdicts(paths):
        """cffconvert's own check, the one --validate calls, on many files in one process."""
        script = (
            "import sys\n"
            "from jsonschema.exceptions import ValidationError\n"
            "from cffconvert.cli.create_citation import create_citation\n"
            "for path in sys.argv[1:]:\n"
            "    try:\n"
            "        create_citation(path, None).validate()\n"
            "    except (ValidationError, ValueError):  # ValueError: no cff-version\n"
            "        print('invalid')\n"
            "    else:\n"
            "        print('valid')\n"
        )
        command = [sys.executable, "-c", script, *map(str, paths)]
        done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, done.stderr
        return [line.split()[0] == "valid" for line in done.stdout.splitlines()]

    run.verdicts = verdicts
    return run


def write_cff(path, cff):
    path.write_text(yaml.safe_dump(cff, allow_unicode=True, sort_keys=False), encoding="utf-8")
    return path


def test_cffconvert_validates_the_citation_file(cffconvert):
    run = cffconvert("--validate", "-i", ROOT / "CITATION.cff")
    assert run.returncode == 0, run.stdout + run.stderr
    assert "valid according to schema version 1.2.0" in run.stdout


def test_cffconvert_refuses_an_unknown_key(cffconvert, tmp_path):
    cff = {**citation(), "licence": "MIT"}  # the schema's key is spelled license
    run = cffconvert("--validate", "-i", write_cff(tmp_path / "CITATION.cff", cff))
    assert run.returncode != 0
    assert "'licence' was unexpected" in run.stdout + run.stderr


REQUIRED = {"cff-version", "message", "title", "authors"}  # required by the CFF 1.2.0 schema


def test_cffconvert_refuses_the_file_without_a_required_key_only(cffconvert, tmp_path):
    keys = list(citation())
    paths = []
    for key in keys:
        cff = citation()
        del cff[key]
        paths.append(write_cff(tmp_path / f"without-{key}.cff", cff))
    assert cffconvert.verdicts(paths) == [key not in REQUIRED for key in keys]
    assert cffconvert.verdicts([ROOT / "CITATION.cff"]) == [True]
