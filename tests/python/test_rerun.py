"""Issue 21: a recording converted with `python -m slhap.rerun` shows the scene's shapes as
Rerun 3-D archetypes under the /tf frames, with the narration as TextLog, in what
`rerun rrd print` reads back from the .rrd file.

Usage: test_rerun.py FILE.mcap... (a youBot episode with narration first)
"""

import re
import subprocess
import sys
from pathlib import Path

from slhap.rerun import convert

for k, mcap in enumerate(sys.argv[1:]):
    rrd = Path(mcap).with_suffix(".rrd")
    counts = convert(mcap, rrd)
    assert counts["transforms"] > 100 and counts["shapes"] >= 20, counts
    rerun = Path(sys.executable).with_name("rerun")
    out = subprocess.run([str(rerun), "rrd", "print", str(rrd)], capture_output=True, text=True, check=True).stdout
    for arch in ["Boxes3D:half_sizes", "Cylinders3D:radii", "Transform3D:translation"]:
        assert arch in out, (arch, out[-2000:])
    # The nuts' shapes hang under their /tf frames, which move.
    assert re.search(r"/world/nut_1/cylinder_0 - data columns: \[[^]]*Cylinders3D", out), out[-3000:]
    assert re.search(r"/world/nut_1 - data columns: \[Transform3D", out)
    if k == 0:
        assert counts["texts"] > 0 and "TextLog:text" in out, counts
    else:
        # A Gymnasium episode's goal: the renderer's ball, a sphere in /scene.
        assert re.search(r"/world/goal/sphere_0 - data columns: \[[^]]*Ellipsoids3D", out), out[-3000:]
    print(f"{mcap}: {counts['transforms']} transforms, {counts['shapes']} shapes, {counts['texts']} narration lines in {rrd.name}")
bad = subprocess.run([sys.executable, "-m", "slhap.rerun", "/nonexistent.mcap"], capture_output=True, text=True)
assert bad.returncode != 0 and "/nonexistent.mcap" in bad.stderr, bad.stderr
print("test_rerun: all passed")
