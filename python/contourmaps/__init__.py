"""contourmaps: dense, consistent point correspondences across collections of closed 2D outlines.

The Python face of the contourmaps library (Nguyen, Ben-Chen, Welnicka, Ye and Guibas, "An
Optimization Approach to Improving Collections of Shape Maps", SGP 2011): every outline is
resampled to N points equally spaced by arc length, every pair is matched by cyclic dynamic
time warping on curvature, and the maps are made consistent by the paper's Algorithm 1.

Arrays in and out are NumPy arrays:

* an outline or a shape's points: float64 ``(m, 2)`` of ``(x, y)`` rows, closed implicitly;
* a collection's points: float64 ``(n, N, 2)``, shapes in name order;
* maps: int32 ``(n, n, N)``, ``maps[i, j, p]`` the point of shape j that point p of shape i
  corresponds to, the identity on the diagonal, ``-1`` (a whole row) for a pair without a map.

So the points of shape j that correspond to the points of shape i are
``points[j][final[i, j]]``.

One outline: :func:`read`, :func:`read_annotations`, :func:`resample`, :func:`curvature`,
:func:`align`; TPS files: :func:`read_tps`, :func:`write_tps`. A collection: :class:`Collection` (from arrays or
:meth:`Collection.from_folder`), :meth:`Collection.run` giving a :class:`Result`, which holds
everything ``contourmaps run`` writes (the morphometrics too: :attr:`Result.corresponded`,
:meth:`Result.procrustes`) and :meth:`Result.write` writes it. Maps from any
method: :func:`improve`, :func:`evaluate`. The pairwise stage on a cluster:
:meth:`Collection.neighbor_pairs`, :func:`align_pairs`, :func:`choose_front_end`,
:func:`assemble_maps` and :func:`improve` (see ``examples/dask_pairs.py``).

Every computing call releases the GIL (threads run in parallel) and stops promptly on Ctrl-C
with ``KeyboardInterrupt``. Bad input raises :class:`Error`, a ``ValueError``, with the
library's message; a file that cannot be read raises ``OSError``.
"""

from __future__ import annotations

import json
import numbers
from typing import Any, Dict, List, Mapping, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np

from . import _contourmaps as _native
from ._contourmaps import Error

__all__ = [
    "Error",
    "FRONT_ENDS",
    "read",
    "read_annotations",
    "read_tps",
    "write_tps",
    "resample",
    "curvature",
    "align",
    "Alignment",
    "Collection",
    "Result",
    "improve",
    "evaluate",
    "align_pairs",
    "PairMaps",
    "assemble_maps",
    "choose_front_end",
]

__version__ = "0.1.0"

#: The front ends ``features="auto"`` chooses among, in the order it scores them (the
#: paper's curvature first: it is kept unless another is clearly better).
FRONT_ENDS: Tuple[str, ...] = ("curvature", "multiscale", "turning")

Labels = Optional[Tuple[Any, Sequence[str]]]
Landmarks = Optional[Mapping[str, Tuple[float, float]]]


# --------------------------------------------------------------------------------------------
# Checking arguments.


def _native_layout(array: np.ndarray, dtype: Any) -> np.ndarray:
    """``array`` as the native module reads it: C-contiguous and aligned (an array that
    dask.distributed or pickle rebuilt from a byte buffer may be neither), copied if need be."""
    return np.require(array, dtype=dtype, requirements=["C", "A"])


def _numeric(value: Any, what: str) -> np.ndarray:
    array = np.asarray(value)
    if array.dtype == np.bool_ or array.dtype.kind not in "iuf":
        raise Error(f"{what}: expected a numeric array, got dtype {array.dtype}")
    return array


def _outline(value: Any, what: str) -> np.ndarray:
    array = _numeric(value, what)
    if array.ndim != 2 or array.shape[1] != 2:
        raise Error(f"{what}: expected an (m, 2) array of (x, y) points, got shape {array.shape}")
    return _native_layout(array, np.float64)


def _points3(value: Any, what: str = "points") -> np.ndarray:
    if isinstance(value, (list, tuple)) and value and not np.isscalar(value[0]):
        shapes = [_outline(v, f"{what}[{k}]") for k, v in enumerate(value)]
        if len({s.shape[0] for s in shapes}) > 1:
            raise Error(f"{what}: every shape needs the same number of points, got "
                        f"{sorted({s.shape[0] for s in shapes})}")
        value = np.stack(shapes)
    array = _numeric(value, what)
    if array.ndim != 3 or array.shape[2] != 2 or array.shape[0] < 3 or array.shape[1] < 3:
        raise Error(f"{what}: expected an (n, N, 2) array of n ≥ 3 shapes of N ≥ 3 points, "
                    f"got shape {array.shape}")
    return _native_layout(array, np.float64)


def _integers(value: Any, what: str, ndim: int) -> np.ndarray:
    array = np.asarray(value)
    if array.dtype == np.bool_ or array.dtype.kind not in "iu":
        raise Error(f"{what}: expected an integer array, got dtype {array.dtype}")
    if array.ndim != ndim:
        raise Error(f"{what}: expected {ndim} dimensions, got shape {array.shape}")
    if array.dtype.kind == "u" and array.size and array.max() > np.iinfo(np.int64).max:
        raise Error(f"{what}: values beyond int64")
    return _native_layout(array, np.int64)


def _count(value: Any, what: str, optional: bool = False) -> Optional[int]:
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 0:
        raise Error(f"invalid {what}: {value!r} is not a count (an int ≥ 0)")
    return int(value)


