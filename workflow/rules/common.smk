import math
import re
import shutil

from snakemake.exceptions import WorkflowError
from snakemake_interface_executor_plugins.settings import ExecMode
from snakemake.utils import validate

from ite import cluster as ite_cluster
from ite.qd import maps as ite_maps
from ite.figures import rendering as ite_rendering
from ite.qd import shipped as ite_shipped
from ite.study import design as ite_study
from ite.study import sources as ite_sources
from ite.study import sweep as ite_sweep
from ite.settings import ConfigError, read_config
from ite.sim.simulation import BackendUnavailable, check_backend

validate(config, schema="../schemas/config.schema.yaml")

# scenarios_only runs some of the config's scenarios alone: the rest are left out here,
# before anything reads them, and the study-wide tables say which they hold.
try:
    SCENARIOS_OF_CONFIG = list(config["scenarios"])
    config["scenarios"] = ite_study.only_scenarios(config)
except ConfigError as error:
    raise WorkflowError(f"invalid config: {error}") from None

# Scenarios are checked on their own and without defaults: filling them would
# silently replace the base's values that a scenario does not set.
for _name, _overrides in config["scenarios"].items():
    if isinstance(_overrides, dict) and "variants" in _overrides:
        raise WorkflowError(
            f"invalid config: scenario {_name!r} changes variants; every scenario compares "
            "the base's variants (original and modified), so variants belongs to the base only"
        )
    try:
        validate(
            _overrides or {},
            schema="../schemas/scenario.schema.yaml",
            set_default=False,
        )
    except WorkflowError as error:
        raise WorkflowError(f"invalid config: scenario {_name!r}: {error}") from None

# YAML keeps the last of two equal keys; a scenario defined twice in one file
# is an error, not a silent choice.
for _file in workflow.configfiles:
    try:
        read_config(_file)
    except ConfigError as error:
        raise WorkflowError(f"invalid config: {error}") from None

# Checks the schema cannot express (a timestep must divide 10 ms, a damage
# name must parse, ...) run here for the base and every scenario, so that a
# bad value stops the workflow before any job starts.
try:
    PLAN = ite_study.plan(config)
except ConfigError as error:
    raise WorkflowError(f"invalid config: {error}") from None

# The scenarios that are points of eq 7's penalty-weight sweep (fitness changed, nothing else).
SWEEP_POINTS = ite_sweep.points_frame(ite_sweep.penalty_points(PLAN)).to_dict("records")
# Beside a study of dedicated maps, the same sweep from maps extracted from Pareto maps (pareto_sweep.csv).
PARETO_POINTS = (
    ite_sweep.points_frame(ite_sweep.penalty_points(PLAN, source="pareto")).to_dict(
        "records"
    )
    if ite_study.map_source(PLAN.base_config) == "dedicated"
    else []
)
# The maps of one fitness each, which the study-wide tables and Figure S3 read: a Pareto map
# (maps: {source: pareto}) holds every fitness at once and is read through the maps extracted from it.
FITNESS_MAPS = {
    name: spec for name, spec in PLAN.maps.items() if spec.variant != "pareto"
}
# Those MAP-Elites built for their fitness, which Figure S3 compares (not those extracted).
DEDICATED_MAPS = {
    name: spec for name, spec in FITNESS_MAPS.items() if spec.source is None
}
# The scenarios whose maps come from Pareto maps, each with its dedicated twin (sources.csv).
SOURCE_PAIRS = ite_sources.source_pairs(PLAN)
# Those of them that check the method beside a study of dedicated maps: a Holm family of their own.
PARETO_CHECKS = ite_sources.check_scenarios(PLAN)
# Each extracted map beside the dedicated map it stands in for (map_sources.csv, Figure S6).
MAP_SOURCE_PAIRS = ite_sources.map_pairs(PLAN, SOURCE_PAIRS)

if sorted(config["variants"]) != ["modified", "original"]:
    raise WorkflowError(
        "config key variants must list both original and modified: "
        "the statistics, verdict and Figures 3-7 compare the two"
    )
for _damage in config["figures"]["paths"]:
    if not PLAN.scenarios and _damage not in config["damages"]:
        raise WorkflowError(
            f"config key figures.paths names {_damage!r}, which is not in damages "
            f"{config['damages']}"
        )

# The videos (base study only) replay walks on MuJoCo's C library.
_backend = PLAN.studies[0].settings.simulation.backend
if not PLAN.scenarios and config["figures"]["render"] and _backend != "mujoco":
    raise WorkflowError(
        "figures.render is true, but the videos replay walks on MuJoCo's C library and "
        f"simulation.backend is {_backend!r}: set figures.render: false, or build with "
        "the mujoco backend"
    )

