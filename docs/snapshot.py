"""Regenerate docs/results/ and the README's Results section from finished results/.

    python docs/snapshot.py --results results --runs .snakemake/log/A.snakemake.log ...

copies the base study's per-experiment summaries, statistics, verdict and
Figures 3-7, the robustness study's claims, per-map, per-damage and per-map
quality tables, each scenario's summary and Figures S3 and S4, turns the
first video of Figures 3-4's damages
into a small animated GIF, writes docs/results/SNAPSHOT.md (the commit, the
runs with their commands, configs and times, the machine) and rewrites the
block of README.md between the two ``results`` markers from those files.
tests/system/test_snapshot.py checks that the README's block is what this script
makes of the committed CSVs, and that every file it links exists.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import shutil
import subprocess
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
SNAPSHOT = ROOT / "docs" / "results"
REPORT = ROOT / "docs" / "report.md"
START, END = "<!-- results: start (docs/snapshot.py writes this block) -->", "<!-- results: end -->"
FIGURES = ("fig5_iterations", "fig6_distance", "fig7_variance")
#: The base study's figures that exist only where it ran the baselines.
BASELINE_FIGURES = ("figS2_baselines",)
#: The robustness study's tables copied as they are (claims.csv is copied too).
ROBUSTNESS_TABLES = ("replicates.csv", "damages.csv", "maps.csv")
ROBUSTNESS_FIGURES = ("figS4_robustness", "figS3_map_measures")
CLAIM_NAMES = {
    "lateral_variance": "lateral variance about 4x lower with the modification",
    "iterations": "iterations not significantly affected",
    "max_forward": "farther forward with the modification",
}
#: What the paper reports for each claim, as a ratio original / modified.
PAPER_SAYS = {
    "lateral_variance": "about 4 (the band 3-5)",
    "iterations": "about 1 (no significant change)",
    "max_forward": 'below 1 ("better results")',
}
GIF_WIDTH = 480
GIF_FPS = 10


def _number(value: float) -> str:
    # Two decimals near 1, three significant digits for the millimetre reading's tens.
    return f"{value:.2f}" if abs(value) < 10 else f"{value:.3g}"


def _ratio(ratio: float, low: float, high: float) -> str:
    return f"{_number(ratio)} [{_number(low)}, {_number(high)}]"


def base_rows(snapshot: Path) -> list[str]:
    """The base study's table: one map per fitness, so every interval is conditional on it."""
    from ite.study.claims import assess, conflict_note

    statistics = pd.read_csv(snapshot / "statistics.csv")
    summary = pd.read_csv(snapshot / "summary.csv")
    rows = []
    for assessment in assess(summary, statistics):
        note = conflict_note(assessment, 0.05)
        word = "yes" if assessment.agrees else "no"
        rows.append(
            f"| {CLAIM_NAMES[assessment.metric]} | {PAPER_SAYS[assessment.metric]} | "
            f"{assessment.mean_original:.4g} | {assessment.mean_modified:.4g} | "
            f"{_ratio(assessment.pooled_ratio, assessment.within_low, assessment.within_high)} | "
            f"{assessment.p_experiments:.2g} | {word}{f' ({note})' if note else ''} |"
        )
    return rows


