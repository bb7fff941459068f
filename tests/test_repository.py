"""The repository stands on its own: no tracked file points outside it; citation metadata.

A clone has only what is tracked, so a reference to a path outside the work tree, to a
machine's absolute path or to the team's working notes dangles for every other reader.
"""

import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from trainbridge import __version__

REPO = Path(__file__).resolve().parents[1]
# spelled in pieces so that this file does not name what it looks for
NOTES = "REPRODUCTION" + "-NOTES"
SHARED = "shared" + "/paper"
RELATIVE = re.compile(r"(?:\.\./)+[A-Za-z0-9_.\-/]*")
ABSOLUTE = re.compile(r"(?<![\w.:/~])/(?:work|home|root|tmp|Users)/[A-Za-z0-9_.\-/]+")
SECTION_REF = re.compile(r"reproduction\.md §(\d+)")
# cffconvert's console script, installed next to this interpreter (see the Makefile)
CFFCONVERT = str(Path(sys.executable).parent / "cffconvert")


def _tracked_text_files() -> list[Path]:
    try:
        out = subprocess.run(["git", "ls-files", "-z"], cwd=REPO, capture_output=True,
                             check=True, timeout=30).stdout  # fmt: skip
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git work tree")
    files = []
    for name in out.decode().split("\0"):
        path = REPO / name
        if not name or not path.is_file() or path.is_symlink():
            continue
        data = path.read_bytes()
        if b"\0" in data[:8192]:  # binary (figure previews)
            continue
        files.append(path)
    return files


def test_no_tracked_file_names_a_path_outside_the_repository():
    bad = []
    for path in _tracked_text_files():
        text = path.read_text(errors="replace")
        rel = path.relative_to(REPO)
        for n, line in enumerate(text.splitlines(), 1):
            if NOTES in line or SHARED in line:
                bad.append(f"{rel}:{n}: names the team's working notes: {line.strip()}")
            for match in RELATIVE.finditer(line):
                target = (path.parent / match.group(0)).resolve()
                if not target.is_relative_to(REPO) or not target.exists():
                    bad.append(f"{rel}:{n}: '{match.group(0)}' is not a path in the repository")
            for match in ABSOLUTE.finditer(line):
                bad.append(f"{rel}:{n}: absolute path '{match.group(0)}'")
    assert not bad, "\n".join(bad)


def test_references_to_the_reproduction_notes_resolve():
    doc = (REPO / "docs/reproduction.md").read_text()
    sections = {int(n) for n in re.findall(r"^## §(\d+) ", doc, flags=re.MULTILINE)}
    assert sections == set(range(1, 11))
    cited = {}
    for path in _tracked_text_files():
        for n in SECTION_REF.findall(path.read_text(errors="replace")):
            cited.setdefault(int(n), []).append(str(path.relative_to(REPO)))
    assert cited, "nothing cites docs/reproduction.md"
    missing = {n: files for n, files in cited.items() if n not in sections}
    assert not missing, f"cited sections that do not exist: {missing}"


def test_citation_file_is_valid_cff():
    cff = REPO / "CITATION.cff"
    proc = subprocess.run([CFFCONVERT, "--validate", "-i", str(cff)],
                          capture_output=True, text=True, timeout=60, check=False)  # fmt: skip
    assert proc.returncode == 0, proc.stdout + proc.stderr
    data = yaml.safe_load(cff.read_text())
    assert data["version"] == __version__
    (paper,) = data["references"]
    assert paper["doi"] == "10.1016/j.jsv.2009.03.021" and paper["year"] == 2009


def test_cff_validator_rejects_a_broken_file(tmp_path):
    # the validator really checks: an unknown license identifier is refused
    data = yaml.safe_load((REPO / "CITATION.cff").read_text())
    data["license"] = "NOT-A-LICENSE"
    bad = tmp_path / "CITATION.cff"
    bad.write_text(yaml.safe_dump(data, sort_keys=False))
    proc = subprocess.run([CFFCONVERT, "--validate", "-i", str(bad)],
                          capture_output=True, text=True, timeout=60, check=False)  # fmt: skip
    assert proc.returncode != 0
