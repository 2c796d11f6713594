"""Face templates: named landmarks, the feature segments of the warp, and what face space needs
to know of the layout (mirror pairs, midline, regions, the inter-ocular pair).

Two are built in: the report's ten landmarks and five segments (`default`), and the 68-point
iBUG/dlib layout (`ibug68`) with dense segments. Any other comes from JSON.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Dict, List, Tuple, Union

Pair = Tuple[str, str]


@dataclass(frozen=True)
class FaceTemplate:
    """Named landmarks and the feature segments between them (pairs of names).

    Face space (regions, symmetry, region keys) also reads, where given:
    mirror_pairs: (left, right) landmark pairs; midline: landmarks on the mirror plane;
    regions: (region name, its segments) pairs, each region gathering the face within a
    radius (× the inter-ocular distance) of its segments; interocular: the pair whose distance
    is the face's scale.
    """

    landmarks: Tuple[str, ...]
    segments: Tuple[Pair, ...]
    mirror_pairs: Tuple[Pair, ...] = ()
    midline: Tuple[str, ...] = ()
    regions: Tuple[Tuple[str, Tuple[Pair, ...]], ...] = ()
    region_radius: Tuple[Tuple[str, float], ...] = ()
    interocular: Tuple[str, ...] = ()

    def __post_init__(self):
        seen = set()
        for name in self.landmarks:
            if name in seen:
                raise ValueError(f"template: duplicate landmark name {name!r}")
            seen.add(name)
        if not self.segments:
            raise ValueError("template: no feature segments")

        def known(n, where):
            if n not in seen:
                raise ValueError(f"template: {where} uses unknown landmark {n!r}")

        for a, b in self.segments:
            known(a, "a segment")
            known(b, "a segment")
            if a == b:
                raise ValueError(f"template: segment {a!r}–{b!r} joins a landmark to itself")
        for a, b in self.mirror_pairs:
            known(a, "a mirror pair")
            known(b, "a mirror pair")
        for n in self.midline + self.interocular:
            known(n, "the midline or inter-ocular pair")
        for region, segs in self.regions:
            for a, b in segs:
                known(a, f"region {region!r}")
                known(b, f"region {region!r}")
        if self.interocular and len(self.interocular) != 2:
            raise ValueError("template: interocular must name two landmarks")

    @classmethod
    def from_dict(cls, doc) -> "FaceTemplate":
        """From {"landmarks": [...], "segments": [[a, b], ...]} and optionally "mirror_pairs",
        "midline", "regions" ({name: [[a, b], ...]}), "region_radius" ({name: r}) and
        "interocular" ([a, b])."""
        try:
            pairs = lambda key: tuple((str(a), str(b)) for a, b in doc.get(key, ()))  # noqa: E731
            return cls(tuple(doc["landmarks"]), pairs("segments"), pairs("mirror_pairs"),
                       tuple(str(n) for n in doc.get("midline", ())),
                       tuple((str(r), tuple((str(a), str(b)) for a, b in segs)) for r, segs in doc.get("regions", {}).items()),
                       tuple((str(r), float(x)) for r, x in doc.get("region_radius", {}).items()),
                       tuple(str(n) for n in doc.get("interocular", ())))
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            if isinstance(exc, ValueError) and str(exc).startswith("template:"):
                raise
            raise ValueError('template must be {"landmarks": [names], "segments": [[a, b], ...]} '
                             '(optionally "mirror_pairs", "midline", "regions", "region_radius", "interocular")') from None

    def segment_indices(self) -> List[Tuple[int, int]]:
        index = {n: k for k, n in enumerate(self.landmarks)}
        return [(index[a], index[b]) for a, b in self.segments]

    def region_segments(self) -> Dict[str, Tuple[Pair, ...]]:
        return dict(self.regions)

    def needs(self, what: str, use: str) -> None:
        """Raises a ValueError naming `what` this template lacks for `use`."""
        if not getattr(self, what):
            raise ValueError(f"the face template declares no {what.replace('_', ' ')}, which {use} needs "
                             f"(add \"{what}\" to the template JSON, or use the default or ibug68 template)")


def _chain(prefix_indices) -> Tuple[Pair, ...]:
    names = [f"p{k:02d}" for k in prefix_indices]
    return tuple(zip(names[:-1], names[1:]))


def _ring(indices) -> Tuple[Pair, ...]:
    return _chain(list(indices) + [indices[0]])


# The report's five segments (§7.2.2) over eyes, eyebrows, nose and mouth.
DEFAULT_TEMPLATE = FaceTemplate(
    landmarks=("eye_r_outer", "eye_l_outer", "brow_l_outer", "brow_l_inner", "brow_r_inner", "brow_r_outer",
               "nose_bridge", "nose_tip", "mouth_r", "mouth_l"),
    segments=(("eye_r_outer", "eye_l_outer"), ("brow_l_outer", "brow_l_inner"), ("brow_r_inner", "brow_r_outer"),
              ("nose_bridge", "nose_tip"), ("mouth_r", "mouth_l")),
    mirror_pairs=(("eye_l_outer", "eye_r_outer"), ("brow_l_outer", "brow_r_outer"),
                  ("brow_l_inner", "brow_r_inner"), ("mouth_l", "mouth_r")),
    midline=("nose_bridge", "nose_tip"),
    regions=(("eyes", (("eye_r_outer", "eye_l_outer"), ("brow_l_outer", "brow_l_inner"), ("brow_r_inner", "brow_r_outer"))),
             ("nose", (("nose_bridge", "nose_tip"),)),
             ("mouth", (("mouth_r", "mouth_l"),))),
    region_radius=(("eyes", 0.22), ("nose", 0.22), ("mouth", 0.25)),
    interocular=("eye_r_outer", "eye_l_outer"),
)

# The 68-point iBUG/dlib layout, 0-based as in .pts files. "Right" is the subject's right,
# which is on the left of a photograph:
#   p00–p16 jaw line, right ear to left ear (p08 chin);
#   p17–p21 right brow, outer to inner; p22–p26 left brow, inner to outer;
#   p27–p30 nose bridge, top to tip; p31–p35 nose base, right to left (p33 under the tip);
#   p36–p41 right eye from its outer corner, upper lid first; p42–p47 left eye from its inner
#   corner, upper lid first (p45 its outer corner);
#   p48–p59 outer lip ring from the right corner over the upper lip (p51 top, p54 left corner,
#   p57 bottom); p60–p67 inner lip ring from the right corner (p62 top, p64 left, p66 bottom).
_IBUG_MIRROR = ([(16 - k, k) for k in range(8)] + [(26 - k, 17 + k) for k in range(5)] + [(35, 31), (34, 32)]
                + [(45, 36), (44, 37), (43, 38), (42, 39), (47, 40), (46, 41)]
                + [(54, 48), (53, 49), (52, 50), (55, 59), (56, 58), (64, 60), (63, 61), (65, 67)])
IBUG68_TEMPLATE = FaceTemplate(
    landmarks=tuple(f"p{k:02d}" for k in range(68)),
    segments=(_chain(range(0, 17)) + _chain(range(17, 22)) + _chain(range(22, 27)) + _chain(range(27, 31))
              + _chain(range(31, 36)) + _ring(range(36, 42)) + _ring(range(42, 48)) + _ring(range(48, 60))
              + _ring(range(60, 68))),
    mirror_pairs=tuple((f"p{a:02d}", f"p{b:02d}") for a, b in _IBUG_MIRROR),
    midline=tuple(f"p{k:02d}" for k in (8, 27, 28, 29, 30, 33, 51, 57, 62, 66)),
    regions=(("eyes", _ring(range(36, 42)) + _ring(range(42, 48)) + _chain(range(17, 22)) + _chain(range(22, 27))),
             ("nose", _chain(range(27, 31)) + _chain(range(31, 36))),
             ("mouth", _ring(range(48, 60)))),
    region_radius=(("eyes", 0.12), ("nose", 0.12), ("mouth", 0.12)),
    interocular=("p36", "p45"),
)

TEMPLATES = {"default": DEFAULT_TEMPLATE, "ibug68": IBUG68_TEMPLATE}


def resolve(template: Union[None, str, FaceTemplate]) -> FaceTemplate:
    """A FaceTemplate from a template, a built-in name ("default", "ibug68"), a JSON file path,
    or None (the default)."""
    if template is None:
        return DEFAULT_TEMPLATE
    if isinstance(template, FaceTemplate):
        return template
    if isinstance(template, str):
        if template in TEMPLATES:
            return TEMPLATES[template]
        if os.path.isfile(template):
            try:
                with open(template, encoding="utf-8") as fh:
                    doc = json.load(fh)
            except (OSError, json.JSONDecodeError) as exc:
                raise ValueError(f"{template}: cannot read template ({exc})") from None
            return FaceTemplate.from_dict(doc)
        raise ValueError(f"unknown template {template!r}: use one of {', '.join(TEMPLATES)}, or a JSON file path")
    raise ValueError(f"template must be a FaceTemplate, a built-in name or a JSON path, got {type(template).__name__}")
