"""Spread a collection's pairwise stage over a dask.distributed cluster.

What grows with a collection is the pairwise stage: n·K cyclic DTW alignments with
``neighbors=K`` (n(n − 1)/2 without), each independent of the others. The optimization that
follows works on a sparse graph and stays small. So the pairs are aligned on the cluster in
batches, by :func:`contourmaps.align_pairs` (a pure function of the resampled points and the
batch), and the maps are assembled and improved locally.

The final maps equal, byte for byte, those of ``Collection.run`` with the same options:

* the workers get the points ``Collection.resampled`` gives, which are the points a run
  resamples, and compute each shape's signal from them as a run does;
* the pairs are ``Collection.neighbor_pairs``, the pairs a run aligns, and each pair's maps
  depend on that pair alone, so batching changes nothing;
* under ``features="auto"`` the choice of front end is one per collection, so every pair is
  aligned under each of ``contourmaps.FRONT_ENDS`` on the cluster and the choice is made
  locally, on all the maps, by ``contourmaps.choose_front_end`` (the run's own rule);
* ``contourmaps.improve`` on the chosen maps is the run's own optimization.

Usage (``pip install "./python[dask]"``)::

    python python/examples/dask_pairs.py data/airplanes --points 128 --neighbors 6

It starts a LocalCluster of 2 worker processes, runs the collection both ways and checks
the final maps are the same bytes. Against a real cluster, pass its scheduler's address as
``--scheduler``.
"""

from __future__ import annotations

import argparse
import time
from typing import Any, Dict, Optional, Tuple

import numpy as np

import contourmaps


