"""Regenerate docs/results/ and the README's Results section from finished results/.

    python docs/snapshot.py --results results --runs .snakemake/log/A.snakemake.log ...

copies the base study's statistics, verdict and Figures 5-7, the robustness
study's claims and Figures S3 and S4, turns the first video of Figures 3-4's damages
into a small animated GIF, writes docs/results/SNAPSHOT.md (the commit, the
runs with their commands, configs and times, the machine) and rewrites the
block of README.md between the two ``results`` markers from those files.
tests/test_snapshot.py checks that the README's block is what this script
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
START, END = "<!-- results: start (docs/snapshot.py writes this block) -->", "<!-- results: end -->"
FIGURES = ("fig5_iterations", "fig6_distance", "fig7_variance")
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


def _ratio(row) -> str:
    return f"{row['ratio']:.2f} [{row['ci_low']:.2f}, {row['ci_high']:.2f}]"


def results_block(snapshot: Path = SNAPSHOT) -> str:
    """The README's Results section, made from the snapshot's own files only."""
    from ite.analysis import CLAIMS, agrees

    statistics = pd.read_csv(snapshot / "statistics.csv")
    overall = statistics[statistics["damage"] == "all"].set_index("metric")
    scale = (snapshot / "scale.txt").read_text().strip()
    lines = [
        START,
        "## Results",
        "",
        f"From the committed snapshot in [docs/results/](docs/results/SNAPSHOT.md). {scale}",
        "",
        "| claim | the paper: ratio original / modified | this replication: original | modified "
        "| ratio [95 % CI] | p (paired) | agrees |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for claim in CLAIMS:
        row = overall.loc[claim["metric"]]
        interval = {"ratio": row["ratio"], "ci_low": row["ratio_ci_low"], "ci_high": row["ratio_ci_high"]}
        verdict = agrees(claim["metric"], row["ratio_ci_low"], row["ratio_ci_high"])
        lines.append(
            f"| {CLAIM_NAMES[claim['metric']]} | {PAPER_SAYS[claim['metric']]} | "
            f"{row['mean_original']:.4g} | {row['mean_modified']:.4g} | "
            f"{_ratio(interval)} | {row['p_wilcoxon']:.2g} | {'yes' if verdict else 'no'} |"
        )
    lines += ["", "The full verdict, with the paper's words: [verdict.md](docs/results/verdict.md)."]
    claims_path = snapshot / "claims.csv"
    if claims_path.exists():
        claims = pd.read_csv(claims_path)
        robustness_scale = (snapshot / "robustness-scale.txt").read_text().strip()
        lines += [
            "",
            f"**Robustness.** {robustness_scale} Per scenario, whether the two-level interval agrees "
            "with each claim ([claims.csv](docs/results/claims.csv), "
            "[verdict](docs/results/robustness-verdict.md)):",
            "",
            "| scenario | " + " | ".join(CLAIM_NAMES[c["metric"]] for c in CLAIMS) + " |",
            "| --- |" + " --- |" * len(CLAIMS),
        ]
        for scenario, part in claims.groupby("scenario", sort=False):
            part = part.set_index("metric")
            cells = []
            for claim in CLAIMS:
                row = part.loc[claim["metric"]]
                cells.append(f"{'yes' if row['agrees'] else 'no'}, {_ratio(row)}")
            lines.append(f"| {scenario} | " + " | ".join(cells) + " |")
    lines += [""]
    for name in FIGURES:
        lines.append(f"![{name}](docs/results/{name}.png)")
    for name in ROBUSTNESS_FIGURES:
        if (snapshot / f"{name}.png").exists():
            lines.append(f"![{name}](docs/results/{name}.png)")
    gifs = sorted(snapshot.glob("*.gif"))
    if gifs:
        lines += [
            "",
            f"![{gifs[0].stem}](docs/results/{gifs[0].name})",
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
    for name in ("statistics.csv", "verdict.md"):
        shutil.copy(args.results / name, SNAPSHOT / name)
    for name in FIGURES:
        shutil.copy(args.results / "figures" / f"{name}.png", SNAPSHOT / f"{name}.png")
    (SNAPSHOT / "scale.txt").write_text(args.scale.strip() + "\n")
    if (robustness / "robustness" / "claims.csv").exists():
        shutil.copy(robustness / "robustness" / "claims.csv", SNAPSHOT / "claims.csv")
        shutil.copy(robustness / "robustness" / "verdict.md", SNAPSHOT / "robustness-verdict.md")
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
    block = results_block()
    args.readme.write_text(replace_block(args.readme.read_text(), block))
    print(f"wrote {SNAPSHOT} ({len(list(SNAPSHOT.iterdir()))} files) and the results block of {args.readme}")


if __name__ == "__main__":
    main()
