#!/usr/bin/python3
"""paraview/render.py in real, headless ParaView (xvfb-run + pvbatch) on a short run of
examples/cantilever, and the PNG it writes read back: the requested size, a white background,
many colours, a colour bar, and spheres of their true size. After 3000 steps (~2 ms) the fiber is
still straight to 0.2 px, so in the front view it is a row of 51 touching discs of diameter 2r
along L + 2r = 0.102 m: its pixel box has the aspect (L + 2r) / 2r = 51, the discs cover pi/4 of
that box, and the camera fit makes the box span the picture's width less the margin.
Also: --frames writes one frame per output, and open_in_paraview.py saves a state with the
same pipeline, which loads (as `paraview --state` does) into a layout showing the spheres.
ParaView and Xvfb are installed by install-deps.sh, so a missing pvbatch or xvfb-run is a
failure, not a skip."""

import shutil
import subprocess
from pathlib import Path

import numpy as np

from fiberdem_test import check, main, run, scratch, x_server_lost
from png_image import png_size, read_png

STEPS = 3000
WIDTH, HEIGHT = 1200, 400  # not the default 800 x 600, so --size is exercised
L_PLUS_2R, TWO_R = 0.102, 0.002  # m: the cantilever's sphere chain, examples/cantilever
N_SPHERES = 51

# The fiber's pixel box is ~1110 x 22 px: +-1 px of edge rounding on the 22 px is 4.5 %.
ASPECT_TOLERANCE = 0.08
# Discs in a row cover pi/4 of their box; the edge pixels, partly covered but counted whole,
# and the slivers where neighbours touch add several per cent (0.83 measured).
DISC_FILL = (0.74, 0.88)
# render.py fits the box times MARGIN into the picture (fiberdem_pipeline.MARGIN).
MARGIN = 1.08
WIDTH_FILL = (0.88, 0.96)
MIN_COLOURS = 50  # shaded spheres and a colour map give hundreds
X_RETRIES = 3  # a busy machine now and then loses the connection to a fresh Xvfb

# pvbatch STATE PNG: loads a state as the GUI does, reports its layouts and what the render
# view shows, and saves the picture of the whole layout.
LOAD_STATE = """
import sys
from paraview import simple as pv
pv.LoadState(sys.argv[1])
views = [v for v in pv.GetViews() if v.GetXMLName() == "RenderView"]
layouts = list(pv.GetLayouts().values())
in_layout = any(pv.GetLayout(v) is not None for v in views)
print(f"layouts {len(layouts)}, render view in a layout: {'yes' if in_layout else 'no'}")
for (name, _), source in pv.GetSources().items():
    for v in views:
        d = pv.servermanager.GetRepresentation(source, v)
        if d is not None and d.Visibility:
            print(f"shown: {name}")
if layouts:
    pv.SaveScreenshot(sys.argv[2], layouts[0], ImageResolution=[600, 400],
                      TransparentBackground=0)
"""


def paraview(tool, *args):
    """Runs a ParaView program (pvbatch, pvpython) under xvfb-run; returns (code, out, err)."""
    for _ in range(X_RETRIES):
        p = subprocess.run(["xvfb-run", "-a", tool, *map(str, args)], capture_output=True,
                           text=True, timeout=600)
        if p.returncode == 0 or not x_server_lost(p.stderr):
            break
    return p.returncode, p.stdout, p.stderr


def rows_of_scene(image):
    """The band of rows between the time label (top) and the colour bar (bottom 20 %)."""
    return image[int(0.1 * HEIGHT):int(0.78 * HEIGHT)]


