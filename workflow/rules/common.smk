import re

from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from ite.settings import ConfigError, Settings

validate(config, schema="../schemas/config.schema.yaml")

# Checks the schema cannot express (a timestep must divide 10 ms, ...) run
# here too, so that a bad value stops the workflow before any job starts.
try:
    Settings.from_mapping(config, strict=True)
except ConfigError as error:
    raise WorkflowError(f"invalid config: {error}") from None

if sorted(config["variants"]) != ["modified", "original"]:
    raise ValueError(
        "config key variants must list both original and modified: "
        "the statistics, verdict and Figures 3-7 compare the two"
    )
for _damage in config["figures"]["paths"]:
    if _damage not in config["damages"]:
        raise ValueError(
            f"config key figures.paths names {_damage!r}, which is not in damages "
            f"{config['damages']}"
        )

VARIANTS = list(config["variants"])
DAMAGES = list(config["damages"])
SEEDS = list(range(config["seeds"]))
BASELINES = list(config["baselines"])
PATH_FIGURES = {
    number: damage for number, damage in zip((3, 4), config["figures"]["paths"])
}
FIGURE_FORMATS = ["png", "pdf"]


wildcard_constraints:
    variant="original|modified",
    method="none|map-best|random-map",
    damage="[a-z0-9,=.+-]+",
    seed=r"\d+",
    ext="png|pdf",


def settings_params(*sections):
    """The config sections a job reads, passed as params so a change reruns it."""
    return {section: config[section] for section in sections}


def map_params():
    """What a map depends on: the checkpoint interval is left out, as it changes no map."""
    sections = settings_params("simulation", "fitness", "map_elites")
    sections["map_elites"] = {
        k: v for k, v in sections["map_elites"].items() if k != "checkpoint_every"
    }
    return sections


def damage_tag(damage):
    """A damage name as it appears in a figure file name (leg-1 -> leg1)."""
    return re.sub(r"[^a-z0-9]+", "", damage)


def adaptation_results():
    return expand(
        "results/adaptation/{variant}/{damage}/seed{seed}.json",
        variant=VARIANTS,
        damage=DAMAGES,
        seed=SEEDS,
    )


def baseline_results():
    return expand(
        "results/baselines/{method}/{variant}/{damage}/seed{seed}.json",
        method=BASELINES,
        variant=VARIANTS,
        damage=DAMAGES,
        seed=SEEDS,
    )


def figure_names():
    names = ["fig1_robot", "fig2_map"]
    names += [f"fig{n}_paths_{damage_tag(d)}" for n, d in PATH_FIGURES.items()]
    names += ["fig5_iterations", "fig6_distance", "fig7_variance", "figS1_map_progress"]
    if BASELINES:
        names.append("figS2_baselines")
    return names


def final_targets():
    targets = [
        "results/summary.csv",
        "results/statistics.csv",
        "results/verdict.md",
    ]
    if BASELINES:
        targets.append("results/baselines.csv")
    targets += expand(
        "results/figures/{name}.{ext}", name=figure_names(), ext=FIGURE_FORMATS
    )
    return targets
