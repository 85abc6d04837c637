#!/usr/bin/python3
"""paraview/open_in_paraview.py in the real ParaView GUI, headless: `paraview
--script=.../open_in_paraview.py --exit` under xvfb-run, with the run directory in FIBERDEM_RUN
and the array in FIBERDEM_ARRAY, started from a scratch folder (so the script must find its
fiberdem_pipeline.py from ParaView's command line: the GUI gives a start-up script neither
__file__ nor arguments). It must build the pipeline on every output of a short cantilever run
and report the series' outputs, time span and colour range. The same build in pvpython glyphs
the spheres at the shown output only, not at every output (which made a 62-output run take
100 s to appear). ParaView's first-start Welcome dialog, which would wait for a click, is
switched off in a scratch settings folder. ParaView is installed by install-deps.sh: a missing
paraview or xvfb-run is a failure, not a skip."""

import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

from fiberdem_test import check, main, run, scratch, x_server_lost

STEPS = 3000
X_RETRIES = 3  # a busy machine now and then loses the connection to a fresh Xvfb

# pvpython PARAVIEW_DIR RUN: builds the GUI's pipeline (open_in_paraview.build) and reports the
# times at which the sphere glyph filter executed.
COUNT_GLYPHS = """
import sys
sys.path.insert(0, sys.argv[1])
from paraview import simple as pv
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
glyph, glyphed = pv.Glyph, []
def on_end(vtk_glyph, event):
    info = vtk_glyph.GetExecutive().GetOutputInformation(0)
    glyphed.append(info.Get(sddp.UPDATE_TIME_STEP()))
def counted_glyph(*args, **kwargs):
    g = glyph(*args, **kwargs)
    g.GetClientSideObject().AddObserver("EndEvent", on_end)
    return g
pv.Glyph = counted_glyph
import open_in_paraview
view = pv.CreateView("RenderView")
view.ViewSize = [800, 600]
p = open_in_paraview.build(sys.argv[2], "bending_moment", view)
print(f"glyphed at {glyphed} of {len(p.times)} outputs", flush=True)
import os
os._exit(0)  # pvpython 5.11 can crash in its clean-up once a view exists (see render.py)
"""


def paraview_version():
    p = subprocess.run(["xvfb-run", "-a", "paraview", "--version"], capture_output=True,
                       text=True, timeout=120)
    m = re.search(r"(\d+\.\d+\.\d+)", p.stdout + p.stderr)
    check(m is not None, f"paraview --version printed no version: {p.stdout}{p.stderr}")
    return m.group(1)


def test(exe, source):
    for tool in ("xvfb-run", "paraview"):
        check(shutil.which(tool) is not None,
              f"{tool} not found: scripts/install-deps.sh installs paraview and xvfb")
    with scratch() as tmp:
        tmp = Path(tmp)
        out = tmp / "cantilever"
        code, _, err = run(exe, "run", source / "examples/cantilever/scene.toml", "--out", out,
                           "--steps", STEPS, "-q")
        check(code == 0, f"fiberdem run failed ({code}): {err}")
        times = [float(d.get("timestep")) for d in
                 ET.parse(out / "particles.pvd").getroot().iter("DataSet")]

        # Settings of a fresh user, minus the Welcome dialog (Qt reads $XDG_CONFIG_HOME).
        config = tmp / "config" / "ParaView"
        config.mkdir(parents=True)
        (config / f"ParaView{paraview_version()}.ini").write_text(
            "[General]\nGeneralSettings.ShowWelcomeDialog=false\n")
        env = {**os.environ, "XDG_CONFIG_HOME": str(tmp / "config"), "FIBERDEM_RUN": str(out),
               "FIBERDEM_ARRAY": "bending_moment"}
        env.pop("FIBERDEM_PARAVIEW", None)
        script = (source / "paraview" / "open_in_paraview.py").resolve()
        for _ in range(X_RETRIES):
            p = subprocess.run(["xvfb-run", "-a", "paraview", f"--script={script}", "--exit"],
                               capture_output=True, text=True, cwd=tmp, env=env, timeout=600)
            if p.returncode == 0 or not x_server_lost(p.stderr):
                break
        report = [line for line in p.stdout.splitlines() if line.startswith("open_in_paraview")]
        print("\n".join(report))
        check(p.returncode == 0, f"paraview exited with {p.returncode}:\n{p.stdout}"
              f"{p.stderr[-3000:]}")
        check(len(report) == 1, f"open_in_paraview.py reported nothing:\n{p.stdout}"
              f"{p.stderr[-3000:]}")
        m = re.match(r"open_in_paraview: (.*): (\d+) outputs, t = (\S+) \.\. (\S+) s, (\w+) view, "
                     r"bending_moment in \[(\S+), (\S+)\]", report[0])
        check(m is not None, f"unexpected report: {report[0]}")
        check(Path(m.group(1)) == out, f"opened {m.group(1)}, not {out}")
        check(int(m.group(2)) == len(times), f"{m.group(2)} outputs, particles.pvd has "
              f"{len(times)}")
        check(abs(float(m.group(4)) - times[-1]) <= 1e-5 * times[-1],
              f"series ends at {m.group(4)} s, particles.pvd at {times[-1]} s")
        check(m.group(5) == "front", f"{m.group(5)} view of a fiber along x: expected front")
        lo, hi = float(m.group(6)), float(m.group(7))
        check(lo == 0.0 and hi > 0.0, f"bending moment range [{lo}, {hi}]: a magnitude starts "
              "at 0 and the clamped fiber bends")

        # Lazy: opening glyphs the shown output only, not every output of the series.
        (tmp / "count_glyphs.py").write_text(COUNT_GLYPHS)
        for _ in range(X_RETRIES):
            p = subprocess.run(["xvfb-run", "-a", "pvpython", str(tmp / "count_glyphs.py"),
                                str(source / "paraview"), str(out)],
                               capture_output=True, text=True, cwd=tmp, timeout=600)
            if p.returncode == 0 or not x_server_lost(p.stderr):
                break
        check(p.returncode == 0, f"count_glyphs.py failed ({p.returncode}):\n{p.stdout}"
              f"{p.stderr[-3000:]}")
        m = re.search(r"glyphed at (\[.*\]) of (\d+) outputs", p.stdout)
        check(m is not None, f"count_glyphs.py reported nothing:\n{p.stdout}{p.stderr[-3000:]}")
        print(m.group(0))
        glyphed = eval(m.group(1))
        check(int(m.group(2)) == len(times) >= 2, f"{m.group(2)} outputs, expected {len(times)}")
        check(len(glyphed) == 1 and abs(glyphed[0] - times[-1]) <= 1e-9 * times[-1],
              f"the spheres were glyphed at {glyphed} s: expected once, at the shown last "
              f"output {times[-1]} s")


if __name__ == "__main__":
    main(test)