# A backend whose packages are missing would fail every job that simulates.
for _study in PLAN.studies:
    try:
        check_backend(_study.settings.simulation.backend)
    except BackendUnavailable as error:
        raise WorkflowError(f"invalid config ({_study.label}): {error}") from None

# A map of an older file format would be rebuilt by no rule and read by
# every job: say how to upgrade it before anything runs.
for _spec in PLAN.maps.values():
    _format = ite_maps.map_format(_spec.path)
    if _spec.identity.is_pareto:
        continue
    if os.path.exists(_spec.path) and _format != ite_maps.FORMAT_VERSION:
        raise WorkflowError(
            f"{_spec.path} has map format {_format}, not {ite_maps.FORMAT_VERSION}: "
            f"{ite_maps.upgrade_advice(_spec.path)}"
        )

# Map-level intervals need two maps per variant at least; with scenarios the
# study's verdict is the map-level one.
if PLAN.scenarios:
    for _study in PLAN.studies:
        if len(_study.map_seeds) < 2:
            raise WorkflowError(
                f"invalid config: scenario {_study.name!r} has map_seeds "
                f"{len(_study.map_seeds)}, but statistics.map_interval "
                f"{config['statistics']['map_interval']} needs at least 2 maps per variant "
                "(the map is the unit of the robustness verdict): set map_seeds >= 2"
            )


# The repository this workflow is part of: two levels above this rule file,
# which is where it is whether the workflow runs here or as another
# project's module (workflow.basedir is then the other project's folder).
WORKFLOW_ROOT = os.path.abspath(os.path.join(str(workflow.current_basedir), "..", ".."))


def shipped_folder():
    """The shipped-map folder; a relative one lies in the workflow's own repository."""
    folder = config["shipped_maps"]["folder"]
    return folder if os.path.isabs(folder) else os.path.join(WORKFLOW_ROOT, folder)


# Map name -> the shipped map that restores it. Where Snakemake was started,
# every one is checked now: a damaged or mismatched archive stops the run
# before any job, and is never used (a cluster job re-reads this file and
# its restore job checks its own map again).
SHIPPED = {}
if config["shipped_maps"]["restore"]:
    try:
        _entries = ite_shipped.read_manifest(shipped_folder())
        for _name, _spec in PLAN.maps.items():
            _entry = ite_shipped.find(_entries, _spec.identity)
            if _entry is None:
                continue
            if workflow.exec_mode == ExecMode.DEFAULT:
                ite_shipped.verify(shipped_folder(), _entry)
            SHIPPED[_name] = _entry
    except ite_maps.MapError as error:
        raise WorkflowError(
            f"{error}; or set shipped_maps.restore: false to build every map"
        ) from None

# Maps extracted from a Pareto map (maps: {source: pareto}) that no shipped map restores.
EXTRACTED = {
    name: spec
    for name, spec in PLAN.maps.items()
    if spec.source is not None and name not in SHIPPED
}

# With shipped_maps.build false, every map must be shipped or built already: a
# map seed beyond what maps/ holds stops the run now, naming the studies.
if not config["shipped_maps"]["build"]:
    _missing = ite_study.unavailable_maps(
        PLAN, set(SHIPPED), lambda spec: os.path.exists(spec.path)
    )
    if _missing:
        raise WorkflowError(
            f"invalid config: shipped_maps.build is false, but {_missing}; ship those maps, "
            "lower map_seeds, or set shipped_maps.build: true"
        )


if not PLAN.scenarios:
    if config["figures"]["video_seed"] >= config["seeds"]:
        raise WorkflowError(
            f"config key figures.video_seed is {config['figures']['video_seed']}, but the "
            f"seeds run are 0..{config['seeds'] - 1} (seeds: {config['seeds']})"
        )
    if config["figures"]["render"] and workflow.exec_mode == ExecMode.DEFAULT:
        # Figure 1 and the videos need an offscreen renderer: find out now,
        # before any map is built, not after an hour. Only where Snakemake
        # was started: a cluster job re-reads this file on its node, where
        # it renders nothing (the figures and videos are local rules).
        try:
            ite_rendering.check_rendering()
        except ite_rendering.RenderingError as error:
            raise WorkflowError(
                f"figures.render is true, but {error}; or set figures.render: false"
            ) from None