def _number(value: Any, what: str, optional: bool = False) -> Optional[float]:
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise Error(f"invalid {what}: {value!r} is not a number")
    return float(value)


def _choice(value: Any, what: str) -> str:
    if not isinstance(value, str):
        raise Error(f"invalid {what}: {value!r} is not a string")
    return value


def _names(names: Optional[Sequence[str]], n: int) -> List[str]:
    if names is None:
        # Zero-padded, so that name order (the order of every result) is the given order.
        width = len(str(max(n - 1, 0)))
        return [f"shape_{k:0{width}d}" for k in range(n)]
    names = list(names)
    if len(names) != n:
        raise Error(f"{len(names)} names for {n} shapes")
    if not all(isinstance(name, str) for name in names):
        raise Error("names: expected strings")
    return names


def _per_shape(values: Any, names: List[str], what: str) -> List[Any]:
    """One entry per shape, from a sequence in shape order or a dict by name."""
    if values is None:
        return [None] * len(names)
    if isinstance(values, Mapping):
        unknown = sorted(set(values) - set(names))
        if unknown:
            raise Error(f"{what}: no shape named {unknown[0]!r}")
        return [values.get(name) for name in names]
    values = list(values)
    if len(values) != len(names):
        raise Error(f"{what}: {len(values)} entries for {len(names)} shapes")
    return values


def _labels(values: Any, names: List[str]) -> List[Any]:
    out = []
    for name, entry in zip(names, _per_shape(values, names, "labels")):
        if entry is None:
            out.append(None)
            continue
        try:
            points, label_names = entry
        except (TypeError, ValueError):
            raise Error(f"labels of {name!r}: expected (points (k, 2), names of k labels)") from None
        label_names = [str(label) for label in label_names]
        out.append((_outline(points, f"labels of {name!r}"), label_names))
    return out


def _landmarks(values: Any, names: List[str]) -> List[Any]:
    out = []
    for name, entry in zip(names, _per_shape(values, names, "landmarks")):
        if entry is None:
            out.append(None)
            continue
        if not isinstance(entry, Mapping):
            raise Error(f"landmarks of {name!r}: expected a dict of landmark name to (x, y)")
        rows = []
        for key, point in entry.items():
            xy = _numeric(point, f"landmark {key!r} of {name!r}").astype(np.float64).ravel()
            if xy.shape != (2,):
                raise Error(f"landmark {key!r} of {name!r}: expected (x, y), got {point!r}")
            rows.append((str(key), float(xy[0]), float(xy[1])))
        out.append(rows)
    return out


def _align_args(points: Any, smoothing: Any, features: Any, step_penalty: Any,
                reflections: Any, refine: Any = "none", anchors: Any = ()) -> Dict[str, Any]:
    if isinstance(anchors, str):
        anchors = anchors.split(",") if anchors else []
    if not all(isinstance(a, str) for a in anchors):
        raise Error(f"invalid anchors: {anchors!r} is not a list of landmark names")
    return {
        "points": _count(points, "points"),
        "smoothing": _number(smoothing, "smoothing"),
        "features": _choice(features, "features"),
        "step_penalty": _number(step_penalty, "step_penalty"),
        "reflections": bool(reflections),
        "refine": _choice(refine, "refine"),
        "anchors": list(anchors),
    }


def _morphometrics(reference: Any, tps_points: Any) -> Tuple[Optional[str], int]:
    if reference is not None and not isinstance(reference, str):
        raise Error(f"invalid reference: {reference!r} is not a shape name")
    return reference, _count(tps_points, "tps_points")


def _improve_args(method: Any, max_iter: Any, threshold: Any, noise_tolerance: Any,
                  stall_tolerance: Any, lp_solver: Any, lp_generate: Any,
                  noise_floor: Any, noise_resolution: Any = 0.0) -> Dict[str, Any]:
    return {
        "method": _choice(method, "method"),
        "max_iter": _count(max_iter, "max_iter"),
        "threshold": _number(threshold, "threshold"),
        "noise_tolerance": _number(noise_tolerance, "noise_tolerance"),
        "noise_resolution": _number(noise_resolution, "noise_resolution"),
        "stall_tolerance": _number(stall_tolerance, "stall_tolerance"),
        "lp_solver": _choice(lp_solver, "lp_solver"),
        "lp_generate": bool(lp_generate),
        "noise_floor": _number(noise_floor, "noise_floor", optional=True),
    }


def _threads(threads: Any) -> Optional[int]:
    threads = _count(threads, "threads", optional=True)
    if threads == 0:
        raise Error("invalid threads: 0; give at least 1, or None for one per core")
    return threads


# --------------------------------------------------------------------------------------------
# One outline.


def read(path: Union[str, "os.PathLike[str]"], *, invert: bool = False) -> np.ndarray:
    """Read one outline file, as ``contourmaps run`` reads each file of a folder.

    Args:
        path: an SVG or SVGZ drawing (the outer boundary of its filled area), a CSV or TXT
            polyline (``x,y`` rows), or a PNG, GIF, BMP or JPEG silhouette.
        invert: for images without transparency, take light shapes on a dark background
            (``--invert``).

    Returns:
        float64 array (m, 2): the outline's vertices in the file's coordinates (SVG user
        units or pixels, y down), closed implicitly.

    Raises:
        Error: the file's content cannot be used (the message names the file and line).
        OSError: the file cannot be read.
    """
    return _native.read(str(path), bool(invert))


