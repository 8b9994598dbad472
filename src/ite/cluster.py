"""Whether a cluster's jobs fit its nodes: Slurm asked with ``sinfo``, requests compared with its nodes.

A Slurm job that asks for more CPUs than any node of its partition has stays
pending (reason ``PartitionConfig`` or ``Resources``) and Snakemake waits on
it without a word. :func:`unfit_requests` finds such requests before any job
is submitted, and :func:`unfit_message` says what to change.
"""

from __future__ import annotations

import re
import subprocess
from collections.abc import Mapping
from dataclasses import dataclass


class ClusterError(RuntimeError):
    """Slurm could not be asked, or answered something this module cannot read."""


@dataclass(frozen=True)
class Partition:
    """A Slurm partition: its name, whether it is the default, and its largest node's CPUs."""

    name: str
    default: bool
    cpus: int


def parse_sinfo(text: str) -> list[Partition]:
    """Partitions from ``sinfo -h -o "%P %c"`` (one line per partition and node group).

    ``%P`` ends with ``*`` for the default partition; ``%c`` is the CPUs per
    node, ``N+`` where the group's nodes differ (N is then the smallest, so
    the largest is read from ``%c`` lines of other groups or stays N: a
    lower bound, never an overstatement).
    """
    largest: dict[str, Partition] = {}
    for line in text.splitlines():
        fields = line.split()
        if len(fields) != 2:
            continue
        name, cpus = fields
        match = re.fullmatch(r"(\d+)\+?", cpus)
        if not match:
            raise ClusterError(f"sinfo gave CPUs {cpus!r} for partition {name!r}, not a number")
        default = name.endswith("*")
        name = name.rstrip("*")
        seen = largest.get(name)
        count = int(match[1])
        if seen is None or count > seen.cpus:
            largest[name] = Partition(name, default or (seen.default if seen else False), count)
    return list(largest.values())


def partitions(sinfo: str = "sinfo") -> list[Partition]:
    """The cluster's partitions, asked of Slurm."""
    try:
        result = subprocess.run([sinfo, "-h", "-o", "%P %c"], capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as error:
        raise ClusterError(f"cannot ask Slurm for its nodes ({sinfo}): {error}") from None
    if result.returncode != 0:
        raise ClusterError(f"sinfo failed: {result.stderr.strip() or result.returncode}")
    found = parse_sinfo(result.stdout)
    if not found:
        raise ClusterError("sinfo lists no partition")
    return found


def partition_for(found: list[Partition], name: str | None) -> Partition:
    """The partition jobs go to: ``name``, or Slurm's default where none is named."""
    if name:
        for partition in found:
            if partition.name == name:
                return partition
        raise ClusterError(f"Slurm has no partition {name!r}; it has {', '.join(p.name for p in found)}")
    defaults = [p for p in found if p.default]
    if defaults:
        return defaults[0]
    # No default partition: a job must name one; the largest node anywhere is the best guess.
    return max(found, key=lambda p: p.cpus)


def unfit_requests(threads: Mapping[str, int], partition: Partition) -> dict[str, int]:
    """The rules (name -> threads) whose jobs ask for more CPUs than the partition's largest node has."""
    return {rule: count for rule, count in threads.items() if count > partition.cpus}


def unfit_message(unfit: Mapping[str, int], partition: Partition) -> str:
    """One message naming each rule, its request, the largest node, and the option that fixes it."""
    rules = ", ".join(f"{rule} asks for {count} threads" for rule, count in sorted(unfit.items()))
    fixes = " ".join(f"{rule}={partition.cpus}" for rule in sorted(unfit))
    return (
        f"no job was submitted: {rules}, but the largest node of Slurm partition {partition.name!r} has "
        f"{partition.cpus} CPUs, so such a job would stay pending for ever. Fix: "
        f"--set-threads {fixes} (or set-threads in a profile of your own, docs/cluster.md)"
    )