def distributed_run(client: Any, collection: contourmaps.Collection, *, points: int = 256,
                    features: str = "auto", neighbors: Optional[int] = None,
                    batch: int = 256, timings: Optional[Dict[str, float]] = None,
                    **options: Any) -> Tuple[contourmaps.Result, str]:
    """``collection.run(points=..., features=..., neighbors=..., **options)`` with its
    pairwise stage on the cluster behind ``client``.

    ``options`` are the optimization's keywords of :func:`contourmaps.improve` (``method``,
    ``max_iter``, …); the matching keywords ``smoothing``, ``step_penalty`` and
    ``reflections`` are passed to the workers.

    Returns:
        (result, front end chosen). When ``timings`` is given, it receives the wall seconds
        of each part: ``prepare`` (resampling and the graph, local), ``pairwise`` (scattering
        the points, aligning every batch on the cluster, gathering the maps), ``choose`` (the
        front end, local) and ``improve`` (local).
    """
    timings = {} if timings is None else timings
    clock = time.perf_counter()

    def lap(name: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        timings[name] = now - clock
        clock = now

    if options.pop("anchors", ()):
        raise ValueError("distributed_run does not take anchors (align_pairs has no landmarks)")
    if options.pop("refine", "none") != "none":
        # A run refines after the front-end choice and keeps each pair's elastic cost for
        # pairs.csv, which improve() does not take: not part of this example.
        raise ValueError("distributed_run does not refine: use refine='none'")
    matching = {k: options.pop(k) for k in ("smoothing", "step_penalty", "reflections")
                if k in options}
    resampled = collection.resampled(points)
    pairs = collection.neighbor_pairs(neighbors, points)
    n = len(collection)
    lap("prepare")
    # The points go to every worker once; each task carries only its batch of pairs.
    [shared] = client.scatter([resampled], broadcast=True)
    batches = [pairs[start:start + batch] for start in range(0, len(pairs), batch)]
    fronts = contourmaps.FRONT_ENDS if features == "auto" else (features,)
    futures = {
        front: [client.submit(contourmaps.align_pairs, shared, part, features=front, threads=1,
                              **matching)
                for part in batches]
        for front in fronts
    }
    assembled: Dict[str, Tuple[np.ndarray, np.ndarray]] = {}
    for front, parts in futures.items():
        aligned = contourmaps.PairMaps.concatenate(client.gather(parts))
        assembled[front] = contourmaps.assemble_maps(n, pairs, aligned)
    lap("pairwise")
    if features == "auto":
        chosen, _ = contourmaps.choose_front_end(
            resampled, {front: maps for front, (maps, _) in assembled.items()}, pairs,
            **{k: v for k, v in matching.items() if k in ("smoothing", "step_penalty")})
    else:
        chosen = features
    maps, costs = assembled[chosen]
    lap("choose")
    result = contourmaps.improve(resampled, maps, costs=costs, names=collection.names,
                                 labels=collection.labels, landmarks=collection.landmarks,
                                 **options)
    lap("improve")
    return result, chosen


def compare(folder: str, *, points: int, features: str, neighbors: Optional[int], batch: int,
            scheduler: Optional[str] = None, workers: int = 2,
            recursive: bool = False) -> Dict[str, Any]:
    """Runs ``folder`` on the cluster and locally; returns what was compared, with the wall
    seconds of the cluster's start, of each part of the distributed run (see
    :func:`distributed_run`) and of the local run, with its own stage timings
    (``summary.json``'s)."""
    from dask.distributed import Client, LocalCluster

    collection = contourmaps.Collection.from_folder(folder, recursive=recursive)
    timings: Dict[str, float] = {}
    started = time.perf_counter()
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
    else:
        cluster = scheduler
    with Client(cluster) as client:
        client.wait_for_workers(1)
        timings["cluster_start"] = time.perf_counter() - started
        distributed, chosen = distributed_run(client, collection, points=points,
                                              features=features, neighbors=neighbors,
                                              batch=batch, timings=timings)
    if scheduler is None:
        cluster.close()
    started = time.perf_counter()
    local = collection.run(points=points, features=features, neighbors=neighbors)
    local_seconds = time.perf_counter() - started
    return {
        "shapes": len(collection),
        "pairs": len(collection.neighbor_pairs(neighbors, points)),
        "front_end": chosen,
        "local_front_end": local.front_end,
        "initial_equal": distributed.initial.tobytes() == local.initial.tobytes(),
        "final_equal": distributed.final.tobytes() == local.final.tobytes(),
        "timings": timings,
        "local_seconds": local_seconds,
        "local_timings": local.summary["timings"],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", nargs="?", default="data/airplanes")
    parser.add_argument("--points", type=int, default=256)
    parser.add_argument("--features", default="auto")
    parser.add_argument("--neighbors", type=int, default=None)
    parser.add_argument("--batch", type=int, default=256, help="pairs per task")
    parser.add_argument("--recursive", action="store_true", help="read class subfolders")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    parser.add_argument("--scheduler", default=None, help="a running scheduler's address")
    args = parser.parse_args()
    report = compare(args.folder, points=args.points, features=args.features,
                     neighbors=args.neighbors, batch=args.batch, scheduler=args.scheduler,
                     workers=args.workers, recursive=args.recursive)
    t, local = report["timings"], report["local_timings"]
    print(f"{report['shapes']} shapes, {report['pairs']} pairs, front end "
          f"{report['front_end']}")
    print(f"cluster: start {t['cluster_start']:.2f} s, prepare {t['prepare']:.2f} s, pairwise "
          f"{t['pairwise']:.2f} s, choose {t['choose']:.2f} s, improve {t['improve']:.2f} s")
    print(f"local run: {report['local_seconds']:.2f} s (prepare {local['prepare']:.2f} s, "
          f"pairwise {local['dtw']:.2f} s, optimize {local['optimize']:.2f} s)")
    same = report["final_equal"] and report["initial_equal"] and \
        report["front_end"] == report["local_front_end"]
    print("final maps equal the local run's, byte for byte" if same else "MAPS DIFFER")
    raise SystemExit(0 if same else 1)


if __name__ == "__main__":
    main()