def read_annotations(path: Union[str, "os.PathLike[str]"], outline: Any = None) -> Any:
    """Read a labels or landmarks file, by its suffix.

    ``NAME.labels.csv`` (``x,y,label`` rows) gives ``(points, labels)``: a float64 (k, 2)
    array and a list of k label names. ``NAME.landmarks.csv`` (``name,x,y`` rows) gives a
    dict of landmark name to ``(x, y)``. Both are the forms :class:`Collection` takes.

    Args:
        path: the annotation file.
        outline: the (m, 2) outline the annotations belong to; when given, every point must
            lie near it (within 5% of its size), as when a folder is read.

    Raises:
        Error: a malformed row (naming the file and line), or a point far from ``outline``.
    """
    if outline is not None:
        outline = _outline(outline, "outline")
    kind, first, second = _native.read_annotations(str(path), outline)
    if kind == "labels":
        return first, second
    return {name: (float(x), float(y)) for name, (x, y) in zip(first, second)}


def read_tps(path: Union[str, "os.PathLike[str]"]) -> List[Dict[str, Any]]:
    """Read a TPS file (Rohlf's tpsDig format), its numbers exactly as written.

    Returns:
        one dict per specimen, in file order: ``id``, ``image`` and ``comment`` (str or None:
        ``ID=``, ``IMAGE=``, ``COMMENT=``), ``scale`` (float or None: ``SCALE=``),
        ``landmarks`` (float64 (k, 2): the ``LM=`` points) and ``curves`` (a list of float64
        (m, 2): each ``CURVES=`` or ``OUTLINES=`` curve's ``POINTS=``). The coordinates are
        tpsDig's (y up), not scaled; as a collection's input (:meth:`Collection.from_folder`)
        they are multiplied by ``SCALE=`` and y is negated.

    Raises:
        Error: a malformed block (the message names the file and line), or no specimen.
        OSError: the file cannot be read.
    """
    return _native.read_tps(str(path))


def write_tps(specimens: Sequence[Mapping[str, Any]],
              path: Union[str, "os.PathLike[str]"]) -> None:
    """Write specimens to the TPS file ``path`` (replacing it), the inverse of :func:`read_tps`.

    Args:
        specimens: dicts as :func:`read_tps` returns: ``landmarks`` ((k, 2), may be empty or
            absent), ``curves`` (a list of (m, 2), may be absent), and optional ``id``,
            ``image``, ``comment`` (str) and ``scale`` (a positive number).
        path: the file to write.

    Every number is written in the shortest form that reads back as the same float64, so
    ``read_tps(p)`` after ``write_tps(s, p)`` gives ``s``'s numbers exactly.

    Raises:
        Error: a specimen without the right keys or arrays.
        OSError: the file cannot be written.
    """
    def text(specimen: Mapping[str, Any], key: str) -> Optional[str]:
        value = specimen.get(key)
        return None if value is None else str(value)

    def points(value: Any, what: str) -> np.ndarray:
        array = _numeric(value, what)
        if array.size == 0:
            return np.zeros((0, 2))
        if array.ndim != 2 or array.shape[1] != 2:
            raise Error(f"{what}: expected an (m, 2) array of points, got shape "
                        f"{tuple(array.shape)}")
        return _native_layout(array, np.float64)

    native = []
    for k, specimen in enumerate(specimens):
        if not isinstance(specimen, Mapping):
            raise Error(f"specimens[{k}]: expected a dict, got {type(specimen).__name__}")
        scale = _number(specimen.get("scale"), f"specimens[{k}]['scale']", optional=True)
        if scale is not None and not scale > 0:
            raise Error(f"specimens[{k}]['scale']: expected a positive number, got {scale}")
        landmarks = points(specimen.get("landmarks", ()), f"specimens[{k}]['landmarks']")
        curves = [points(curve, f"specimens[{k}]['curves'][{c}]")
                  for c, curve in enumerate(specimen.get("curves", ()) or ())]
        native.append((text(specimen, "id"), text(specimen, "image"), scale,
                       text(specimen, "comment"), landmarks, curves))
    _native.write_tps(native, str(path))


def resample(outline: Any, points: int = 256) -> np.ndarray:
    """Resample an outline to ``points`` points equally spaced by arc length.

    The outline is first oriented counter-clockwise (a positive shoelace area in its own
    coordinates); point 0 is its first vertex. These are the points maps index.

    Args:
        outline: (m, 2) vertices, closed implicitly; checked as a polyline file is (finite,
            at least 3 distinct points, not crossing itself).
        points: N, from 8 to 8192.

    Returns:
        float64 array (N, 2).
    """
    return _native.resample(_outline(outline, "outline"), _count(points, "points"))


def curvature(points: Any, smoothing: float = 0.01) -> np.ndarray:
    """Scale-invariant curvature κ·L/2π of resampled points (1 everywhere on a circle).

    The turning angle at each point, smoothed by a circular Gaussian of σ = ``smoothing`` ×
    the perimeter, over the point spacing: the signal cyclic DTW aligns under
    ``features="curvature"``. On a counter-clockwise outline (as :func:`resample` returns)
    the values average exactly 1.

    Args:
        points: (N, 2) points equally spaced by arc length (see :func:`resample`).
        smoothing: σ as a fraction of the perimeter, from 0 to 0.25.

    Returns:
        float64 array (N,).
    """
    return _native.curvature(_outline(points, "points"), _number(smoothing, "smoothing"))


