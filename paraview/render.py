"""Render a fiberdem run directory to PNG with ParaView, headless.

    pvbatch paraview/render.py RUN_DIR --out shot.png [--array normal_force] [--time T|last]
                               [--frames DIR] [--size W H] [--view auto|iso|top|front|side]
                               [--range MIN MAX]

Without an X display run it under Xvfb: `xvfb-run -a pvbatch paraview/render.py ...`.
Spheres are sphere glyphs of their true radius, bonds tubes; both coloured by --array (a bond
array, default normal_force, or a particle array), walls semi-transparent; the camera is fitted
to the spheres. --out writes one picture at --time (default: the last output); --frames DIR
writes DIR/frame_NNNNNN.png for every output time, with one camera and one colour range for all.
Prints one line per picture: the file, the time, the view and the colour range.
"""

import argparse
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fiberdem_pipeline import VIEWS, FiberdemPipeline, PipelineError  # noqa: E402


def parse_args(argv):
    parser = argparse.ArgumentParser(prog="render.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", type=Path, help="run directory (the --out of fiberdem run)")
    parser.add_argument("--out", type=Path, help="PNG file to write")
    parser.add_argument("--array", default="normal_force",
                        help="bond or particle array to colour by (default normal_force)")
    parser.add_argument("--time", default="last",
                        help="simulation time [s] of the --out picture, or 'last' (default); "
                             "the closest output time is shown")
    parser.add_argument("--frames", type=Path, metavar="DIR",
                        help="write DIR/frame_NNNNNN.png for every output time")
    parser.add_argument("--size", type=int, nargs=2, default=[800, 600], metavar=("W", "H"),
                        help="picture size in pixels (default 800 600)")
    parser.add_argument("--view", choices=VIEWS, default="auto",
                        help="camera direction; auto looks face-on at a flat scene, else iso")
    parser.add_argument("--range", type=float, nargs=2, metavar=("MIN", "MAX"),
                        help="colour range (default: the array's range at the shown times)")
    args = parser.parse_args(argv)
    if args.out is None and args.frames is None:
        parser.error("give --out FILE.png, --frames DIR, or both")
    if min(args.size) < 16 or max(args.size) > 8192:
        parser.error(f"--size {args.size[0]} {args.size[1]}: each must be in [16, 8192] pixels")
    if args.range is not None and not args.range[0] < args.range[1]:
        parser.error(f"--range {args.range[0]} {args.range[1]}: MIN must be < MAX")
    if args.time != "last":
        try:
            args.time = float(args.time)
        except ValueError:
            parser.error(f"--time {args.time}: must be a time in s or 'last'")
    return args


def save(pv, view, path, size):
    path.parent.mkdir(parents=True, exist_ok=True)
    pv.Render(view)
    pv.SaveScreenshot(str(path), view, ImageResolution=list(size),
                      TransparentBackground=0, CompressionLevel="9")


def main(argv):
    args = parse_args(argv)
    from paraview import simple as pv  # here, so --help works without a display

    view = pv.CreateView("RenderView")
    view.ViewSize = list(args.size)
    try:
        p = FiberdemPipeline(args.run_dir, view, args.array)
        width, height = args.size

        if args.out is not None:
            t = p.times[-1] if args.time == "last" else p.snap_time(args.time)
            lo, hi = p.set_range(*(args.range or p.value_range([t])))
            name = p.fit_camera(p.sphere_bounds([t]), width, height, args.view)
            p.set_time(t)
            save(pv, view, args.out, args.size)
            print(f"render.py: {args.out}: t = {t:.6g} s, {name} view, {args.array} in "
                  f"[{lo:.4g}, {hi:.4g}]")

        if args.frames is not None:
            lo, hi = p.set_range(*(args.range or p.value_range(p.times)))
            name = p.fit_camera(p.sphere_bounds(p.times), width, height, args.view)
            for k, t in enumerate(p.times):
                p.set_time(t)
                save(pv, view, args.frames / f"frame_{k:06d}.png", args.size)
            print(f"render.py: {args.frames}: {len(p.times)} frames, t = {p.times[0]:.6g} .. "
                  f"{p.times[-1]:.6g} s, {name} view, {args.array} in [{lo:.4g}, {hi:.4g}]")
    except PipelineError as e:
        print(f"render.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    status = main(sys.argv[1:])
    # pvbatch 5.11 crashes (SIGSEGV) in its own clean-up after sys.exit() once a view exists;
    # falling off the end is clean, and a failure leaves through os._exit with its status.
    if status != 0:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
