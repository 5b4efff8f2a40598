"""The API's face: defaults equal the library's, help() explains, the stubs match the module."""

import ast
import inspect
import pydoc
from pathlib import Path

import contourmaps
from contourmaps import _contourmaps as native


def keyword_defaults(function):
    return {name: p.default for name, p in inspect.signature(function).parameters.items()
            if p.default is not inspect.Parameter.empty}


def test_every_default_is_the_librarys():
    library = native._defaults()
    checked = set()
    for function in [contourmaps.read, contourmaps.resample, contourmaps.curvature,
                     contourmaps.align, contourmaps.Collection.run, contourmaps.improve,
                     contourmaps.align_pairs, contourmaps.Result.write]:
        for name, default in keyword_defaults(function).items():
            if name in library:
                assert default == library[name], f"{function.__qualname__}({name}={default!r})"
                checked.add(name)
    # Every option the library has a default for is a keyword somewhere.
    assert checked == set(library) - {"front_ends"}
    assert contourmaps.FRONT_ENDS == tuple(library["front_ends"])


def test_run_takes_every_option_of_the_cli_run_command():
    run = set(inspect.signature(contourmaps.Collection.run).parameters) - {"self"}
    load = set(inspect.signature(contourmaps.Collection.from_folder).parameters) - {"cls"}
    write = set(inspect.signature(contourmaps.Result.write).parameters) - {"self"}
    # `contourmaps run --help`'s flags, with - as _ (--out is write's first argument, --pair
    # its `pairs`, --no-render its `render`).
    flags = {"skip_bad", "recursive", "invert", "points", "smoothing", "reflections", "refine",
             "features", "step_penalty", "neighbors", "out", "method", "max_iter", "threshold",
             "noise_tolerance", "stall_tolerance", "lp_solver", "lp_generate", "noise_floor",
             "render", "transfer", "pairs", "export_lp", "threads", "anchors", "reference",
             "noise_resolution",
             "tps_points"}
    assert flags <= run | load | write | {"path"}


def test_help_explains():
    text = pydoc.render_doc(contourmaps.align, renderer=pydoc.plaintext)
    for words in ["cyclic DTW", "map_ab", "points_a", "reflections", "step_penalty", "Raises"]:
        assert words in text, words
    assert "points[j][final[i, j]]" in contourmaps.__doc__
    for name in contourmaps.__all__:
        item = getattr(contourmaps, name)
        if callable(item):
            assert item.__doc__ and len(item.__doc__) > 40, name


def test_stubs_cover_the_native_module():
    stub = Path(native.__file__).with_name("_contourmaps.pyi")
    assert stub.is_file(), "the wheel ships the stubs"
    tree = ast.parse(stub.read_text())
    declared = {node.name for node in tree.body
                if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    public = {name for name in dir(native) if not name.startswith("__")}
    assert public - {"_contourmaps"} <= declared | {"Error"}
    classes = {node.name: {item.name for item in node.body if isinstance(item, ast.FunctionDef)}
               for node in tree.body if isinstance(node, ast.ClassDef)}
    for cls in ["Collection", "RunOutput"]:
        members = {m for m in dir(getattr(native, cls)) if not m.startswith("__")}
        assert members <= classes[cls], (cls, members - classes[cls])
    assert (Path(contourmaps.__file__).parent / "py.typed").is_file()