class Alignment:
    """The correspondence between two outlines found by :func:`align`.

    Attributes:
        map_ab: int32 (N,): for each point of ``points_a``, its counterpart's index in
            ``points_b``.
        map_ba: int32 (N,): for each point of ``points_b``, its counterpart's index in
            ``points_a``.
        cost: the DTW cost (a mean cost per step of the warping path).
        points_a: float64 (N, 2): ``a`` resampled, the points ``map_ab`` maps from.
        points_b: float64 (N, 2): ``b`` resampled.
        reflected: True when the maps reverse orientation (only with ``reflections=True``).
        features: the front end the maps came from (under ``"auto"``, the one chosen for
            this pair).
        elastic_cost: under ``refine="elastic"``, the pair's elastic distance after the
            refinement (NaN when the maps could not be refined); None otherwise.
    """

    __slots__ = ("map_ab", "map_ba", "cost", "points_a", "points_b", "reflected", "features",
                 "elastic_cost")

    def __init__(self, fields: Mapping[str, Any]) -> None:
        for name in self.__slots__:
            setattr(self, name, fields[name])

    def __repr__(self) -> str:
        return (f"Alignment(points={len(self.map_ab)}, cost={self.cost:.6g}, "
                f"features={self.features!r}, reflected={self.reflected})")


def align(a: Any, b: Any, points: int = 256, features: str = "auto", step_penalty: float = 2.0,
          reflections: bool = False, *, smoothing: float = 0.01, refine: str = "none",
          threads: Optional[int] = None) -> Alignment:
    """Align two outlines: resample both, describe them by curvature, match by cyclic DTW.

    Both maps come from one warping path. This is the matching stage of a collection run on
    a collection of two: with a fixed ``features`` the maps equal that pair's initial maps in
    a run with the same options, ``initial[i, j]`` and ``initial[j, i]`` where ``a`` is shape
    i, ``b`` shape j and i < j. A run aligns each pair from the shape whose name sorts first;
    ``align(b, a)`` solves the same problem from the other side, whose optimal path may break
    ties differently.

    Args:
        a, b: (m, 2) outlines (e.g. from :func:`read`).
        points: N points per outline after resampling, from 8 to 8192.
        features: the signal DTW aligns: ``"curvature"`` (the paper), ``"multiscale"``
            (curvature at σ and 4σ), ``"turning"`` (curvature and the turning function), or
            ``"auto"``: each of them, keeping curvature unless another's maps are clearly
            better explained by a smooth warp of the plane (chosen for this pair alone).
        step_penalty: DTW step penalty λ, added to every cell of a warping path (0 is the
            paper's plain DTW).
        reflections: also match ``b``'s mirror image, keeping the cheaper orientation.
        smoothing: curvature smoothing σ as a fraction of the perimeter.
        refine: ``"none"`` (DTW's maps) or ``"elastic"``: move every point to where the
            outlines' own shape puts it (the square-root-velocity distance after the best
            rotation, in a band around the DTW path; ``--refine``).
        threads: worker threads (None: one per core); the result does not depend on it.

    Returns:
        Alignment: ``map_ab``, ``map_ba``, ``cost``, ``points_a``, ``points_b``,
        ``reflected``, ``features``, ``elastic_cost``.

    Raises:
        Error: an outline is not an (m, 2) numeric array, has a NaN, fewer than 3 distinct
            points or crosses itself; an option is out of range.
    """
    options = _align_args(points, smoothing, features, step_penalty, reflections, refine)
    return Alignment(_native.align(_outline(a, "a"), _outline(b, "b"), options,
                                   _threads(threads)))


# --------------------------------------------------------------------------------------------
# Collections and results.


