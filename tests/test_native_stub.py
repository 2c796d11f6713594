"""_native.pyi agrees with the built module: the same public names both ways, for functions
and methods the same parameters, keyword-only parameters and defaults, for classes the same
public members. Doctored stubs show that each kind of drift is caught."""

import pathlib

import pytest

from coremorph import _native
from native_signatures import differences, from_docstring, module_model, stub_model

STUB = pathlib.Path(_native.__file__).with_name("_native.pyi")


@pytest.fixture(scope="module")
def stub_text():
    return STUB.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def built():
    return module_model(_native)


def test_the_stub_matches_the_built_module(stub_text, built):
    assert differences(stub_model(stub_text), built) == []


def test_the_module_is_read_in_full(built):
    # A reader that saw nothing would agree with an empty stub: check that it sees the module.
    kinds = [kind for kind, _ in built.values()]
    assert kinds.count("function") >= 25 and kinds.count("class") >= 10 and kinds.count("constant") >= 10
    assert built["morph_polygons"][1].keyword_only == ("method", "spacing", "timing")
    assert built["CompositeSpace"][1]["__init__"].names == ("reference", "segments", "supermesh", "options")
    assert built["PolygonMorph"][1]["vertex_count"] is None  # a property
    assert set(built["testing"][1]) == {"crash", "boolean_operations_seconds"}


def test_a_pybind11_signature_line_is_parsed():
    sig = from_docstring("f(self: X, a: Annotated[list[int], FixedSize(2)] = [0, 0], *, b: str = 'x, y', "
                         "c: Optional[Callable[[float], None]] = None) -> Dict[str, int]\n\ndoc")
    assert sig.names == ("a", "b", "c") and sig.keyword_only == ("b", "c")
    assert sig.defaults == {"a": (0, 0), "b": "x, y", "c": None}


DOCTORED = {
    "a function missing": ("def sphere_map(mesh: _Mesh, *, what: str = \"mesh\") -> dict:\n", "def _gone() -> dict:\n",
                           "sphere_map: in the module, not in the stub"),
    "a name the module lacks": ("def read_image(", "def read_imag(", "read_imag: in the stub, not in the module"),
    "a renamed parameter": ("def pca(samples: np.ndarray, *, components: int)", "def pca(samples: np.ndarray, *, count: int)",
                            "pca: parameters"),
    "a keyword-only marker lost": ("def morph_polygons(source: np.ndarray, target: np.ndarray, *, method",
                                   "def morph_polygons(source: np.ndarray, target: np.ndarray, method",
                                   "morph_polygons: keyword-only"),
    "a method's parameter": ("def face(self, face: dict, *, is_reference: bool, texture: bool)",
                             "def face(self, face: dict, *, reference: bool, texture: bool)", "CompositeSpace.face: parameters"),
    "a class member missing": ("    fanned_parts: int\n", "", "MeshMorphInfo.fanned_parts: in the module, not in the stub"),
    "an inherited member missing": ("    def as_dict(self) -> dict: ...\n", "",
                                    "PolygonMorphInfo.as_dict: in the module, not in the stub"),
    "a default changed": ("*, k: int = 1)", "*, k: int = 2)", "nearest_neighbours: defaults"),
    "a constant missing": ("DEFAULT_TIMING_3D: str\n", "", "DEFAULT_TIMING_3D: in the module, not in the stub"),
    "a property made a method": ("    vertex_count: int\n    info: PolygonMorphInfo\n",
                                 "    def vertex_count(self) -> int: ...\n    info: PolygonMorphInfo\n",
                                 "PolygonMorph.vertex_count: an attribute in one, a method in the other"),
}


@pytest.mark.parametrize("case", sorted(DOCTORED))
def test_a_doctored_stub_fails(stub_text, built, case):
    old, new, expected = DOCTORED[case]
    assert stub_text.count(old) == 1, f"the doctoring of {case!r} no longer applies to the stub"
    found = differences(stub_model(stub_text.replace(old, new)), built)
    assert any(d.startswith(expected) for d in found), found
