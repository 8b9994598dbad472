"""The README's commands are what CI runs."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    return re.findall(r"```bash\n(.+?)\n```", text, flags=re.S)


def test_readme_opens_with_the_main_and_the_test_command():
    main, tests = readme_commands()[:2]
    assert main.startswith("python3 -m venv .venv") and "pip install" in main
    assert tests.startswith("python3 -m venv .venv") and "pytest" in tests


def test_ci_runs_exactly_the_readme_test_command():
    tests = readme_commands()[1]
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert tests in ci
    # Alone in a subshell: under set -e a failed install or ruff inside the && list would
    # otherwise be ignored, and CI would go on without running the tests.
    at = ci.index(tests)
    assert (ci[at - 1], ci[at + 1]) == ("(", ")")


def test_the_licence_and_the_citation_name_the_project_and_the_paper():
    import yaml

    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
    assert 'license = { text = "MIT" }' in (ROOT / "pyproject.toml").read_text()
    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert citation["cff-version"] == "1.2.0" and citation["license"] == "MIT"
    # The file cites the project itself; the paper is a reference, not a replacement for it.
    assert citation["type"] == "software" and "preferred-citation" not in citation
    (paper,) = [ref for ref in citation["references"] if ref["type"] == "article"]
    assert paper["doi"] == "10.4172/2229-371X.13.1.005" and str(paper["date-published"]) == "2022-01-17"
    assert [a["family-names"] for a in paper["authors"]] == ["Albadin", "Albitar", "Jafar"]
    readme = (ROOT / "README.md").read_text()
    assert "10.4172/2229-371X.13.1.005" in readme and "CITATION.cff" in readme


def test_the_workflow_catalog_file_has_the_standardized_usage_keys():
    import yaml

    usage = yaml.safe_load((ROOT / ".snakemake-workflow-catalog.yml").read_text())["usage"]
    assert set(usage) == {"mandatory-flags", "software-stack-deployment", "report"}
    assert set(usage["mandatory-flags"]) == {"desc", "flags"} and usage["report"] is True
    assert set(usage["software-stack-deployment"]) == {"conda", "apptainer", "apptainer+conda"}
    assert (ROOT / "config" / "README.md").exists() and (ROOT / "workflow" / "envs" / "ite.yaml").exists()


def test_the_readme_stays_short_and_links_what_moved_out():
    readme = (ROOT / "README.md").read_text()
    # About 200 lines: the finding, the commands and the results; the rest lives on pages it links.
    assert len(readme.splitlines()) <= 200
    for page in ("docs/usage.md#what-the-workflow-writes", "docs/statistics.md", "docs/performance.md"):
        assert f"]({page})" in readme, page
