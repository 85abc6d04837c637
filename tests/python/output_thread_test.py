#!/usr/bin/python3
"""The output thread (issue 18, app/output/output_thread.hpp) changes no byte: a 1,200-sphere
pile with an output every 20 steps, written on the output thread and with --sync-output (each
state written before the loop goes on), on 1 and 2 threads, gives the same files byte for byte
(all but run.json, which holds timings). The last state read back with meshio holds the values
of the energy.csv row of its step (kinetic energy from the velocities and masses) and finite
arrays; the stored (uncompressed) blocks of the doubles and the compressed ones of the ids both
inflate (meshio reads every array)."""

import shutil
import subprocess
from pathlib import Path

import meshio
import numpy as np

from fiberdem_test import check, main, read_csv, run, scratch


def test(exe, source):
    with scratch() as tmp:
        tmp = Path(tmp)
        subprocess.run(["/usr/bin/python3", str(source / "bench/fiber_pile/make_fibers.py"), "100",
                        "12", "--seed", "3", "--out", str(tmp)], check=True, capture_output=True)
        scene = (source / "bench/fiber_pile/scene.toml").read_text()
        scene = scene.replace("output_interval = 0.0 ", "output_interval = 2.0e-5 ")
        check("output_interval = 2.0e-5" in scene, "scene.toml: no output_interval to replace")
        (tmp / "scene.toml").write_text(scene)
        outs = {}
        for mode in ("thread", "sync"):
            for threads in (1, 2):
                out = tmp / f"{mode}{threads}"
                extra = ["--sync-output"] if mode == "sync" else []
                code, _, err = run(exe, "run", tmp / "scene.toml", "--out", out, "--steps", 300,
                                   "--threads", threads, "--quiet", *extra)
                check(code == 0, f"{mode}, {threads} threads: exit {code}: {err[-400:]}")
                outs[(mode, threads)] = out
        reference = outs[("sync", 1)]
        files = sorted(f.name for f in reference.iterdir() if f.name != "run.json")
        check(sum(f.startswith("particles_") for f in files) == 16, f"files: {files}")
        for key, out in outs.items():
            names = sorted(f.name for f in out.iterdir() if f.name != "run.json")
            check(names == files, f"{key}: files {names} against {files}")
            for name in files:
                check((out / name).read_bytes() == (reference / name).read_bytes(),
                      f"{key}: {name} differs from the synchronous write")
        rows = read_csv(reference / "energy.csv")
        last = meshio.read(reference / "particles_000015.vtu")
        v, m = last.point_data["velocity"], last.point_data["mass"].reshape(-1)
        w = last.point_data["angular_velocity"]
        r = last.point_data["radius"].reshape(-1)
        kinetic = 0.5 * np.sum(m * np.sum(v * v, axis=1)) + \
            0.5 * np.sum(0.4 * m * r * r * np.sum(w * w, axis=1))
        check(abs(kinetic - rows[-1]["kinetic"]) <= 1e-9 * abs(rows[-1]["kinetic"]),
              f"kinetic energy from the file {kinetic} against energy.csv {rows[-1]['kinetic']}")
        check(np.array_equal(last.point_data["id"].reshape(-1), np.arange(1200)), "ids")
        for name, a in last.point_data.items():
            check(np.all(np.isfinite(a)), f"{name} not finite")
        bonds = meshio.read(reference / "bonds_000015.vtu")
        check(len(bonds.cells[0].data) == rows[-1]["intact_bonds"],
              f"{len(bonds.cells[0].data)} bond lines, {rows[-1]['intact_bonds']} intact bonds")
        print(f"{len(files)} files byte-identical on the output thread and synchronous, "
              f"1 and 2 threads; kinetic energy {kinetic:.6e} J as energy.csv")


if __name__ == "__main__":
    main(test)
