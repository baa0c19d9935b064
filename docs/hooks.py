"""mkdocs hook: the CLI reference from the commands' own help, and included files.

* ``{{ cli_help("query") }}`` becomes a code block with ``contactst query --help``
  (``{{ cli_help("") }}`` the top-level help), so the reference cannot drift from
  the commands.  Typer's plain (non-rich) output, 88 columns wide.
* ``{{ include("CHANGELOG.md") }}`` becomes that file's text (path relative to
  the repository root), its first heading dropped.
* ``{{ run("examples/ex02_query.py") }}`` becomes the script and what it prints,
  run at build time, so the output shown is the output the code gives.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

CLI_HELP = re.compile(r"\{\{\s*cli_help\(\"(?P<cmd>[a-z]*)\"\)\s*\}\}")
INCLUDE = re.compile(r"\{\{\s*include\(\"(?P<path>[^\"]+)\"\)\s*\}\}")
RUN = re.compile(r"\{\{\s*run\(\"(?P<path>[^\"]+)\"\)\s*\}\}")

_RUN = "import sys; from contactst.cli.main import app; app(prog_name='contactst')"


def cli_help(command: str) -> str:
    env = dict(os.environ, TYPER_USE_RICH="0", COLUMNS="88", NO_COLOR="1", TERM="dumb")
    args = [sys.executable, "-c", _RUN] + ([command] if command else []) + ["--help"]
    out = subprocess.run(args, capture_output=True, text=True, env=env, check=True).stdout
    return "```text\n" + out.rstrip() + "\n```"


def include(path: Path) -> str:
    text = path.read_text()
    return re.sub(r"\A# [^\n]*\n+", "", text)


def run(path: Path) -> str:
    out = subprocess.run([sys.executable, str(path)], capture_output=True, text=True,
                         check=True, cwd=path.parent.parent).stdout
    return (f"```python\n{path.read_text().rstrip()}\n```\n\nprints\n\n"
            f"```text\n{out.rstrip()}\n```")


def on_page_markdown(markdown, page, config, files):
    root = Path(config.config_file_path).resolve().parent
    markdown = CLI_HELP.sub(lambda m: cli_help(m["cmd"]), markdown)
    markdown = RUN.sub(lambda m: run(root / m["path"]), markdown)
    return INCLUDE.sub(lambda m: include(root / m["path"]), markdown)
