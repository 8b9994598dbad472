"""Snakemake job: a video of the base study, as MP4 and as an HTML page that plays it."""

from pathlib import Path

from _job import logged

from ite.adapt.result import AdaptationResult
from ite.figures import video
from ite.settings import Settings
from ite.sim.controller import tripod

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    output, params = snakemake.output, snakemake.params  # noqa: F821
    if "damage" in params.keys():
        clips = []
        for variant, directory in zip(params.variants, snakemake.input.results, strict=True):  # noqa: F821
            path = Path(directory) / params.damage / f"seed{params.seed}.json"
            result = AdaptationResult.read(path)
            clip = video.result_subject(result).clip(video.REPORT_FPS, video.REPORT_SIZE)
            if not video.replays(result, clip):
                raise RuntimeError(f"replaying {path} does not reproduce the walk it measured")
            clips.append(clip)
            print(f"{variant}: {len(clip.frames)} frames of {path}")
        frames = video.side_by_side(*clips)
        left, right = params.variants
        title = f"{params.damage}, seed {params.seed}: {left} (left), {right} (right)"
        caption = (
            f"The answers M-BOA found after {params.damage} on seed {params.seed}'s perturbed robot, "
            f"with the {params.variants[0]} map on the left and the {params.variants[1]} map on the right; "
            "the path so far is traced on the floor beside the dashed straight line x = 0."
        )
    else:
        simulation = Settings.from_mapping(params.settings).simulation
        subject = video.Subject(
            tripod(simulation.layout), "none", None, simulation, None, None, "intact robot, tripod gait"
        )
        frames = subject.clip(video.REPORT_FPS, video.REPORT_SIZE).frames
        title = "The intact robot's tripod gait"
        caption = f"The reference tripod gait on the intact, nominal robot for {simulation.duration:g} s."
    video.write_mp4(frames, output.video, video.REPORT_FPS)
    with open(output.page, "w") as page:
        page.write(video.html_page(output.video, title, caption))
    print(f"wrote {output.video} ({len(frames)} frames) and {output.page}")
