"""The bindings name a misspelled keyword, and a keyword-only argument given by position,
instead of pybind11's "incompatible function arguments" with every argument's repr."""

import types

import numpy as np
import pytest

from coremorph import _native

SQUARE = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
SHIFTED = SQUARE + [1, 0]
TETRAHEDRON = (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float),
               np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]))


def _callables():
    """(label, callable, needs self) for every public function, method and bound constructor."""
    out = []
    for name, value in vars(_native).items():
        if name.startswith("_"):
            continue
        if isinstance(value, types.ModuleType):
            out += [(f"{name}.{k}", v, False) for k, v in vars(value).items() if not k.startswith("_") and callable(v)]
        elif isinstance(value, type):
            for member, attr in vars(value).items():
                if type(attr).__name__ != "instancemethod":
                    continue
                if member == "__init__":  # called through the class: pybind11 checks a constructor's self first
                    out.append((name, value, False))
                elif not member.startswith("_"):
                    out.append((f"{name}.{member}", attr.__func__, True))
        elif callable(value):
            out.append((name, value, False))
    return out


CALLABLES = _callables()


def test_every_callable_is_covered():
    labels = {label for label, _, _ in CALLABLES}
    assert {"morph_regions", "RegionMorph.sample", "CompositeSpace", "CompositeOptions", "sphere_map",
            "warp_image_triangles", "testing.crash", "PolygonMorphInfo.as_dict"} <= labels
    assert len(CALLABLES) >= 40


@pytest.mark.parametrize("label, fn, method", CALLABLES, ids=[c[0] for c in CALLABLES])
def test_an_unknown_keyword_is_named(label, fn, method):
    # The check comes before the call, so no valid arguments are needed (and crash() never runs).
    args = (object(),) if method else ()
    with pytest.raises(TypeError) as e:
        fn(*args, not_a_parameter=1)
    assert str(e.value).startswith(f"{label}() got an unexpected keyword argument 'not_a_parameter'")
    assert "incompatible function arguments" not in str(e.value)


def test_a_misspelled_keyword_gets_a_suggestion():
    with pytest.raises(TypeError, match=r"^morph_polygons\(\) got an unexpected keyword argument 'methdo'; "
                                        r"did you mean 'method'\? \(its parameters: source, target, method, "
                                        r"spacing, timing\)$"):
        _native.morph_polygons(SQUARE, SHIFTED, methdo="perimeter")
    with pytest.raises(TypeError, match=r"^CompositeOptions\(\) got an unexpected keyword argument 'wieghts'; "
                                        r"did you mean 'weights'\?"):
        _native.CompositeOptions(wieghts=[1.0, 1.0])
    morph = _native.morph_polygons(SQUARE, SHIFTED)
    with pytest.raises(TypeError, match=r"^PolygonMorph\.sample\(\) got an unexpected keyword argument "
                                        r"'interpolaton'; did you mean 'interpolation'\?"):
        morph.sample(np.array([0.5]), interpolaton="linear")
    with pytest.raises(TypeError, match=r"^nearest_neighbours\(\) got an unexpected keyword argument 'kk'"):
        _native.nearest_neighbours(np.zeros((3, 3)), np.zeros((1, 3)), kk=1)


def test_a_keyword_only_argument_given_by_position_is_named():
    with pytest.raises(TypeError, match=r"^morph_meshes\(\) takes 2 positional arguments but 3 were given; pass "
                                        r"method, edge_length, progress, timing, cell_size by keyword$"):
        _native.morph_meshes(TETRAHEDRON, TETRAHEDRON, "harmonic")
    with pytest.raises(TypeError, match=r"^CompositeOptions\(\) takes 0 positional arguments but 1 were given"):
        _native.CompositeOptions(1)


def test_calls_that_fit_go_through_unchanged():
    morph = _native.morph_polygons(SQUARE, SHIFTED, method="perimeter", timing="level")
    frames = morph.sample(np.array([0.0, 1.0]), interpolation="linear")
    assert frames.shape == (2, morph.vertex_count, 2)
    options = _native.CompositeOptions(reference=1, warp=(0.01, 1.0, 0.5), texture_size=(64, 32))
    assert (options.reference, options.warp, options.texture_size, options.view_direction) == (1, (0.01, 1.0, 0.5),
                                                                                               (64, 32), None)
    assert _native.morph_polygons.__doc__.startswith("morph_polygons(source: ")  # the signature line is kept


def test_native_errors_pass_through_the_check():
    with pytest.raises(_native.InputError, match="source"):
        _native.morph_polygons(np.zeros((2, 3)), SHIFTED)
    with pytest.raises(_native.InputError, match="unknown target fill rule 'odd'"):
        _native.morph_regions([SQUARE], [SHIFTED], target_fill="odd")
