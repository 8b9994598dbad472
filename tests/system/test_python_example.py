"""The example of the README's "Use it from Python" and docs/python.md, run as printed."""

import json
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def readme_example() -> str:
    text = (ROOT / "README.md").read_text()
    section = text.split("\n## Use it from Python\n", 1)[1].split("\n## ", 1)[0]
    (code,) = re.findall(r"```python\n(.+?)```", section, flags=re.S)
    return code


def docs_example() -> tuple[str, str]:
    """The example of docs/python.md and the output it shows."""
    text = (ROOT / "docs" / "python.md").read_text()
    (code,) = re.findall(r"```python\n(.+?)```", text, flags=re.S)
    output = re.search(r"it prints[^\n]*:\n\n```\n(.+?)```", text, flags=re.S).group(1)
    return code, output


def test_the_readme_and_the_docs_show_the_same_example():
    assert readme_example() == docs_example()[0]


def test_the_example_runs_as_printed_and_agrees_with_the_command(tmp_path):
    # From the repository's root, as the docs say: the map's path is relative to it.
    run = subprocess.run(
        [sys.executable, "-c", readme_example()], cwd=ROOT, capture_output=True, text=True, timeout=300
    )
    assert run.returncode == 0, run.stderr[-3000:]
    assert run.stdout == docs_example()[1]

    # The same experiment through `ite adapt` on the same shipped map, its archive read as it is.
    from ite.qd import shipped
    from ite.qd.identity import MapIdentity
    from ite.settings import Settings

    entry = shipped.find(shipped.read_manifest(ROOT / "maps"), MapIdentity.of(Settings(), "modified", 0))
    archive = ROOT / "maps" / entry.map_archive
    out = tmp_path / "leg1-seed3.json"
    command = [sys.executable, "-m", "ite.cli", "adapt", "--map", str(archive), "--damage", "leg-1"]
    subprocess.run([*command, "--seed", "3", "--out", str(out)], check=True, capture_output=True)
    document = json.loads(out.read_text())
    lines = run.stdout.splitlines()
    assert lines[-2] == f"{document['iterations']} trials, stopped by {document['stopped_by']}"
    assert lines[-1] == (
        f"answer: {document['max_forward']:.3f} m forward, "
        f"lateral variance {document['lateral_variance']:.2e} m^2"
    )
    assert len([line for line in lines if line.startswith("trial ")]) == document["iterations"]