class Result:
    """Everything a run computes, which is everything ``contourmaps run`` writes.

    Shapes are in name order, as in the output files.

    Attributes:
        names: the shapes' names.
        points: float64 (n, N, 2): the resampled points maps index (``points/NAME.csv``).
        initial: int32 (n, n, N): the input maps M⁰ (the DTW maps), ``[i, j, p]`` the image
            of point p of shape i in shape j, the identity on the diagonal, -1 for a pair
            without a map (outside a ``neighbors`` graph) (``maps/initial.npy``).
        final: int32 (n, n, N): the final maps, the same way (``maps/final.npy``).
        pairs: dict of 1-D arrays, one per column of ``pairs.csv`` (``source``, ``target``,
            ``path`` as str arrays; ``refined``, under ``refine="elastic"``, an object array
            of True, False or None; the others float64, NaN for an empty cell).
        iterations: list of dicts, one per row of ``iterations.csv`` (None for an empty cell).
        summary: the dict of ``summary.json`` (its ``timings.write`` is 0 until written).
        front_end: the front end the DTW maps came from (None for maps given to
            :func:`improve`).
        reference: the reference shape's name of the morphometrics.
        corresponded: float64 (n, R, 2): every shape in the reference's point order
            (``corresponded/corresponded.npy``); :meth:`procrustes` fits them.
    """

    def __init__(self, native: Any) -> None:
        self._native = native
        self._cache: Dict[str, Any] = {}

    def _cached(self, key: str, make: Any) -> Any:
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    @property
    def names(self) -> List[str]:
        return self._cached("names", lambda: self._native.names)

    @property
    def points(self) -> np.ndarray:
        return self._cached("points", lambda: self._native.points)

    @property
    def initial(self) -> np.ndarray:
        return self._cached("initial", lambda: self._native.initial)

    @property
    def final(self) -> np.ndarray:
        return self._cached("final", lambda: self._native.final_maps)

    @property
    def pairs(self) -> Dict[str, np.ndarray]:
        def make() -> Dict[str, np.ndarray]:
            columns = {}
            for name, values in self._native.pairs():
                if name == "refined":
                    columns[name] = np.array(values, dtype=object)
                elif isinstance(values, list):
                    columns[name] = np.array(values, dtype=str)
                else:
                    columns[name] = values
            return columns
        return self._cached("pairs", make)

    @property
    def iterations(self) -> List[Dict[str, Any]]:
        def make() -> List[Dict[str, Any]]:
            header, rows = self._native.iterations()
            integer = {"iteration", "lp_constraints", "maps_changed"}

            def cell(name: str, text: str) -> Any:
                if text == "":
                    return None
                return int(text) if name in integer else float(text)
            return [{name: cell(name, text) for name, text in zip(header, row)} for row in rows]
        return self._cached("iterations", make)

    @property
    def summary(self) -> Dict[str, Any]:
        return self._cached("summary", lambda: json.loads(self._native.summary()))

    @property
    def front_end(self) -> Optional[str]:
        return self._native.front_end

    def _morphometrics(self) -> Dict[str, Any]:
        return self._cached("morphometrics", self._native.morphometrics)

    @property
    def reference(self) -> str:
        """The reference shape's name: the one every shape is put in the point order of
        (``reference=`` of the run, else the medoid under the final maps)."""
        return self._morphometrics()["reference"]

    @property
    def corresponded(self) -> np.ndarray:
        """float64 (n, R, 2): every shape's points in the reference's point order, row p of
        shape j the point of j the final map from the reference sends point p to, in the
        shape's own coordinates (``corresponded/corresponded.npy``). Computed on first use."""
        return self._morphometrics()["corresponded"]

    def procrustes(self) -> Dict[str, Any]:
        """The generalized Procrustes analysis of :attr:`corresponded` and its PCA.

        Returns:
            a dict: ``aligned`` float64 (n, R, 2), each shape centred, at unit centroid size
            and rotated onto the mean (``corresponded/aligned.npy``); ``mean`` (R, 2);
            ``centroid_sizes`` (n,), each shape's size before scaling; ``distances`` (n,), each
            aligned shape's distance from the mean; ``mirrored`` (list of bool), the shapes
            mirrored before the fit (their maps from the reference reverse orientation);
            ``iterations`` and ``converged``; ``pca``, a dict of ``variance`` (k,) (largest
            first), ``total_variance``, ``scores`` (n, k) and ``loadings`` (k, 2R) over the
            flattened coordinates (x0, y0, x1, y1, …) (``corresponded/pca.csv``).
        """
        d = self._morphometrics()
        keys = ("aligned", "mean", "centroid_sizes", "distances", "mirrored", "iterations",
                "converged", "pca")
        return {key: d[key] for key in keys}

    def write(self, out: Union[str, "os.PathLike[str]"], render: bool = True, *,
              transfer: int = 12, pairs: Sequence[Tuple[str, str]] = (),
              export_lp: bool = False) -> None:
        """Write exactly what ``contourmaps run`` writes into the folder ``out``.

        The same rules as the command line's ``--out``: ``out`` must be new, empty or an
        earlier output of contourmaps (which is replaced), and may not be or hold the input
        folder; the output is staged beside it and moved into place when complete.

        Args:
            out: the output folder.
            render: also draw the pictures (``plots/``, ``transfer/``, ``report.html``);
                False is ``--no-render``.
            transfer: how many label-transfer pictures to draw (``--transfer``).
            pairs: also draw the transfer from shape A to shape B for each ``(A, B)``
                (``--pair A,B``).
            export_lp: also write each round's LP as ``lp/round-K.mps`` (``--export-lp``).
        """
        pairs = [(str(a), str(b)) for a, b in pairs]
        self._native.write(str(out), bool(render), _count(transfer, "transfer"), pairs,
                           bool(export_lp))

    def __repr__(self) -> str:
        summary = self.summary
        return (f"Result(shapes={summary['shapes']}, points={summary['points']}, "
                f"method={summary['method']!r}, stop_reason={summary['stop_reason']!r})")


