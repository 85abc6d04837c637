"""The ParaView pipeline for a fiberdem run directory, shared by render.py (pvbatch/pvpython) and
open_in_paraview.py (the ParaView GUI). Needs ParaView's Python (paraview.simple); tested with
ParaView 5.11.

A run directory holds particles.pvd, bonds.pvd and, with walls, walls.pvd (docs/output.md).
The pipeline:

  bonds.pvd ───── CellDatatoPointData ──┐
  particles.pvd ────────────────────────┴─ AppendAttributes ─ Glyph (sphere, 2 r): "spheres"
  bonds.pvd ───── ExtractSurface ─ Tube: "bonds"
  walls.pvd: surface, semi-transparent

Spheres are drawn at their true size, so on a chain of touching spheres the bond tubes inside
them are hidden; therefore a bond array also colours the spheres, each by the mean of the values
of its intact bonds (CellDatatoPointData on the bonds file, whose points are the sphere centres).
A particle array (velocity, force, ...; vectors by magnitude) colours the spheres only.
"""

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from paraview import simple as pv
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

# Units of the cell arrays of bonds_NNNNNN.vtu (docs/output.md), for the colour bar.
BOND_ARRAYS = {
    "normal_force": "N",
    "shear_force": "N",
    "bending_moment": "N m",
    "twist_moment": "N m",
    "strain": "-",
    "energy": "J",
    "bond_id": "-",
}
# Units of the point arrays of particles_NNNNNN.vtu.
PARTICLE_ARRAYS = {
    "velocity": "m/s",
    "angular_velocity": "rad/s",
    "force": "N",
    "torque": "N m",
    "radius": "m",
    "mass": "kg",
    "fiber_id": "-",
    "id": "-",
    "fixed": "-",
}

BACKGROUND = [1.0, 1.0, 1.0]
TEXT_COLOR = [0.1, 0.1, 0.1]
WALL_COLOR = [0.55, 0.6, 0.68]
WALL_OPACITY = 0.3
PLAIN_COLOR = [0.75, 0.75, 0.78]  # spheres or tubes not coloured by the array
TUBE_RADIUS_FRACTION = 0.3  # tube radius / smallest sphere radius
SCENE_HEIGHT_FRACTION = 0.8  # part of the picture height above the colour bar
MARGIN = 1.08  # the fitted scene's extent times this fills the picture
ISO_DIRECTION = (0.55, -1.0, 0.6)  # from the scene towards the camera in the "iso" view
VIEWS = ("auto", "iso", "top", "front", "side")
PLANAR_RATIO = 0.2  # auto: a scene thinner than this fraction of its size is seen face-on


class PipelineError(Exception):
    """A run directory or an option the pipeline cannot show; the message says why."""


def series_files(pvd):
    """{time [s]: file} of the data sets listed in a .pvd collection, in file order."""
    try:
        root = ET.parse(pvd).getroot()
    except (OSError, ET.ParseError) as e:
        raise PipelineError(f"{pvd}: cannot read the collection: {e}")
    files = {float(d.get("timestep")): Path(pvd).parent / d.get("file")
             for d in root.iter("DataSet")}
    if not files:
        raise PipelineError(f"{pvd}: lists no data set")
    return files


def series_times(pvd):
    """The simulation times [s] listed in a .pvd collection, in file order."""
    return list(series_files(pvd))


def read_vtu(path):
    """One .vtu file through VTK's own reader, outside ParaView's pipeline: the colour range and
    the camera need every output's values, and reading them through the pipeline's proxies
    costs several times as much in the GUI."""
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    return reader.GetOutput()


def check_run_dir(run_dir):
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise PipelineError(f"{run_dir}: not a directory (give a fiberdem run directory, the "
                            "--out of `fiberdem run`)")
    for name in ("particles.pvd", "bonds.pvd"):
        if not (run_dir / name).is_file():
            partial = Path(str(run_dir) + ".partial")
            hint = f" ({partial} exists: the run is still going)" if partial.exists() else ""
            raise PipelineError(f"{run_dir}: no {name}{hint}")
    return run_dir