def test(exe, source):
    for tool in ("xvfb-run", "pvbatch", "pvpython"):
        check(shutil.which(tool) is not None,
              f"{tool} not found: scripts/install-deps.sh installs paraview and xvfb")
    render = source / "paraview" / "render.py"
    with scratch() as tmp:
        tmp = Path(tmp)
        out = tmp / "cantilever"
        code, _, err = run(exe, "run", source / "examples/cantilever/scene.toml", "--out", out,
                           "--steps", STEPS, "-q")
        check(code == 0, f"fiberdem run failed ({code}): {err}")

        # One picture at the last time and a frame per output, default array (normal_force).
        shot, frames = tmp / "shot.png", tmp / "frames"
        code, stdout, err = paraview("pvbatch", render, out, "--out", shot, "--frames", frames,
                                     "--size", WIDTH, HEIGHT)
        check(code == 0, f"render.py failed ({code}):\n{stdout}{err[-3000:]}")
        check(shot.is_file(), f"render.py wrote no {shot}")
        check("front view" in stdout, f"a straight fiber along x is seen from the front: {stdout}")
        image = read_png(shot)[:, :, :3]
        check(image.shape == (HEIGHT, WIDTH, 3),
              f"picture is {image.shape[1]} x {image.shape[0]}, asked for {WIDTH} x {HEIGHT}")

        background = np.array([255, 255, 255], dtype=np.uint8)
        for corner in (image[0, -1], image[-1, 0], image[HEIGHT // 2, 0]):
            check(np.array_equal(corner, background), f"background is {corner}, expected white")
        colours = len(np.unique(image.reshape(-1, 3), axis=0))
        bar = image[int(0.8 * HEIGHT):]
        bar_colours = len(np.unique(bar.reshape(-1, 3), axis=0))
        check(colours >= MIN_COLOURS, f"{colours} distinct colours: a blank or flat picture")
        check(bar_colours >= MIN_COLOURS, f"{bar_colours} colours in the bottom fifth: no "
              "colour bar")

        # The spheres: the non-background pixels of the scene band.
        scene = rows_of_scene(image)
        mask = np.any(scene != background, axis=2)
        ys, xs = np.nonzero(mask)
        check(len(xs) > 0, "no sphere drawn")
        w_px, h_px = xs.max() - xs.min() + 1, ys.max() - ys.min() + 1
        aspect, expected = w_px / h_px, L_PLUS_2R / TWO_R
        fill = mask.sum() / (w_px * h_px)
        coverage = mask.sum() / (WIDTH * HEIGHT)
        print(f"picture {image.shape[1]} x {image.shape[0]}, {colours} colours ({bar_colours} "
              f"in the colour bar); spheres: box {w_px} x {h_px} px, aspect {aspect:.2f} "
              f"(expected {expected:.0f}), disc fill {fill:.3f} (pi/4 = {np.pi / 4:.3f}), "
              f"width fill {w_px / WIDTH:.3f}, coverage {coverage:.4f} of the picture")
        check(abs(aspect / expected - 1.0) <= ASPECT_TOLERANCE,
              f"the sphere chain's pixel box is {w_px} x {h_px} (aspect {aspect:.2f}), expected "
              f"aspect (L + 2r) / 2r = {expected:.0f}: spheres are not drawn at their radius")
        check(DISC_FILL[0] <= fill <= DISC_FILL[1],
              f"spheres fill {fill:.3f} of their box, expected about pi/4 = 0.785")
        check(WIDTH_FILL[0] <= w_px / WIDTH <= WIDTH_FILL[1],
              f"the fiber spans {w_px / WIDTH:.3f} of the width: camera not fitted")
        # A wide fiber fills the width: box W / MARGIN by (W / MARGIN) / aspect, pi/4 of it.
        expected_coverage = (np.pi / 4 * (WIDTH / MARGIN) * (WIDTH / MARGIN / expected)
                             / (WIDTH * HEIGHT))
        check(0.7 * expected_coverage <= coverage <= 1.3 * expected_coverage,
              f"spheres cover {coverage:.4f} of the picture, expected about "
              f"{expected_coverage:.4f}")
        # Coloured, not grey: the chain is drawn through the colour map.
        pixels = scene[mask].astype(int)
        saturation = (pixels.max(axis=1) - pixels.min(axis=1)).max()
        check(saturation > 60, f"the spheres are grey (largest channel spread {saturation})")

        # The frame sequence: one picture per output time.
        n_outputs = (out / "particles.pvd").read_text().count("<DataSet")
        written = sorted(frames.glob("frame_*.png"))
        check([f.name for f in written] == [f"frame_{k:06d}.png" for k in range(n_outputs)],
              f"frames {[f.name for f in written]}, expected {n_outputs} numbered frames")
        for f in written:
            check(png_size(f) == (WIDTH, HEIGHT),
                  f"{f.name} is {png_size(f)}, not {WIDTH} x {HEIGHT}")

        # The GUI's pipeline, saved as a ParaView state by pvpython.
        state = tmp / "fiberdem.pvsm"
        code, stdout, err = paraview("pvpython", source / "paraview/open_in_paraview.py", out,
                                     "--state", state, "--no-gui", "--array", "strain")
        check(code == 0 and state.is_file(),
              f"open_in_paraview.py failed ({code}):\n{stdout}{err[-3000:]}")
        # The state names the pipeline's sources, the run's files and the colouring.
        text = state.read_text()
        for name in ("particles.pvd", "bonds.pvd", "spheres", "bonds", "sphere data"):
            check(f'name="{name}"' in text, f"the state has no source named {name}")
        check(str((out / "particles.pvd").resolve()) in text or str(out / "particles.pvd") in text,
              "the state does not read the run's particles.pvd")
        check('value="strain"' in text, "the state does not colour by --array strain")

        # The state as `paraview --state` opens it: a layout holding the render view, the
        # spheres and bonds shown in it, and the layout's picture not blank.
        loaded = tmp / "state.png"
        (tmp / "load_state.py").write_text(LOAD_STATE)
        code, stdout, err = paraview("pvbatch", tmp / "load_state.py", state, loaded)
        check(code == 0, f"loading the state failed ({code}):\n{stdout}{err[-3000:]}")
        print(stdout.strip())
        check("layouts 1, render view in a layout: yes" in stdout,
              f"the state has no layout with the render view (it opens blank): {stdout}")
        for name in ("spheres", "bonds"):
            check(f"shown: {name}" in stdout, f"the state does not show {name}: {stdout}")
        image = read_png(loaded)[:, :, :3]
        drawn = np.any(image != background, axis=2).mean()
        colours = len(np.unique(image.reshape(-1, 3), axis=0))
        print(f"state picture: {drawn:.4f} of the pixels drawn, {colours} colours")
        check(drawn > 0.005 and colours >= MIN_COLOURS,
              f"the state's layout renders blank: {drawn:.4f} drawn, {colours} colours")


if __name__ == "__main__":
    main(test)
