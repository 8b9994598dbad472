"""Reading Slurm's nodes and finding job requests that cannot fit them (no Slurm needed here)."""

import importlib.util
import os
import re
import shlex
import stat

import pytest
import yaml
from conftest import ROOT, SMOKE, snakemake
from snakemake.cli import get_argument_parser

from ite import cluster

SINFO = "debug* 2\nbig 64\nbig 128+\nmixed 8+\n"
REAL_PROFILE = ROOT / "workflow" / "profiles" / "slurm" / "config.yaml"
TEST_PROFILE = ROOT / "tests" / "cluster" / "profile" / "config.yaml"


def test_sinfo_is_read_by_partition_with_its_largest_node():
    found = {p.name: p for p in cluster.parse_sinfo(SINFO)}
    assert found["debug"] == cluster.Partition("debug", True, 2)
    assert found["big"].cpus == 128 and not found["big"].default
    assert found["mixed"].cpus == 8


def test_jobs_go_to_the_named_or_the_default_partition():
    found = cluster.parse_sinfo(SINFO)
    assert cluster.partition_for(found, None).name == "debug"
    assert cluster.partition_for(found, "big").cpus == 128
    with pytest.raises(cluster.ClusterError, match="no partition 'gpu'; it has debug, big, mixed"):
        cluster.partition_for(found, "gpu")
    assert cluster.partition_for(cluster.parse_sinfo("a 4\nb 16\n"), None).name == "b"


def test_an_unfit_request_is_named_with_its_fix():
    partition = cluster.Partition("debug", True, 2)
    unfit = cluster.unfit_requests({"build_map": 32, "adapt": 1}, partition)
    assert unfit == {"build_map": 32}
    message = cluster.unfit_message(unfit, partition)
    assert "build_map asks for 32 threads" in message and "'debug' has 2 CPUs" in message
    assert "--set-threads build_map=2" in message and "no job was submitted" in message


def test_a_request_that_fits_is_left_alone():
    assert cluster.unfit_requests({"build_map": 2}, cluster.Partition("debug", True, 2)) == {}