class FiberdemPipeline:
    """Readers, filters and displays for one run directory in one render view."""

    def __init__(self, run_dir, view, array="normal_force", sphere_resolution=None):
        self.run_dir = check_run_dir(run_dir)
        self.view = view
        self.particle_files = series_files(self.run_dir / "particles.pvd")
        self.bond_files = series_files(self.run_dir / "bonds.pvd")
        self.times = list(self.particle_files)

        self.particles = pv.PVDReader(registrationName="particles.pvd",
                                      FileName=str(self.run_dir / "particles.pvd"))
        self.bonds = pv.PVDReader(registrationName="bonds.pvd",
                                  FileName=str(self.run_dir / "bonds.pvd"))
        self.walls = None
        if (self.run_dir / "walls.pvd").is_file():
            self.walls = pv.PVDReader(registrationName="walls.pvd",
                                      FileName=str(self.run_dir / "walls.pvd"))

        # The arrays the files carry (a newer fiberdem may write more than the tables above).
        self.particles.UpdatePipeline(self.times[0])
        self.bonds.UpdatePipeline(self.times[0])
        bond_arrays = list(self.bonds.CellData.keys())
        particle_arrays = list(self.particles.PointData.keys())
        self.array = array
        if array in bond_arrays:
            self.association, info = "CELLS", self.bonds.CellData[array]
        elif array in particle_arrays:
            self.association, info = "POINTS", self.particles.PointData[array]
        else:
            raise PipelineError(f"--array {array}: no such array; bond arrays: "
                                f"{', '.join(bond_arrays)}; particle arrays: "
                                f"{', '.join(particle_arrays)}")
        self.vector = info.GetNumberOfComponents() > 1  # coloured by magnitude

        # Spheres: the particle arrays plus each bond array averaged onto its two spheres.
        bond_means = pv.CellDatatoPointData(registrationName="bond values on spheres",
                                            Input=self.bonds)
        bond_means.ProcessAllArrays = 1
        sphere_data = pv.AppendAttributes(registrationName="sphere data",
                                          Input=[self.particles, bond_means])
        self.spheres = pv.Glyph(registrationName="spheres", Input=sphere_data,
                                GlyphType="Sphere")
        self.spheres.ScaleArray = ["POINTS", "radius"]
        self.spheres.ScaleFactor = 2.0  # the unit glyph has diameter 1: diameter = 2 radius
        self.spheres.OrientationArray = ["POINTS", "No orientation array"]
        self.spheres.GlyphMode = "All Points"
        n = self._sphere_count()
        # Fewer facets for more spheres: the glyphs of one output and their first render cost
        # in proportion to the facets (2400 spheres at 20 x 14: 1.2 M triangles, seconds).
        theta, phi = sphere_resolution or ((20, 14) if n <= 1000 else
                                           (12, 8) if n <= 20000 else (8, 6))
        self.spheres.GlyphType.ThetaResolution = theta
        self.spheres.GlyphType.PhiResolution = phi

        # Bonds: tubes along the lines between sphere centres.
        self.tubes = pv.Tube(registrationName="bonds",
                             Input=pv.ExtractSurface(Input=self.bonds))
        self.tubes.Radius = TUBE_RADIUS_FRACTION * self._smallest_radius()
        self.tubes.NumberofSides = 12

        self._show()

    # -- set-up -------------------------------------------------------------------------------

    def _sphere_count(self):
        self.particles.UpdatePipeline(self.times[0])
        return self.particles.GetDataInformation().GetNumberOfPoints()

    def _smallest_radius(self):
        self.particles.UpdatePipeline(self.times[0])
        r = self.particles.PointData["radius"].GetRange()[0]
        return r if r > 0 else 1e-3

    def _show(self):
        view = self.view
        # Show() glyphs the spheres at the view's time: make it the last output, which both
        # scripts show first (the glyphs of one output of a large run take seconds and 100s of MB).
        # The animation scene is set up here, before anything is shown: set up later (in the
        # GUI) it moves to the first output and glyphs that too.
        scene = pv.GetAnimationScene()
        scene.UpdateAnimationUsingDataTimeSteps()
        scene.AnimationTime = self.times[-1]
        view.ViewTime = self.times[-1]
        view.OrientationAxesVisibility = 0
        if hasattr(view, "UseColorPaletteForBackground"):
            view.UseColorPaletteForBackground = 0
        view.Background = BACKGROUND

        self.lut = pv.GetColorTransferFunction(self.array)
        self.lut.AutomaticRescaleRangeMode = "Never"
        title = self.array.replace("_", " ")
        unit = BOND_ARRAYS.get(self.array) or PARTICLE_ARRAYS.get(self.array) or "-"

        self.sphere_display = pv.Show(self.spheres, view)
        self.tube_display = pv.Show(self.tubes, view)
        sphere_color = ("POINTS", self.array, "Magnitude") if self.vector else ("POINTS",
                                                                                self.array)
        pv.ColorBy(self.sphere_display, sphere_color)
        self.sphere_display.LookupTable = self.lut
        if self.association == "CELLS":
            pv.ColorBy(self.tube_display, ("CELLS", self.array))
            self.tube_display.LookupTable = self.lut
        else:
            self.tube_display.ColorArrayName = ["POINTS", ""]
            self.tube_display.DiffuseColor = PLAIN_COLOR
            self.tube_display.AmbientColor = PLAIN_COLOR
        for d in (self.sphere_display, self.tube_display):
            d.Specular = 0.3

        if self.walls is not None:
            self.wall_display = pv.Show(self.walls, view)
            self.wall_display.ColorArrayName = ["POINTS", ""]
            self.wall_display.DiffuseColor = WALL_COLOR
            self.wall_display.AmbientColor = WALL_COLOR
            self.wall_display.Opacity = WALL_OPACITY

        self.sphere_display.SetScalarBarVisibility(view, True)
        bar = pv.GetScalarBar(self.lut, view)
        bar.Title = f"{title} [{unit}]" if unit != "-" else title
        bar.ComponentTitle = "magnitude" if self.vector else ""
        bar.TitleColor = TEXT_COLOR
        bar.LabelColor = TEXT_COLOR
        bar.TitleFontSize = 15
        bar.LabelFontSize = 14
        bar.Orientation = "Horizontal"
        bar.WindowLocation = "Lower Center"
        bar.ScalarBarLength = 0.5
        bar.AutomaticLabelFormat = 0
        bar.AddRangeLabels = 1
        bar.DrawTickLabels = 1
        self.bar = bar

        self.clock = pv.AnnotateTime(registrationName="time")
        self.clock.Format = "t = {time:.4g} s"
        clock_display = pv.Show(self.clock, view)
        clock_display.WindowLocation = "Upper Left Corner"
        clock_display.FontSize = 16
        clock_display.Color = TEXT_COLOR
        # The first Render() of paraview.simple would reset the camera that fit_camera sets (and
        # render twice): not here, and not later.
        pv._DisableFirstRenderCameraReset()

    # -- time, colours, camera ----------------------------------------------------------------

    def snap_time(self, t):
        """The output time closest to t [s]; raises if t lies outside the series."""
        first, last = self.times[0], self.times[-1]
        slack = 1e-9 * max(abs(last), 1e-30)
        if t < first - slack or t > last + slack:
            raise PipelineError(f"--time {t:g} s: outside the series, which runs from {first:g} "
                                f"to {last:g} s ({len(self.times)} outputs)")
        return min(self.times, key=lambda s: abs(s - t))

    def set_time(self, t):
        self.view.ViewTime = t
        for source in (self.particles, self.bonds, self.spheres, self.tubes):
            source.UpdatePipeline(t)

    def value_range(self, times):
        """Smallest and largest value of the array (magnitude of a vector) over `times`."""
        lo, hi = math.inf, -math.inf
        cells = self.association == "CELLS"
        for t in times:
            grid = read_vtu((self.bond_files if cells else self.particle_files)[t])
            array = (grid.GetCellData() if cells else grid.GetPointData()).GetArray(self.array)
            if array is None or array.GetNumberOfTuples() == 0:
                continue
            a, b = array.GetFiniteRange(-1 if self.vector else 0)
            if a <= b:  # a bonds file without intact bonds holds NaN only: no range
                lo, hi = min(lo, a), max(hi, b)
        if not math.isfinite(lo):
            lo, hi = 0.0, 0.0
        return lo, hi

    def set_range(self, lo, hi):
        """A signed range gets a diverging map symmetric about 0, a one-signed one a sequential
        map starting at 0 when its near end is within 1 % of 0 (magnitudes); a zero-width range
        is widened so the map stays defined."""
        if 0.0 <= lo < 0.01 * hi:
            lo = 0.0
        elif 0.01 * lo > hi >= 0.0 and lo < 0.0:
            hi = 0.0
        if lo < 0.0 < hi:
            m = max(-lo, hi)
            lo, hi = -m, m
            self.lut.ApplyPreset("Cool to Warm", True)
        else:
            self.lut.ApplyPreset("Viridis (matplotlib)", True)
        # An array that is zero everywhere (a run's first output) has no scale to show.
        self.bar.Visibility = int(hi > lo or hi != 0.0)
        if hi - lo <= 1e-12 * max(abs(lo), abs(hi), 1e-300):
            pad = max(abs(hi), 1e-30) * 1e-3 if hi != 0.0 else 1e-30
            lo, hi = lo - pad, hi + pad
        self.lut.RescaleTransferFunction(lo, hi)
        m = max(abs(lo), abs(hi))
        self.bar.LabelFormat = self.bar.RangeLabelFormat = ("%-#.3g" if 1e-2 <= m < 1e4
                                                           else "%-#.2e")
        opacity = pv.GetOpacityTransferFunction(self.array)
        opacity.RescaleTransferFunction(lo, hi)
        return lo, hi

    def sphere_bounds(self, times):
        """Bounding box [xmin, xmax, ymin, ymax, zmin, zmax] of the spheres over `times` [m]: the
        sphere centres' box widened by the largest radius. From the particles files alone, so no
        output is glyphed for it (glyphing every output made the GUI slow to open)."""
        box = [math.inf, -math.inf] * 3
        for t in times:
            grid = read_vtu(self.particle_files[t])
            radius = grid.GetPointData().GetArray("radius")
            if grid.GetNumberOfPoints() == 0 or radius is None:
                continue
            b = grid.GetBounds()
            r = max(radius.GetRange()[1], 0.0)
            for k in range(3):
                box[2 * k] = min(box[2 * k], b[2 * k] - r)
                box[2 * k + 1] = max(box[2 * k + 1], b[2 * k + 1] + r)
        if not math.isfinite(box[0]):  # no sphere at these times
            box = [-1e-3, 1e-3] * 3
        return box

    def fit_camera(self, box, width, height, view_name="auto"):
        """Parallel projection looking at `box` from the named direction, scaled so the box fills
        the part of the picture above the colour bar. Returns the view name used."""
        extent = [box[1] - box[0], box[3] - box[2], box[5] - box[4]]
        if view_name == "auto":
            thinnest = min(range(3), key=lambda k: extent[k])
            view_name = "iso"
            if extent[thinnest] < PLANAR_RATIO * max(extent):
                view_name = ("side", "front", "top")[thinnest]
        direction, up = {
            "iso": (ISO_DIRECTION, (0.0, 0.0, 1.0)),
            "top": ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0)),
            "front": ((0.0, -1.0, 0.0), (0.0, 0.0, 1.0)),
            "side": ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
        }[view_name]
        d = _normalised(direction)
        right = _normalised(_cross(up, d))
        up = _cross(d, right)
        centre = [0.5 * (box[2 * k] + box[2 * k + 1]) for k in range(3)]
        corners = [(x, y, z) for x in box[0:2] for y in box[2:4] for z in box[4:6]]
        along_right = [_dot(c, right) for c in corners]
        along_up = [_dot(c, up) for c in corners]
        along_d = [_dot(c, d) for c in corners]
        w = max(along_right) - min(along_right)
        h = max(along_up) - min(along_up)
        depth = max(along_d) - min(along_d)
        size = max(w, h, depth, 1e-9)

        # Half the picture height [m]: the scene fills the part above the bar, with a margin.
        scale = 0.5 * MARGIN * max(h / SCENE_HEIGHT_FRACTION, w * height / width, 1e-9)
        # Move the scene up so that it is centred in the part above the colour bar.
        shift = (1.0 - SCENE_HEIGHT_FRACTION) * scale
        focal = [centre[k] - shift * up[k] for k in range(3)]
        distance = 4.0 * size
        view = self.view
        view.CameraParallelProjection = 1
        view.CameraFocalPoint = focal
        view.CameraPosition = [focal[k] + distance * d[k] for k in range(3)]
        view.CameraViewUp = list(up)
        view.CameraParallelScale = scale
        return view_name


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _normalised(a):
    n = math.sqrt(_dot(a, a))
    return tuple(x / n for x in a)
