"""Reading Slurm's nodes and finding job requests that cannot fit them (no Slurm needed here)."""

import stat

import pytest

from ite import cluster

SINFO = "debug* 2\nbig 64\nbig 128+\nmixed 8+\n"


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