class Collection:
    """A collection of outlines: from arrays, or read from a folder with :meth:`from_folder`.

    Shapes are kept in name order, the order of every result.

    Args:
        outlines: one (m, 2) array of vertices per shape (closed implicitly; checked as a
            polyline file is: finite, at least 3 distinct points, not crossing itself).
        names: the shapes' names (default ``shape_0``, ``shape_1``, … zero-padded, so name
            order is the given order); unique, usable as file names.
        labels: per shape (a sequence in the order of ``outlines``, or a dict by name), None
            or ``(points (k, 2), names of k labels)``: labelled points in the outline's
            coordinates, as :func:`read_annotations` returns them.
        landmarks: per shape, None or a dict of landmark name to ``(x, y)``.

    Raises:
        Error: a bad outline (naming the shape), duplicate names, mismatched lengths.
    """

    def __init__(self, outlines: Sequence[Any], names: Optional[Sequence[str]] = None,
                 labels: Any = None, landmarks: Any = None) -> None:
        outlines = list(outlines)
        names = _names(names, len(outlines))
        arrays = [_outline(o, f"outline {name!r}") for o, name in zip(outlines, names)]
        self._native = _native.Collection(arrays, names, _labels(labels, names),
                                          _landmarks(landmarks, names))

    @classmethod
    def from_folder(cls, path: Union[str, "os.PathLike[str]"], recursive: bool = False,
                    skip_bad: bool = False, *, invert: bool = False) -> "Collection":
        """Read a collection folder as ``contourmaps run DIR`` does.

        One outline file per shape (``NAME.svg``, ``.svgz``, ``.csv``, ``.txt``, ``.png``,
        ``.gif``, ``.bmp``, ``.jpg``), named by its stem, with optional
        ``NAME.labels.csv`` and ``NAME.landmarks.csv``.

        Args:
            path: the folder.
            recursive: also read every subfolder, its name being its shapes' class
                (``--recursive``).
            skip_bad: leave out files that cannot be read, listed in :attr:`skipped`
                (``--skip-bad``).
            invert: silhouettes are light shapes on a dark background (``--invert``).

        Raises:
            Error: an unreadable file (naming it and the line), duplicate stems, fewer than 3
                shapes.
        """
        collection = cls.__new__(cls)
        collection._native = _native.Collection.from_folder(str(path), bool(recursive),
                                                            bool(skip_bad), bool(invert))
        return collection

    @property
    def names(self) -> List[str]:
        """The shapes' names, in name order."""
        return self._native.names

    @property
    def outlines(self) -> List[np.ndarray]:
        """Each shape's outline, float64 (m, 2), as read (after dropping repeated vertices)."""
        return self._native.outlines

    @property
    def labels(self) -> List[Labels]:
        """Each shape's labelled points, ``(points, names)``, or None."""
        return self._native.labels

    @property
    def landmarks(self) -> List[Landmarks]:
        """Each shape's landmarks, a dict of name to ``(x, y)``, or None."""
        return [None if rows is None else {name: (x, y) for name, x, y in rows}
                for rows in self._native.landmarks]

    @property
    def classes(self) -> List[Optional[str]]:
        """Each shape's subfolder (with ``recursive=True``), or None."""
        return self._native.classes

    @property
    def folder(self) -> Optional[str]:
        """The folder read, or None for a collection from arrays."""
        folder = self._native.folder
        return None if folder is None else str(folder)

    @property
    def skipped(self) -> List[Tuple[str, str]]:
        """``(file, error)`` for each file ``skip_bad=True`` left out."""
        return self._native.skipped

    def __len__(self) -> int:
        return len(self._native)

    def __repr__(self) -> str:
        where = f", folder={self.folder!r}" if self.folder else ""
        return f"Collection({len(self)} shapes{where})"

    def resampled(self, points: int = 256) -> np.ndarray:
        """float64 (n, N, 2): every outline resampled as a run resamples it (the points
        :attr:`Result.points` holds and :func:`align_pairs` takes)."""
        return self._native.resampled(_count(points, "points"))

    def neighbor_pairs(self, k: Optional[int], points: int = 256) -> np.ndarray:
        """int64 (m, 2): the pairs ``i < j`` a run with ``neighbors=k`` (and ``points``)
        aligns: each shape with its k nearest under a Fourier descriptor of its outline, plus
        a spanning tree; every pair when ``k`` is None or at least n − 1."""
        return self._native.neighbor_pairs(_count(k, "neighbors", optional=True),
                                           _count(points, "points"))

    def run(self, *, points: int = 256, smoothing: float = 0.01, features: str = "auto",
            step_penalty: float = 2.0, reflections: bool = False, refine: str = "none",
            anchors: Sequence[str] = (), neighbors: Optional[int] = None, method: str = "lp",
            max_iter: int = 10, threshold: float = 1e-3, noise_tolerance: float = 3.0,
            noise_resolution: float = 0.0, stall_tolerance: float = 1e-3,
            lp_solver: str = "native", lp_generate: bool = False,
            noise_floor: Optional[float] = None, reference: Optional[str] = None,
            tps_points: int = 64, threads: Optional[int] = None) -> Result:
        """Run the whole method: resample, match every pair (or a neighbour graph), improve
        the maps by Algorithm 1, evaluate against labels and landmarks.

        Every option of ``contourmaps run`` is a keyword here (its flag with ``-`` as
        ``_``), of :meth:`from_folder` (``--recursive``, ``--skip-bad``, ``--invert``) or of
        :meth:`Result.write` (``--out``, ``--no-render``, ``--transfer``, ``--pair``,
        ``--export-lp``). The same options give the same maps as the command line.

        Args:
            points: N points per shape after arc-length resampling (8 to 8192).
            smoothing: curvature smoothing σ, a fraction of the perimeter (0 to 0.25).
            features: ``"curvature"``, ``"multiscale"``, ``"turning"`` or ``"auto"`` (see
                :func:`align`); under ``"auto"`` the choice is made once for the collection.
            step_penalty: DTW step penalty (0: the paper's plain DTW).
            reflections: also match mirror images, keeping the cheaper orientation.
            refine: ``"none"`` or ``"elastic"``: refine each pair's DTW maps once the front
                end is chosen (see :func:`align`; ``pairs`` gains ``elastic_cost`` and
                ``refined``).
            anchors: landmark names (of the shapes' landmarks) that are fixed
                correspondences: between two shapes that share some, the maps send each onto
                its counterpart exactly (``--anchors``).
            neighbors: match each shape only with its K nearest neighbours and optimize that
                sparse graph (None: every pair, as the paper).
            method: ``"lp"`` (the paper's Algorithm 1), ``"lp-consensus"``, ``"cycle-sum"``,
                ``"charpiat"`` or ``"direct"`` (the DTW maps unchanged).
            max_iter: most rounds of Algorithm 1.
            threshold: stop when the mean 3-cycle cost falls below this.
            noise_tolerance: keep a map whose LP cost is within this many points' spacing.
            noise_resolution: a floor on that tolerance as a fraction of the perimeter (0:
                off; ``--noise-resolution``).
            stall_tolerance: stop when a round lowers the mean 3-cycle cost by less than
                this fraction.
            lp_solver: ``"native"``, ``"clarabel"`` or ``"microlp"``.
            lp_generate: solve the LP by constraint generation.
            noise_floor: subtract this quantile of the triangle costs before the LP.
            reference: the shape whose point order ``corresponded/`` puts the others in (None:
                the medoid under the final maps; ``--reference``).
            tps_points: semilandmarks per shape in ``semilandmarks.tps`` (``--tps-points``).
            threads: worker threads (None: one per core); results do not depend on it.

        Returns:
            Result.

        Raises:
            Error: an option out of range (named by its keyword).
            KeyboardInterrupt: Ctrl-C, within a pair's alignment or a round's LP.
        """
        align = _align_args(points, smoothing, features, step_penalty, reflections, refine,
                            anchors)
        improve = _improve_args(method, max_iter, threshold, noise_tolerance, stall_tolerance,
                                lp_solver, lp_generate, noise_floor, noise_resolution)
        native = self._native.run(align, _count(neighbors, "neighbors", optional=True),
                                  improve, _morphometrics(reference, tps_points),
                                  _threads(threads))
        return Result(native)