def results_block(snapshot: Path = SNAPSHOT, links: str = "docs/results") -> str:
    """The README's Results section, made from the snapshot's own files only.

    ``links`` is the snapshot folder as the page that holds the block sees it
    (``results`` from docs/report.md).
    """
    from ite.study.analysis import CLAIMS
    from ite.study.robustness import row_note

    scale = (snapshot / "scale.txt").read_text().strip()
    lines = [START, "## Results", ""]
    claims_path = snapshot / "claims.csv"
    if claims_path.exists():
        claims = pd.read_csv(claims_path)
        robustness_scale = (snapshot / "robustness-scale.txt").read_text().strip()
        lines += [
            f"**The map as the unit.** {robustness_scale} Per scenario, the map-level ratio "
            "original / modified with its 95 % interval (a t interval on the per-map log ratios), "
            f"and whether that interval agrees with each claim ([claims.csv]({links}/claims.csv), "
            f"[verdict]({links}/robustness-verdict.md)):",
            "",
            "| scenario | maps per fitness | " + " | ".join(CLAIM_NAMES[c["metric"]] for c in CLAIMS) + " |",
            "| --- | --- |" + " --- |" * len(CLAIMS),
        ]
        for scenario, part in claims.groupby("scenario", sort=False):
            part = part.set_index("metric", drop=False)
            cells = []
            for claim in CLAIMS:
                row = part.loc[claim["metric"]]
                note = row_note(row)
                interval = _ratio(row["ratio"], row["ci_low"], row["ci_high"])
                cells.append(
                    f"{'yes' if row['agrees'] else 'no'}, {interval}" + (f" ({note})" if note else "")
                )
            lines.append(f"| {scenario} | {int(part['n_maps'].iloc[0])} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += [
        f"**One map per fitness.** From the committed snapshot in [docs/results/]({links}/SNAPSHOT.md). "
        f"{scale} With one map per fitness no map-level interval exists: each interval below is "
        "conditional on these two maps (experiments resampled within each damage) and says nothing "
        "of another map seed.",
        "",
        "| claim | the paper: ratio original / modified | this replication: original | modified "
        "| ratio of means [95 % CI, conditional on the maps] | p (paired) | agrees, conditional on one map |",
        "| --- | --- | --- | --- | --- | --- | --- |",
        *base_rows(snapshot),
        "",
        "The full verdict, with the paper's words, per damage and leaving one damage out: "
        f"[verdict.md]({links}/verdict.md); every experiment: [summary.csv]({links}/summary.csv).",
        "",
    ]
    for name in sorted(p.stem for p in snapshot.glob("fig[34]_paths_*.png")):
        lines.append(f"![{name}]({links}/{name}.png)")
    for name in FIGURES:
        lines.append(f"![{name}]({links}/{name}.png)")
    for name in BASELINE_FIGURES + ROBUSTNESS_FIGURES:
        if (snapshot / f"{name}.png").exists():
            lines.append(f"![{name}]({links}/{name}.png)")
    gifs = sorted(snapshot.glob("*.gif"))
    if gifs:
        lines += [
            "",
            f"![{gifs[0].stem}]({links}/{gifs[0].name})",
            "",
            (snapshot / "gif.txt").read_text().strip(),
        ]
    lines.append(END)
    return "\n".join(lines)


def replace_block(readme: str, block: str) -> str:
    """``readme`` with its results block replaced by ``block`` (added after the first section if absent)."""
    pattern = re.compile(re.escape(START) + ".*?" + re.escape(END), flags=re.S)
    if pattern.search(readme):
        return pattern.sub(lambda _: block, readme)
    head, sep, rest = readme.partition("\n## ")
    return f"{head}\n{block}\n{sep}{rest}" if sep else f"{readme}\n{block}\n"


def make_gif(mp4: Path, gif: Path) -> tuple[int, int]:
    """A small GIF of an MP4: every frame of 10 per second, GIF_WIDTH pixels wide. Returns (frames, bytes)."""
    import imageio.v2 as imageio
    from PIL import Image

    reader = imageio.get_reader(mp4, format="FFMPEG")
    fps = reader.get_meta_data()["fps"]
    step = max(1, round(fps / GIF_FPS))
    frames = []
    for index, frame in enumerate(reader):
        if index % step == 0:
            image = Image.fromarray(frame)
            height = round(image.height * GIF_WIDTH / image.width)
            frames.append(image.resize((GIF_WIDTH, height), Image.LANCZOS).quantize(colors=128))
    reader.close()
    frames[0].save(
        gif, save_all=True, append_images=frames[1:], duration=1000 // GIF_FPS, loop=0, optimize=True
    )
    return len(frames), gif.stat().st_size


def run_record(log: Path) -> dict[str, str]:
    """Date, command, config files and elapsed time of one Snakemake run, from its log."""
    text = log.read_text()

    def field(name: str) -> str:
        match = re.search(rf"^\s*{name}:\s*(.+)$", text, flags=re.M)
        return match[1].strip() if match else "n/a"

    return {
        "date": field("Date"),
        "command": field("Command"),
        "configs": field(r"Config file\(s\)"),
        "elapsed": field("Elapsed time"),
        "done": re.findall(r"(\d+ of \d+ steps \(\d+%\) done)", text)[-1:] or ["n/a"],
    }


