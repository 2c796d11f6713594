"""Streamed composites on a Dask cluster: chunks of faces run as independent tasks on the
workers, which read the face files themselves, and their sums merge here in a tree fixed by
the chunks' order, so that any cluster and any schedule give the same bytes."""

from __future__ import annotations

import math
from collections import deque
from typing import Callable, Dict, List, Optional, Tuple

from .sums import FaceSums, StreamPlan, failure_message, run_faces


class MergeTree:
    """Partial sums merged in a tree fixed by their chunk numbers, whatever order they come in:
    chunk 2i with 2i + 1, then those pairs pairwise, and so on. Sums round differently when
    grouped differently, so this makes the total the same to the bit on any schedule."""

    def __init__(self):
        self._nodes: Dict[Tuple[int, int], FaceSums] = {}  # (level, k) → the sums of chunks k·2^level …

    def add(self, index: int, sums: FaceSums) -> None:
        level = 0
        while (level, index ^ 1) in self._nodes:
            sibling = self._nodes.pop((level, index ^ 1))
            sums = sibling.merge(sums) if index & 1 else sums.merge(sibling)
            index, level = index // 2, level + 1
        self._nodes[(level, index)] = sums

    def total(self) -> FaceSums:
        """Once every chunk is in: what is left (a node per set bit of the count), from the right."""
        nodes = [sums for (level, index), sums in sorted(self._nodes.items(), key=lambda kv: kv[0][1] << kv[0][0])]
        total = nodes.pop()
        while nodes:
            total = nodes.pop().merge(total)
        return total


def default_chunk_size(count: int) -> int:
    """Faces per cluster task: from the number of faces alone, never the cluster's size, since
    the chunks decide how the sums are grouped, and so their rounding."""
    return max(1, min(16, math.ceil(count / 64)))


def run_on_cluster(client, plan: StreamPlan, items: List[tuple], chunk_size: Optional[int],
                    progress: Optional[Callable[[float], None]]) -> FaceSums:
    """Chunks of faces as independent tasks, two per worker in flight. Their sums come back here
    and merge in a MergeTree, so that the composite's bytes depend neither on the cluster nor
    on which task ends first, and a lost worker costs only the chunks it was running (Dask
    runs them again)."""
    from distributed import as_completed

    workers = max(1, len(client.scheduler_info().get("workers", {})))
    size = chunk_size or default_chunk_size(len(items))
    chunks = deque(enumerate(items[k:k + size] for k in range(0, len(items), size)))
    in_flight = as_completed()
    chunk_of: Dict[str, tuple] = {}  # key → (chunk number, face names)

    def submit() -> None:
        if chunks:
            k, chunk = chunks.popleft()
            fut = client.submit(run_faces, plan, chunk, key=f"coremorph-faces-{plan.token}-{k}")
            chunk_of[fut.key] = (k, [name for _, _, _, name in chunk])
            in_flight.add(fut)

    for _ in range(2 * workers):  # the worker never waits for the client
        submit()
    tree, done = MergeTree(), 0
    try:
        for fut in in_flight:
            k, names = chunk_of.pop(fut.key)
            if fut.status == "error":
                raise RuntimeError(f"the cluster failed on faces {', '.join(names)}: {failure_message(fut.exception())}")
            tree.add(k, fut.result())
            fut.release()  # the worker lets go of the chunk's sums
            done += len(names)
            if progress is not None:
                progress(done / len(items))
            submit()
        return tree.total()
    finally:
        client.cancel(list(in_flight.futures))