# --------------------------------------------------------------------------------------------
# Maps from elsewhere, and the pairwise stage in pieces.


def improve(points: Any, maps: Any, *, costs: Any = None, names: Optional[Sequence[str]] = None,
            labels: Any = None, landmarks: Any = None, method: str = "lp", max_iter: int = 10,
            threshold: float = 1e-3, noise_tolerance: float = 3.0,
            noise_resolution: float = 0.0, stall_tolerance: float = 1e-3,
            lp_solver: str = "native", lp_generate: bool = False,
            noise_floor: Optional[float] = None, reference: Optional[str] = None,
            tps_points: int = 64, threads: Optional[int] = None) -> Result:
    """Improve maps from any method by Algorithm 1 (``contourmaps improve``).

    The optimizer sees only points and maps: each shape's points are taken as equally spaced
    by arc length. On the points and DTW maps of a run (``Result.points``,
    ``Result.initial``) it gives that run's final maps.

    Args:
        points: float (n, N, 2), or a list of n (N, 2) arrays.
        maps: integer (n, n, N): ``maps[i, j, p]`` the image of point p of shape i in shape
            j; the identity on the diagonal; a row of -1 for a pair without a map (a sparse
            graph needs both directions of each pair it has).
        costs: optional float (n, n): each map's own matching cost (e.g. its DTW cost), NaN
            where there is no map; needed by ``method="charpiat"``, written to ``pairs.csv``.
        names: the shapes' names (default ``shape_0``, … zero-padded); kept in this order.
        labels, landmarks: ground truth per shape in the points' coordinates, as for
            :class:`Collection`, to evaluate the maps before and after.
        method, max_iter, threshold, noise_tolerance, noise_resolution, stall_tolerance,
            lp_solver, lp_generate, noise_floor, reference, tps_points, threads: as for
            :meth:`Collection.run`.

    Returns:
        Result.

    Raises:
        Error: a wrong shape or dtype, a NaN, a map index out of range, a map without its
            reverse, mismatched sizes.
    """
    points = _points3(points)
    n = points.shape[0]
    names = _names(names, n)
    maps = _integers(maps, "maps", 3)
    if costs is not None:
        costs = _native_layout(_numeric(costs, "costs"), np.float64)
    options = _improve_args(method, max_iter, threshold, noise_tolerance, stall_tolerance,
                            lp_solver, lp_generate, noise_floor, noise_resolution)
    native = _native.improve(points, maps, costs, names, _labels(labels, names),
                             _landmarks(landmarks, names), options,
                             _morphometrics(reference, tps_points), _threads(threads))
    return Result(native)


def evaluate(points: Any, maps: Any, *, labels: Any = None, landmarks: Any = None,
             names: Optional[Sequence[str]] = None) -> Dict[str, np.ndarray]:
    """The accuracy of any maps against labels and landmarks (``contourmaps eval``).

    Args:
        points, maps, names: as for :func:`improve`.
        labels, landmarks: ground truth per shape, in the points' coordinates: each point
            takes the label of the nearest labelled point, each landmark moves to the
            nearest point.

    Returns:
        ``{"label_error": (n, n), "landmark_error": (n, n)}`` float64: for each map, the
        fraction of points whose image carries another label, and the mean arc-length
        distance (a fraction of the perimeter) between where it sends each landmark and its
        counterpart; NaN where not measured (the diagonal, missing maps or truth).
    """
    points = _points3(points)
    names = _names(names, points.shape[0])
    maps = _integers(maps, "maps", 3)
    label, landmark = _native.evaluate(points, maps, names, _labels(labels, names),
                                       _landmarks(landmarks, names))
    return {"label_error": label, "landmark_error": landmark}


