"""The command transcripts in README.md and the guides are what the commands
print now.

A ```text block is checked against a command when an HTML comment right
before it names one (``<!-- transcript: CMD -->``, or ``<!-- transcript from
"PREFIX": CMD -->`` to check the block from its line starting with PREFIX),
or when the fenced block just before it holds a single ``contactst query``,
``contactst fit`` or ``contactst solve`` line.  The command runs in a
scratch directory in which ``data/`` is the repository's, and every line of
the block must appear in its output, in order (whitespace collapsed).  Lines
that say how long something took (``wall``), the table's path (``source:``)
and elisions (``...``) are not compared.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FILES = ("README.md", "docs/guide.md", "docs/fitting.md")
FENCE = re.compile(r"^(\s*)```(\w*)\s*$")
MARK = re.compile(r'<!--\s*transcript(?:\s+from\s+"([^"]*)")?:\s*(.*?)\s*-->')
SHOWN = re.compile(r"^contactst (query|fit|solve)\b")


def _transcripts(path: Path):
    """(line number, command, from-prefix, block lines) of each checked block."""
    lines = path.read_text().splitlines()
    i, mark, previous = 0, None, None
    while i < len(lines):
        m = MARK.search(lines[i])
        if m:
            mark = (m.group(2), m.group(1))
        f = FENCE.match(lines[i])
        if not f:
            i += 1
            continue
        indent, lang = f.group(1), f.group(2)
        j = i + 1
        while not (FENCE.match(lines[j]) and lines[j].startswith(indent + "```")):
            j += 1
        body = [line[len(indent):] for line in lines[i + 1:j]]
        if lang == "text":
            if mark is not None:
                yield i + 1, mark[0], mark[1], body
            elif previous and len(previous) == 1 and SHOWN.match(previous[0]):
                yield i + 1, previous[0], None, body
        mark, previous = None, (body if lang == "" else None)
        i = j + 1


def _norm(line: str) -> str:
    return " ".join(line.split())


def _compared(line: str) -> bool:
    s = _norm(line)
    return bool(s) and s != "..." and " wall" not in s and not s.startswith("source:")


CASES = [(f"{name}:{n}", cmd, start, body)
         for name in FILES for n, cmd, start, body in _transcripts(ROOT / name)]


def test_the_transcripts_are_found():
    # README's query, the guide's solve, query and --json, the fit guide's three
    assert len(CASES) >= 7, [c[0] for c in CASES]


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    d = tmp_path_factory.mktemp("transcripts")
    (d / "data").symlink_to(ROOT / "data")
    return d


def _run(command: str, cwd: Path) -> str:
    out = []
    for part in command.split("&&"):
        argv = shlex.split(part)
        if argv[0] == "contactst":
            argv = [sys.executable, "-m", "contactst.cli.main"] + argv[1:]
        elif argv[0] == "python":
            argv = [sys.executable] + argv[1:]
        proc = subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=600)
        assert proc.returncode == 0, f"{part.strip()}: exit {proc.returncode}\n{proc.stderr}"
        out.append(proc.stdout)
    return "".join(out)


@pytest.mark.parametrize("where, command, start, body", CASES, ids=[c[0] for c in CASES])
def test_a_transcript_is_what_its_command_prints(where, command, start, body, scratch):
    if start is not None:
        body = body[next(k for k, line in enumerate(body) if line.startswith(start)):]
    printed = [_norm(line) for line in _run(command, scratch).splitlines()]
    k = 0
    for line in filter(_compared, body):
        want = _norm(line)
        while k < len(printed) and printed[k] != want:
            k += 1
        assert k < len(printed), f"{where}: {command!r} does not print, in this order:\n{line}"
        k += 1