def test_slurm_is_asked_and_its_failures_said(tmp_path):
    fake = tmp_path / "sinfo"
    fake.write_text("#!/bin/sh\necho 'debug* 4'\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    assert cluster.partitions(str(fake)) == [cluster.Partition("debug", True, 4)]
    fake.write_text(
        "#!/bin/sh\necho 'slurm_load_partitions: Unable to contact slurm controller' >&2\nexit 1\n"
    )
    with pytest.raises(cluster.ClusterError, match="sinfo failed: slurm_load_partitions"):
        cluster.partitions(str(fake))
    with pytest.raises(cluster.ClusterError, match="cannot ask Slurm"):
        cluster.partitions(str(tmp_path / "missing"))
    with pytest.raises(cluster.ClusterError, match="not a number"):
        cluster.parse_sinfo("debug* many\n")


def test_a_default_partition_of_two_node_groups_offers_its_larger_nodes():
    # sinfo gives one line per node group; the default partition's lines all carry the star.
    for text in ("big 64\ndebug* 4\ndebug* 16+\n", "debug* 16\ndebug* 4+\nbig 64\n"):
        found = cluster.parse_sinfo(text)
        default = cluster.partition_for(found, None)
        assert default == cluster.Partition("debug", True, 16), text
        assert cluster.unfit_requests({"build_map": 32, "adapt": 16}, default) == {"build_map": 32}


def suggested_fix(message: str) -> list[str]:
    """The command-line words of the fix an unfit message suggests."""
    match = re.search(r"Fix: (--set-threads .*?) \(or set-threads in a profile", message)
    assert match, message
    return shlex.split(match[1])


def test_two_unfit_rules_are_named_and_the_suggested_fix_parses_with_snakemake():
    partition = cluster.Partition("debug", True, 2)
    requests = {"build_map": 32, "adapt": 4, "baseline": 2, "summarize": 1}
    unfit = cluster.unfit_requests(requests, partition)
    assert unfit == {"build_map": 32, "adapt": 4}
    message = cluster.unfit_message(unfit, partition)
    assert "adapt asks for 4 threads, build_map asks for 32 threads, but" in message
    assert "'debug' has 2 CPUs" in message and "baseline" not in message
    # Snakemake's own parser reads the fix, followed by another option as on a real command line.
    args = get_argument_parser().parse_args([*suggested_fix(message), "--cores", "1"])
    fixed = {rule: resource.value for rule, resource in args.set_threads.items()}
    assert fixed == {"adapt": 2, "build_map": 2}
    assert cluster.unfit_requests({**requests, **fixed}, partition) == {}


def fake_slurm(folder, sinfo: str) -> dict[str, str]:
    """An environment whose Slurm commands are scripts: sinfo prints ``sinfo``, the rest fail."""
    tools = folder / "tools"
    tools.mkdir()
    scripts = {
        "sinfo": f"printf '{sinfo}'\n",
        "sbatch": "exit 1\n",
        "squeue": "exit 1\n",
        "scancel": "exit 1\n",
    }
    for name, body in scripts.items():
        script = tools / name
        script.write_text(f"#!/bin/sh\n{body}")
        script.chmod(script.stat().st_mode | stat.S_IEXEC)
    return {**os.environ, "PATH": f"{tools}{os.pathsep}{os.environ['PATH']}"}


@pytest.mark.skipif(
    importlib.util.find_spec("snakemake_executor_plugin_slurm") is None,
    reason="snakemake-executor-plugin-slurm is not installed (pip install -e '.[slurm]')",
)
def test_a_job_with_its_own_slurm_partition_is_checked_against_that_partition(tmp_path):
    # The default partition's nodes have 2 CPUs, partition big's 64. The map
    # jobs go to big, every other job to the default partition.
    env = fake_slurm(tmp_path, "debug* 2\\nbig 64\\n")

    def run(work, *threads):
        result = snakemake(
            tmp_path / work, "--executor", "slurm", "--jobs", "4", "--configfile", str(SMOKE),
            "--set-resources", "build_map:slurm_partition=big", "--set-threads", *threads,
            check=False, env=env, timeout=300,
        )  # fmt: skip
        return result.returncode, result.stdout + result.stderr

    # 32 threads fit big, not the default partition: only adapt's 4 threads are refused.
    code, said = run("fits", "build_map=32", "adapt=4")
    assert code != 0, said[-3000:]
    refusal = next(line for line in said.splitlines() if "no job was submitted" in line)
    assert "no job was submitted: adapt asks for 4 threads, but" in refusal
    assert "Slurm partition 'debug' has 2 CPUs" in refusal and "build_map" not in refusal
    assert "--set-threads adapt=2 (or" in refusal and "Error in rule" not in said
    # 128 threads do not fit big: refused against big's nodes.
    code, said = run("too-many", "build_map=128")
    assert code != 0, said[-3000:]
    assert "no job was submitted: build_map asks for 128 threads, but" in said, said[-3000:]
    assert "Slurm partition 'big' has 64 CPUs" in said and "--set-threads build_map=64 (or" in said
    assert "Error in rule" not in said and not (tmp_path / "too-many" / "results" / "maps").exists()


def test_the_test_profile_is_the_real_one_sized_for_the_test_slurm():
    # The cluster tests try the real profile's settings through the test
    # profile: it may change only the sizing and add faster polling.
    real, test = (yaml.safe_load(path.read_text()) for path in (REAL_PROFILE, TEST_PROFILE))
    sizing = {"jobs", "set-threads", "retries", "latency-wait"}
    polling = {"slurm-init-seconds-before-status-checks", "seconds-between-status-checks"}
    assert set(test) == set(real) | polling
    assert {key: value for key, value in test.items() if key not in sizing | polling} == {
        key: value for key, value in real.items() if key not in sizing
    }
    assert test["executor"] == "slurm" and set(test["set-threads"]) == set(real["set-threads"])
    # Its map jobs fit the node of tests/cluster/slurm.sh, which has this machine's CPUs.
    node = cluster.Partition("debug", True, len(os.sched_getaffinity(0)))
    assert cluster.unfit_requests(test["set-threads"], node) == {}
