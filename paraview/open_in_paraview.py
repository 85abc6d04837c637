"""Open a fiberdem run directory in the ParaView GUI with the pipeline of render.py: spheres as
glyphs of their true radius, bonds as tubes, both coloured by a bond array, walls semi-transparent,
the camera fitted to the whole series and the time at the last output. ParaView 5.11.

Two ways, from the repository root:

  FIBERDEM_RUN=out/cantilever paraview --script=paraview/open_in_paraview.py
      ParaView runs this file at start-up. It passes no arguments to a start-up script, so the
      run directory comes from FIBERDEM_RUN and the array from FIBERDEM_ARRAY (default
      normal_force). Also works from View > Python Shell > Run Script with FIBERDEM_RUN set.

  pvpython paraview/open_in_paraview.py out/cantilever [--array strain] [--state FILE] [--no-gui]
      Builds the same pipeline, saves it as a ParaView state (default RUN_DIR/fiberdem.pvsm) and
      starts `paraview --state=FILE` on it (not with --no-gui). The state can be reopened later
      with `paraview --state=FILE` or File > Load State.
"""

import os
import subprocess
import sys
from pathlib import Path


def _script_dir():
    """This file's folder. ParaView's GUI runs a --script without __file__ (and sys.argv is
    ['']), so there it is read from the command line of the process or from FIBERDEM_PARAVIEW."""
    file = globals().get("__file__")
    if file:
        return Path(file).resolve().parent
    candidates = []
    try:
        args = Path("/proc/self/cmdline").read_bytes().decode().split("\0")
    except OSError:
        args = []
    for k, a in enumerate(args):
        if a.startswith("--script="):
            candidates.append(a[len("--script="):])
        elif a == "--script" and k + 1 < len(args):
            candidates.append(args[k + 1])
        elif a.endswith("open_in_paraview.py"):
            candidates.append(a)
    dirs = [Path(c).resolve().parent for c in candidates]
    if os.environ.get("FIBERDEM_PARAVIEW"):
        dirs.append(Path(os.environ["FIBERDEM_PARAVIEW"]))
    dirs += [Path.cwd() / "paraview", Path.cwd()]
    for d in dirs:
        if (d / "fiberdem_pipeline.py").is_file():
            return d
    raise RuntimeError("open_in_paraview.py: cannot find fiberdem_pipeline.py (looked in "
                       f"{', '.join(map(str, dirs))}); set FIBERDEM_PARAVIEW to the paraview/ "
                       "folder of fiberdem")


sys.path.insert(0, str(_script_dir()))

from paraview import simple as pv  # noqa: E402

from fiberdem_pipeline import FiberdemPipeline, PipelineError  # noqa: E402


def build(run_dir, array, view):
    """The pipeline in `view`, at the last output, camera and colours fitted to the series."""
    p = FiberdemPipeline(run_dir, view, array)
    width, height = view.ViewSize if min(view.ViewSize) > 0 else (800, 600)
    lo, hi = p.set_range(*p.value_range(p.times))
    name = p.fit_camera(p.sphere_bounds(p.times), width, height)
    p.set_time(p.times[-1])
    pv.SetActiveSource(p.spheres)
    pv.Render(view)
    print(f"open_in_paraview: {p.run_dir}: {len(p.times)} outputs, t = {p.times[0]:.6g} .. "
          f"{p.times[-1]:.6g} s, {name} view, {array} in [{lo:.4g}, {hi:.4g}]")
    return p


def gui():
    run_dir = os.environ.get("FIBERDEM_RUN")
    if not run_dir:
        raise RuntimeError("open_in_paraview.py: set FIBERDEM_RUN to a run directory, e.g. "
                           "FIBERDEM_RUN=out/cantilever paraview "
                           "--script=paraview/open_in_paraview.py")
    try:
        build(run_dir, os.environ.get("FIBERDEM_ARRAY", "normal_force"),
              pv.GetActiveViewOrCreate("RenderView"))
    except PipelineError as e:  # shown in ParaView's Output Messages
        print(f"open_in_paraview.py: {e}", file=sys.stderr)


def command_line(argv):
    import argparse

    parser = argparse.ArgumentParser(prog="open_in_paraview.py",
                                     description="Save a ParaView state for a fiberdem run "
                                                 "directory and open it in the ParaView GUI.")
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--array", default="normal_force",
                        help="bond or particle array to colour by (default normal_force)")
    parser.add_argument("--state", type=Path, help="state file (default RUN_DIR/fiberdem.pvsm)")
    parser.add_argument("--no-gui", action="store_true", help="only write the state file")
    args = parser.parse_args(argv)
    state = args.state or args.run_dir / "fiberdem.pvsm"
    view = pv.CreateView("RenderView")
    view.ViewSize = [1200, 800]
    # pvpython makes no layout; a state without one opens as a blank window in the GUI.
    pv.AssignViewToLayout(view=view, layout=pv.CreateLayout("fiberdem"), hint=0)
    try:
        build(args.run_dir, args.array, view)
    except PipelineError as e:
        print(f"open_in_paraview.py: {e}", file=sys.stderr)
        return 2
    pv.SaveState(str(state))
    print(f"open_in_paraview: state {state}")
    if not args.no_gui:
        subprocess.Popen(["paraview", f"--state={state.resolve()}"])
    return 0


if globals().get("__file__") and __name__ == "__main__":
    status = command_line(sys.argv[1:])
    if status != 0:  # pvpython can crash in its clean-up after sys.exit(): see render.py
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
elif not globals().get("__file__"):
    gui()
