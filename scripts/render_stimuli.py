"""Renders comparable face stimuli in background Blender (see coremorph/blender/stimulus_render.py):

    blender -b --factory-startup --python scripts/render_stimuli.py -- --out DIR [options]

Many stimuli at once, one background Blender per (face key, view) on a Dask cluster:
coremorph.faces.stimuli.render_stimuli_on_cluster.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "addon"))

from coremorph.blender.stimulus_render import main, render_stimuli  # noqa: E402,F401 (render_stimuli: for tests)

if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