onstart:
    # The Slurm executor submits its first job only after the DAG is built;
    # without Slurm's commands it would fail job by job. Say it once, first.
    _plugin = workflow.executor_plugin
    if _plugin is not None and _plugin.name == "slurm":
        _missing = [
            tool
            for tool in ("sbatch", "squeue", "scancel")
            if shutil.which(tool) is None
        ]
        if _missing:
            _verb = "is" if len(_missing) == 1 else "are"
            raise WorkflowError(
                f"the slurm executor needs Slurm's commands, and {', '.join(_missing)} "
                f"{_verb} not on PATH: run on a Slurm login node, or drop "
                "--workflow-profile workflow/profiles/slurm to run here"
            )
        # A job asking for more CPUs than any node of its partition has would
        # stay pending without a word: compare every request with Slurm's nodes.
        _requests = {}
        for _job in workflow.dag.needrun_jobs():
            if _job.is_local:
                continue
            _partition = _job.resources.get("slurm_partition") or None
            _rules = _requests.setdefault(_partition, {})
            _rules[_job.rule.name] = max(
                _rules.get(_job.rule.name, 0), _job.threads
            )
        try:
            _found = ite_cluster.partitions()
            for _name, _threads in _requests.items():
                _partition = ite_cluster.partition_for(_found, _name)
                _unfit = ite_cluster.unfit_requests(_threads, _partition)
                if _unfit:
                    raise WorkflowError(
                        ite_cluster.unfit_message(_unfit, _partition)
                    )
        except ite_cluster.ClusterError as error:
            raise WorkflowError(
                f"{error}; the run stopped before submitting any job"
            ) from None


VARIANTS = list(config["variants"])
BASELINES = list(config["baselines"])
FIGURE_FORMATS = ["png", "pdf"]
BASE = None if PLAN.scenarios else PLAN.studies[0]
PATH_FIGURES = (
    {}
    if BASE is None
    else {number: damage for number, damage in zip((3, 4), config["figures"]["paths"])}
)
RENDER = BASE is not None and config["figures"]["render"]


wildcard_constraints:
    study=r"results(/scenarios/[a-z0-9][a-z0-9.-]*)?",
    replicate=r"(map-seed[0-9]+/)?",
    suffix=r"(-seed[0-9]+-[0-9a-f]{16})?",
    variant="original|modified",
    method="none|map-best|random-map",
    damage="[a-z0-9,=.+-]+",
    ext="png|pdf",


# --- cluster resources -------------------------------------------------------
# A job's runtime and memory, as a scheduler needs them, from its size and the
# rates measured on the project's 2-core machine (docs/performance.md):
# the evaluator makes 157 evaluations/s per core on 2 threads
# (benchmarks/throughput.py); a map job peaked at 410 MiB; an experiment on a
# paper-scale map takes under 0.5 s. The margins are wide: a job that runs out
# of time or memory is retried with both scaled by the attempt.
EVALUATIONS_PER_CORE_S = 150
THREAD_EFFICIENCY = 0.75  # assumed beyond the 2 threads measured (0.94 there)
EXPERIMENT_S = 2.0
JOB_START_S = 60
MIN_RUNTIME_MIN = 10
MAX_MEM_MB = 8000  # well within any cluster node


def _minutes(seconds, attempt):
    return max(MIN_RUNTIME_MIN, math.ceil(2 * seconds * attempt / 60))


def map_runtime(wildcards, threads, attempt):
    evaluations = map_spec(wildcards).sections["map_elites"]["evaluations"]
    rate = (
        EVALUATIONS_PER_CORE_S * threads * (THREAD_EFFICIENCY if threads > 2 else 0.9)
    )
    return _minutes(JOB_START_S + evaluations / rate, attempt)


def map_mem_mb(wildcards, threads, attempt):
    return min(MAX_MEM_MB, (800 + 20 * threads) * attempt)


def experiments_runtime(wildcards, attempt):
    study = study_of(wildcards)
    return _minutes(
        JOB_START_S + EXPERIMENT_S * len(study.damages) * len(study.seeds), attempt
    )


def experiments_mem_mb(wildcards, attempt):
    return min(MAX_MEM_MB, 1000 * attempt)


def damage_tag(damage):
    """A damage name as it appears in a figure file name (leg-1 -> leg1)."""
    return re.sub(r"[^a-z0-9]+", "", damage)


# The figure rules' tags: one per damage of figures.paths, none matching another file.
DAMAGE_TAG_PATTERN = "|".join(damage_tag(d) for d in PATH_FIGURES.values()) or "(?!)"


def path_figure_damage(wildcards):
    """The damage whose paths Figure {number} shows, checked against the file's tag."""
    damage = PATH_FIGURES[int(wildcards.number)]
    if damage_tag(damage) != wildcards.tag:
        raise WorkflowError(
            f"fig{wildcards.number}_paths_{wildcards.tag} is no figure of this config: "
            f"Figure {wildcards.number} shows {damage} (fig{wildcards.number}_paths_{damage_tag(damage)})"
        )
    return damage