def machine() -> str:
    lines = Path("/proc/meminfo").read_text().splitlines()
    memory = next((int(line.split()[1]) // 2**20 for line in lines if line.startswith("MemTotal")), 0)
    system = f"{platform.system()} {platform.machine()}"
    return f"{system}, {os.cpu_count()} cores, {memory} GiB, Python {platform.python_version()}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=Path("results"), help="the base study's results/")
    parser.add_argument("--robustness", type=Path, help="results/ of a robustness study (default: --results)")
    parser.add_argument("--runs", type=Path, nargs="*", default=[], help="Snakemake logs of the runs")
    parser.add_argument("--scale", required=True, help="one sentence: the base study's scale")
    parser.add_argument("--robustness-scale", help="one sentence: the robustness study's scale")
    parser.add_argument("--readme", type=Path, default=ROOT / "README.md")
    parser.add_argument(
        "--commit", help="the commit that produced the results (default: this checkout's HEAD)"
    )
    parser.add_argument("--machine", help="the machine the runs were made on (default: this one, described)")
    parser.add_argument("--note", action="append", default=[], help="a line about how the results were made")
    args = parser.parse_args()
    robustness = args.robustness or args.results
    SNAPSHOT.mkdir(parents=True, exist_ok=True)
    for old in SNAPSHOT.iterdir():
        if old.is_file():
            old.unlink()
    for name in ("summary.csv", "baselines.csv", "statistics.csv", "verdict.md"):
        shutil.copy(args.results / name, SNAPSHOT / name)
    for name in FIGURES:
        shutil.copy(args.results / "figures" / f"{name}.png", SNAPSHOT / f"{name}.png")
    for name in BASELINE_FIGURES:
        if (args.results / "figures" / f"{name}.png").exists():
            shutil.copy(args.results / "figures" / f"{name}.png", SNAPSHOT / f"{name}.png")
    for path in (args.results / "figures").glob("fig[34]_paths_*.png"):
        shutil.copy(path, SNAPSHOT / path.name)
    (SNAPSHOT / "scale.txt").write_text(args.scale.strip() + "\n")
    if (robustness / "robustness" / "claims.csv").exists():
        shutil.copy(robustness / "robustness" / "claims.csv", SNAPSHOT / "claims.csv")
        shutil.copy(robustness / "robustness" / "verdict.md", SNAPSHOT / "robustness-verdict.md")
        for name in ROBUSTNESS_TABLES:
            shutil.copy(robustness / "robustness" / name, SNAPSHOT / name)
        scenarios = SNAPSHOT / "scenarios"
        shutil.rmtree(scenarios, ignore_errors=True)
        for summary in sorted((robustness / "scenarios").glob("*/summary.csv")):
            (scenarios / summary.parent.name).mkdir(parents=True)
            shutil.copy(summary, scenarios / summary.parent.name / "summary.csv")
        for name in ROBUSTNESS_FIGURES:
            shutil.copy(robustness / "figures" / f"{name}.png", SNAPSHOT / f"{name}.png")
        (SNAPSHOT / "robustness-scale.txt").write_text((args.robustness_scale or "").strip() + "\n")
    videos = sorted(p for p in (args.results / "videos").glob("*.mp4") if p.stem != "intact_tripod")
    gif_line = "no video"
    if videos:
        frames, size = make_gif(videos[0], SNAPSHOT / f"{videos[0].stem}.gif")
        caption = (args.results / "videos" / f"{videos[0].stem}.html").read_text()
        title = re.search(r"<h3>(.*?)</h3>", caption)
        gif_line = (
            f"*{title[1] if title else videos[0].stem}*: M-BOA's answer with the original map (left) and the "
            f"modified map (right), {frames} frames at {GIF_FPS} per second "
            f"({size / 2**20:.1f} MB; the MP4 is `results/videos/{videos[0].name}`)."
        )
        (SNAPSHOT / "gif.txt").write_text(gif_line + "\n")
    head = subprocess.run(
        ["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True
    ).stdout.strip()
    lines = [
        "# Snapshot of results",
        "",
        f"Results made at commit `{args.commit or head}` on {args.machine or machine()}; this "
        f"snapshot written by `docs/snapshot.py` at commit `{head}`.",
        "",
        f"Base study: {args.scale.strip()}",
    ]
    if args.robustness_scale:
        lines.append(f"Robustness study: {args.robustness_scale.strip()}")
    lines += [f"- {note}" for note in args.note]
    lines += ["", "## The runs", ""]
    for log in args.runs:
        record = run_record(log)
        lines += [
            f"- {record['date']}, {record['elapsed']} ({record['done'][0]}):",
            f"  `{record['command']}`; configs {record['configs']}",
        ]
    lines += ["", "## Files", ""]
    lines += [f"- `{p.name}`" for p in sorted(SNAPSHOT.iterdir()) if p.is_file()]
    (SNAPSHOT / "SNAPSHOT.md").write_text("\n".join(lines) + "\n")
    args.readme.write_text(replace_block(args.readme.read_text(), results_block()))
    REPORT.write_text(replace_block(REPORT.read_text(), results_block(links="results")))
    print(f"wrote {SNAPSHOT} ({len(list(SNAPSHOT.iterdir()))} files) and the results block of {args.readme}")


if __name__ == "__main__":
    main()
