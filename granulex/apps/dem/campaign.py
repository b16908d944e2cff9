"""The DEM validation campaign of docs/validation.md: the cells, how long each runs, and where
their reduced data go (granulex/validation_data/<case>/, profiles and wall stresses only).

    python -m granulex.apps.dem.campaign [CASE ...] [--work DIR]

runs each case with ``granulex dem`` (one MPI rank; run it under ``nice``) into ``DIR/<case>``
and copies ``dem_profiles.csv`` and ``dem_summary.json`` into the data package.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from importlib import resources
from pathlib import Path

#: case -> granulex dem options; the scenes are granulex/validation_data/<case>.toml. Sized for
#: a shared 2-core machine at nice 10 (about 450-600 flow spheres, 500-600 σ/U); the denser
#: sphere cells use a softer contact (impact speed 0.35 U for 0.1 % σ), the hotter ones (dilute,
#: or nearly elastic), where impacts are faster, the default 0.5 U; the largest overlap measured is in each summary.
SPHERES = {"time": 500, "particles": 450, "impact_speed": 0.35}
HOT = {"time": 500, "particles": 450, "impact_speed": 0.5}  # hotter cells: faster impacts
CASES = {
    "square_e090_nu30": SPHERES,
    "square_e080_nu30": SPHERES,
    "square_e095_nu30": HOT,
    "square_e090_nu10": HOT,
    "square_e090_nu20": HOT,
    "square_e090_nu40": SPHERES,
    "square_e090_nu30_mu010": SPHERES,
    "hexagonal_e090_nu30": SPHERES,
    "cylinders_e090_nu30": {"time": 600, "particles": 600},
    "cylinders_e080_nu20": {"time": 600, "particles": 600},
}
EQUILIBRATE = 0.4
KEPT = ("dem_profiles.csv", "dem_summary.json")


def data_dir() -> Path:
    return Path(str(resources.files("granulex.validation_data")))


def scene_path(case: str) -> Path:
    return data_dir() / f"{case}.toml"


def dem_arguments(case: str, out) -> list[str]:
    opts = CASES[case]
    args = ["dem", str(scene_path(case)), "--out", str(out), "--time", str(opts["time"]),
            "--particles", str(opts["particles"]), "--equilibrate", str(EQUILIBRATE)]
    if "impact_speed" in opts:
        args += ["--impact-speed", str(opts["impact_speed"])]
    return args


def reduce_again(case: str, out: Path) -> int:
    """Reduce a finished run again from its blocks (after a change to the reduction), with the
    cell description rebuilt from the case's scene."""
    import json

    from ...io.scene import load_scene
    from .reduce import reduce, write
    from .setup import case_from_scene

    record = json.loads((out / "dem_blocks.json").read_text())
    opts = CASES[case]
    cell = case_from_scene(load_scene(scene_path(case)), particles=opts["particles"],
                           impact_speed=opts.get("impact_speed", 0.5)).describe()
    if cell["flow_spheres"] != record["case"]["flow_spheres"]:
        print(f"{case}: the run in {out} is not this case's cell", file=sys.stderr)
        return 2
    record["case"] = cell
    (out / "dem_blocks.json").write_text(json.dumps(record))
    provenance = json.loads((out / "dem_summary.json").read_text()).get("provenance", {})
    relative = f"granulex/validation_data/{case}.toml"  # as in the repository, not this machine's paths
    args = dem_arguments(case, "DIR")
    args[1] = relative
    provenance.update(command="granulex " + " ".join(args), scene=relative)
    write(reduce(record), record, out, provenance)
    return 0


def main(argv=None) -> int:
    from ..cli import main as cli_main

    p = argparse.ArgumentParser(prog="python -m granulex.apps.dem.campaign", description=__doc__.splitlines()[0])
    p.add_argument("cases", nargs="*", default=list(CASES), help="cases to run (default: all)")
    p.add_argument("--work", default="dem-campaign", help="directory for the full runs (default dem-campaign/)")
    p.add_argument("--data", default=None, help="where the reduced data go (default: the package's validation_data)")
    p.add_argument("--reduce-only", action="store_true",
                   help="do not run: reduce the runs already in --work again (their dem_blocks.json)")
    args = p.parse_args(argv)
    unknown = [c for c in args.cases if c not in CASES]
    if unknown:
        print(f"unknown case(s) {', '.join(unknown)}; known: {', '.join(CASES)}", file=sys.stderr)
        return 2
    target = Path(args.data) if args.data else data_dir()
    failed = []
    for case in args.cases:  # a failed case is reported and the others still run
        out = Path(args.work) / case
        code = reduce_again(case, out) if args.reduce_only else cli_main(dem_arguments(case, out))
        if code:
            failed.append(case)
            continue
        (target / case).mkdir(parents=True, exist_ok=True)
        for name in KEPT:
            shutil.copyfile(out / name, target / case / name)
    if failed:
        print(f"campaign: {len(failed)} of {len(args.cases)} cases failed: {', '.join(failed)}", file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