def map_spec(wildcards):
    """The map of a build_map job."""
    return PLAN.maps[f"{wildcards.variant}{wildcards.suffix}"]


def pareto_files(wildcards):
    """The Pareto map (and its build log) an extract_map job takes its map from."""
    source = PLAN.maps[PLAN.maps[wildcards.extracted].source]
    return {"pareto": source.path, "log": f"{source.directory}/log.csv"}


def shipped_files(wildcards):
    """The two archives of a restore_map job's shipped map."""
    entry = SHIPPED[wildcards.shipped]
    return {
        "map": os.path.join(shipped_folder(), entry.map_archive),
        "log": os.path.join(shipped_folder(), entry.log_archive),
    }


def study_of(wildcards):
    return PLAN.study(wildcards.study)


def replicate_seed(study, replicate):
    """The map seed of a replicate path part ('' is the study's first)."""
    return int(replicate[len("map-seed") : -1]) if replicate else study.map_seeds[0]


def experiment_map(wildcards):
    """The map file an adaptation or baseline job adapts with."""
    study = study_of(wildcards)
    seed = replicate_seed(study, wildcards.replicate)
    return PLAN.maps[study.maps[(wildcards.variant, seed)]].path


def first_maps(name):
    """A file of each variant's first-replicate map of the (first) study: Figures 2 and S1."""
    study = PLAN.studies[0]
    return [
        f"{PLAN.maps[study.maps[(variant, study.map_seeds[0])]].directory}/{name}"
        for variant in VARIANTS
    ]


def adaptation_dirs(study, seeds=None):
    return [
        study.adaptation_dir(variant, seed)
        for variant in VARIANTS
        for seed in (seeds or study.map_seeds)
    ]


def baseline_dirs(study):
    return [
        study.baseline_dir(method, variant, seed)
        for method in BASELINES
        for variant in VARIANTS
        for seed in study.map_seeds
    ]


def arm_labels(study, directories):
    """Each job directory's arm and replicate key, which the summary gives its results."""
    labels = {}
    for directory in directories:
        for variant in VARIANTS:
            for seed in study.map_seeds:
                if directory in (
                    study.adaptation_dir(variant, seed),
                    *(study.baseline_dir(m, variant, seed) for m in BASELINES),
                ):
                    labels[directory] = {"variant": variant, "map_seed": seed}
    return labels


def result_files(study, directories):
    """Every experiment file inside a study's job directories, in a fixed order."""
    return [path for directory in directories for path in study.result_files(directory)]


def by_damage_figures(study):
    return expand(
        f"{study.root}/figures/{{name}}.{{ext}}",
        name=["fig5_iterations", "fig6_distance", "fig7_variance"],
        ext=FIGURE_FORMATS,
    )


VIDEO_TAGS = {damage_tag(d): d for d in PATH_FIGURES.values()} if RENDER else {}


def base_figure_names():
    names = ["fig1_robot", "fig2_map"]
    names += [f"fig{n}_paths_{damage_tag(d)}" for n, d in PATH_FIGURES.items()]
    names += ["figS1_map_progress"]
    if BASELINES:
        names.append("figS2_baselines")
    return names


def study_targets(study):
    targets = [
        f"{study.root}/{name}"
        for name in ("summary.csv", "statistics.csv", "verdict.md")
    ]
    if BASELINES:
        targets.append(f"{study.root}/baselines.csv")
    return targets + by_damage_figures(study)


def final_targets():
    targets = []
    for study in PLAN.studies:
        targets += study_targets(study)
    if PLAN.scenarios:
        targets += expand(
            "results/robustness/{name}",
            name=[
                "claims.csv",
                "replicates.csv",
                "maps.csv",
                "verdict.md",
                "sweep.csv",
                "lambda_star.csv",
                "zero_dose.csv",
                "sources.csv",
                "pareto_sweep.csv",
            ],
        )
        figures = ["figS3_map_measures", "figS4_robustness"]
        if SWEEP_POINTS:
            figures.append("figS5_sweep")
        if MAP_SOURCE_PAIRS:
            targets.append("results/robustness/map_sources.csv")
            figures.append("figS6_sources")
        targets += expand(
            "results/figures/{name}.{ext}", name=figures, ext=FIGURE_FORMATS
        )
    else:
        targets += expand(
            "results/figures/{name}.{ext}", name=base_figure_names(), ext=FIGURE_FORMATS
        )
    if RENDER:
        targets += expand(
            "results/videos/{name}.{ext}",
            name=[*VIDEO_TAGS, "intact_tripod"],
            ext=["mp4", "html"],
        )
    return targets