class PairMaps(NamedTuple):
    """The maps of a batch of pairs (i, j), from :func:`align_pairs`.

    Attributes:
        forward: int32 (m, N): the map from shape i to shape j of each pair.
        backward: int32 (m, N): the map from shape j to shape i.
        cost: float64 (m,): each pair's DTW cost.
    """

    forward: np.ndarray
    backward: np.ndarray
    cost: np.ndarray

    @staticmethod
    def concatenate(parts: Sequence["PairMaps"]) -> "PairMaps":
        """The batches ``parts`` as one, in order."""
        return PairMaps(*(np.concatenate([getattr(p, f) for p in parts])
                          for f in PairMaps._fields))


def align_pairs(points: Any, pairs: Any, *, features: str, smoothing: float = 0.01,
                step_penalty: float = 2.0, reflections: bool = False, refine: str = "none",
                threads: Optional[int] = None) -> PairMaps:
    """Align a batch of pairs of resampled shapes by cyclic DTW: a pure function of its
    arguments, for spreading a run's pairwise stage over workers.

    With the points of :meth:`Collection.resampled` and the pairs of
    :meth:`Collection.neighbor_pairs`, the maps equal those a run with the same options
    computes for the same pairs, whatever the batching.

    Args:
        points: float64 (n, N, 2) resampled shapes (the signals are computed from them).
        pairs: integer (m, 2) pairs ``(i, j)``, ``i < j < n``.
        features: one front end, ``"curvature"``, ``"multiscale"`` or ``"turning"``. For
            ``"auto"``, align the pairs under each of :data:`FRONT_ENDS` and choose with
            :func:`choose_front_end`, as a run does.
        smoothing, step_penalty, reflections, refine, threads: as for
            :meth:`Collection.run` (``refine="elastic"`` refines each pair's maps under
            ``features``; the costs stay the DTW costs).

    Returns:
        PairMaps: ``forward`` and ``backward`` int32 (m, N), ``cost`` float64 (m,).
    """
    points = _points3(points)
    pairs = _integers(pairs, "pairs", 2)
    options = _align_args(points.shape[1], smoothing, features, step_penalty, reflections,
                          refine)
    return PairMaps(*_native.align_pairs(points, pairs, options, _threads(threads)))


def assemble_maps(n: int, pairs: Any, aligned: PairMaps) -> Tuple[np.ndarray, np.ndarray]:
    """The (n, n, N) int32 maps and (n, n) float64 costs of aligned pairs.

    Args:
        n: the number of shapes.
        pairs: integer (m, 2) pairs, in the order of ``aligned``.
        aligned: their maps (one :class:`PairMaps`, or several with
            :meth:`PairMaps.concatenate`).

    Returns:
        ``(maps, costs)``: maps with the identity on the diagonal and -1 for pairs not given;
        costs the same both ways, NaN for pairs not given. The arguments :func:`improve`
        takes.
    """
    pairs = _integers(pairs, "pairs", 2)
    forward = np.asarray(aligned.forward)
    m, length = forward.shape
    if pairs.shape != (m, 2):
        raise Error(f"pairs has shape {pairs.shape}, the maps are of {m} pairs")
    maps = np.full((n, n, length), -1, dtype=np.int32)
    maps[np.arange(n), np.arange(n)] = np.arange(length, dtype=np.int32)
    i, j = pairs[:, 0], pairs[:, 1]
    maps[i, j] = forward
    maps[j, i] = aligned.backward
    costs = np.full((n, n), np.nan)
    costs[i, j] = aligned.cost
    costs[j, i] = aligned.cost
    return maps, costs


def choose_front_end(points: Any, candidates: Mapping[str, Any], pairs: Any, *,
                     smoothing: float = 0.01,
                     step_penalty: float = 2.0) -> Tuple[str, Dict[str, float]]:
    """Choose among the front ends' maps as ``features="auto"`` does.

    Each candidate's maps are scored by their mean warp residual (how far a smooth warp of
    the plane is from explaining them: a wrong map folds the plane); curvature is kept
    unless another scores below 0.85 times its score, and kept whatever the scores when
    half the shapes or more are self-ambiguous (judged on their curvature over ``pairs``).

    Args:
        points: float64 (n, N, 2), the shapes the maps are between.
        candidates: the maps (n, n, N) of each of :data:`FRONT_ENDS`, by name.
        pairs: integer (m, 2): the pairs aligned (:meth:`Collection.neighbor_pairs`).
        smoothing, step_penalty: as for :meth:`Collection.run`.

    Returns:
        ``(chosen, residuals)``: the chosen front end's name, and each candidate's score
        (with ``"self_ambiguous"``, the share of self-ambiguous shapes).
    """
    points = _points3(points)
    missing = [f for f in FRONT_ENDS if f not in candidates]
    if missing or len(candidates) != len(FRONT_ENDS):
        raise Error(f"candidates: expected the maps of {', '.join(FRONT_ENDS)}, "
                    f"got {', '.join(map(str, candidates))}")
    ordered = [(f, _integers(candidates[f], f"maps of {f}", 3)) for f in FRONT_ENDS]
    chosen, scores, self_ambiguous = _native.choose_front_end(
        points, ordered, _integers(pairs, "pairs", 2), _number(smoothing, "smoothing"),
        _number(step_penalty, "step_penalty"))
    return chosen, {**dict(scores), "self_ambiguous": self_ambiguous}
