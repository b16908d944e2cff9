"""The measurement commands of ``granulex``: camera-window, measure, synth, track (Chapter 6).

Each handler reads its options (all given as text, read here so that a bad value is one
OptionError naming the option: exit code 2), runs, prints a short report and returns 0.
``add_arguments(name, parser)`` declares the options of each command for granulex.apps.cli.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ...core.errors import OptionError
from ..paths import output_directory
from . import options as opt


def add_arguments(name: str, p) -> None:
    """The options of command ``name`` on the argparse parser ``p`` (values are read later)."""
    if name == "camera-window":
        p.add_argument("source", nargs="?", help="a scene or solution directory; with --y-over-H its state there")
        p.add_argument("--y-over-H", dest="y_over_H", help="the point of SOURCE, y/H in [0, 1]")
        p.add_argument("--u-over-U", dest="u_over_U", help="mean velocity u_x/U (without SOURCE)")
        p.add_argument("--sqrtT-over-U", dest="sqrtT_over_U", help="√T/U (without SOURCE)")
        p.add_argument("--nu", help="volume fraction ν (without SOURCE)")
        p.add_argument("--diameter-px", required=True, help="sphere diameter in pixels, d/p")
        p.add_argument("--tracking-limit", required=True, help="L_tr/d, the longest displacement tracked per frame")
        p.add_argument("--tolerance", default="0.1", help="largest relative error in T_xx (default 0.1)")
        p.add_argument("--speed", help="U with its unit, for frames per second (e.g. '0.8 m/s')")
        p.add_argument("--diameter", help="d with its unit, for frames per second (e.g. '2 mm')")
        p.add_argument("--window", default="circle", help="tracking window: circle (6.5) or rectangle (6.7)")
        p.add_argument("--criterion", default="each", help="each (every error alone, the thesis's) or combined")
    elif name == "measure":
        p.add_argument("source", help="a scene (example name or TOML path) or a solution directory")
        p.add_argument("--frame-rate", required=True, help="frame rate with its unit, e.g. '1000/s'")
        p.add_argument("--pixel-size", required=True, help="pixel size with its unit, e.g. '0.049 mm'")
        p.add_argument("--tracking-limit", required=True, help="L_tr/d, e.g. 0.25")
        p.add_argument("--strip", help="strip width with its unit (default one sphere diameter)")
        p.add_argument("--effective-pixel", help="the centres' effective resolution p′ (default the pixel size)")
        p.add_argument("--window", default="circle", help="tracking window: circle (6.5) or rectangle (6.7)")
        p.add_argument("--collisions", default="single", help="single (6.30), poisson or none")
        p.add_argument("--frames", help="number of frames: adds the 80%% intervals (6.31)-(6.32)")
        p.add_argument("--view-width", help="width of the field of view with its unit (default 400 pixels)")
        p.add_argument("--points", help="grid intervals when SOURCE is a scene")
        p.add_argument("--out", help="output directory (default granulex-out/NAME-measured)")
    elif name == "synth":
        p.add_argument("source", help="a scene, a solution directory, a CSV of trajectories (t_s, id, x_m, y_m[, z_m]), "
                                      "or a LAMMPS dump (*.dump, *.lammpstrj, or a granulex dem --dump-every directory)")
        p.add_argument("--frames", required=True, help="number of frames")
        p.add_argument("--out", required=True, help="output directory")
        p.add_argument("--frame-rate", default="1000/s", help="frame rate with its unit (default 1000/s)")
        p.add_argument("--pixel-size", help="pixel size with its unit (or --diameter-px)")
        p.add_argument("--diameter-px", help="pixels per sphere diameter (default 34)")
        p.add_argument("--width-px", help="image width in pixels (default 400)")
        p.add_argument("--noise", default="3", help="sensor noise, grey levels rms (default 3)")
        p.add_argument("--blur", default="0.6", help="optics blur, Gaussian σ in pixels (default 0.6)")
        p.add_argument("--seed", default="1", help="random seed (default 1)")
        p.add_argument("--collisions", default="contact", help="contact (hard spheres), poisson (7.9) or none")
        p.add_argument("--diameter", help="sphere diameter with its unit, for a trajectory CSV (or a dump without "
                                          "its sidecar)")
        p.add_argument("--length-unit", help="a LAMMPS dump's length unit in SI, e.g. '1 mm' (default: its sidecar)")
        p.add_argument("--timestep", help="a LAMMPS dump's time step in SI, e.g. '1e-5 s' (default: its sidecar)")
        p.add_argument("--points", help="grid intervals when SOURCE is a scene")
    elif name == "track":
        p.add_argument("frames_dir", metavar="FRAMES_DIR", help="directory of greyscale frames (PNG, TIFF)")
        p.add_argument("--diameter-px", required=True, help="sphere diameter in pixels")
        p.add_argument("--tracking-limit", required=True, help="L_tr/d, the longest displacement linked per frame")
        p.add_argument("--out", required=True, help="output directory")
        p.add_argument("--linker", default="nearest", help="nearest (§6.1 step 5) or trackpy")
        p.add_argument("--strip", help="strip width: a length ('1 mm') or pixels ('30 px'); default one diameter")
        p.add_argument("--pixel-size", help="pixel size with its unit (default: camera.json)")
        p.add_argument("--frame-rate", help="frame rate with its unit (default: camera.json)")
        p.add_argument("--rescan-every", default="1", help="search only near tracked spheres, all of the image every "
                                                           "K frames (default 1: every frame)")
        p.add_argument("--refine", default="fit", help="fit (sub-pixel circle fit) or none (whole-pixel centres)")
        p.add_argument("--match-threshold", default="0.75", help="fraction of an outline that must coincide (0.75)")
        p.add_argument("--overlay-frame", help="frame drawn in overlay.png (default the last)")
    else:
        raise ValueError(name)


def _quiet(args) -> bool:
    return bool(getattr(args, "quiet", False))


def camera_window_command(args) -> int:
    from .camera import camera_window
    from .profile import FlowProfile

    kw = dict(diameter_px=opt.positive("--diameter-px", args.diameter_px, "the sphere diameter in pixels"),
              tracking_limit=opt.positive("--tracking-limit", args.tracking_limit, "the tracking limit L_tr/d"),
              tolerance=opt.fraction("--tolerance", args.tolerance, "a relative tolerance in (0, 1)"),
              window=opt.choice("--window", args.window, ("circle", "rectangle")),
              criterion=opt.choice("--criterion", args.criterion, ("each", "combined")))
    if args.source is not None:
        if args.y_over_H is None:
            raise OptionError("--y-over-H", None, "the point of SOURCE where the state is taken, y/H in [0, 1]")
        for name in ("u_over_U", "sqrtT_over_U", "nu"):
            if getattr(args, name) is not None:
                raise OptionError(f"--{name.replace('_', '-')}", getattr(args, name), "no state with SOURCE "
                                                                                    "(it comes from the solution)")
        y = opt.number("--y-over-H", args.y_over_H, "y/H", low=0.0, high=1.0)
        prof = FlowProfile.load(args.source)
        u, T, nu, _ = prof.at(y * prof.H)
        state = dict(u_over_U=float(u) / prof.U, sqrtT_over_U=float(np.sqrt(T)) / prof.U, nu=float(nu))
        r = camera_window(**state, **kw, speed=f"{prof.U!r} m/s", diameter=f"{prof.diameter!r} m",
                          radial_distribution=prof.radial_distribution)
        print(f"{prof.title or args.source} at y/H = {y:g}")
    else:
        missing = [f"--{n.replace('_', '-')}" for n in ("u_over_U", "sqrtT_over_U", "nu") if getattr(args, n) is None]
        if missing:
            raise OptionError(missing[0], None, "a state: --u-over-U, --sqrtT-over-U and --nu, or a SOURCE and "
                                               "--y-over-H")
        state = dict(u_over_U=opt.number("--u-over-U", args.u_over_U, "u_x/U, a number"),
                     sqrtT_over_U=opt.positive("--sqrtT-over-U", args.sqrtT_over_U, "√T/U"),
                     nu=opt.volume_fraction("--nu", args.nu))
        speed = None if args.speed is None else f"{opt.velocity('--speed', args.speed)!r} m/s"
        diameter = None if args.diameter is None else f"{opt.length('--diameter', args.diameter)!r} m"
        r = camera_window(**state, speed=speed, diameter=diameter, **kw)
    print(r.describe())
    return 0


def measure_command(args) -> int:
    from .camera import Camera, measure_solution

    cam = Camera.from_options(frame_rate=args.frame_rate, pixel_size=args.pixel_size,
                              tracking_limit=args.tracking_limit, strip=args.strip, window=args.window,
                              collisions=args.collisions, effective_pixel=args.effective_pixel,
                              names={"frame_rate": "--frame-rate", "pixel_size": "--pixel-size",
                                     "tracking_limit": "--tracking-limit", "strip": "--strip", "window": "--window",
                                     "collisions": "--collisions", "effective_pixel": "--effective-pixel"})
    frames = None if args.frames is None else opt.count("--frames", args.frames, "the number of frames")
    view = None if args.view_width is None else opt.length("--view-width", args.view_width)
    points = None if args.points is None else opt.count("--points", args.points, "grid intervals", minimum=4)
    out = output_directory("--out", args.out or Path("granulex-out") / (Path(str(args.source)).stem + "-measured"))
    m = measure_solution(args.source, cam, frames=frames, view_width=view, points=points)
    m.write(out)
    c = m.columns
    U_tr = cam.tracking_limit * m.profile.diameter * cam.frame_rate
    print(f"{m.profile.title or args.source}: F/F0 = {cam.frame_rate / m.profile.F0:.4g}, d/p = "
          f"{m.profile.diameter / cam.pixel_size:.4g}, U_tr = L_tr F = {U_tr:.4g} m/s")
    print("  y/H     u_x/U true  measured   T_xx/U² true  measured  (error)   tracked  α")
    for k in range(len(c["y_over_H"])):
        err = c["T_xx_measured_over_U2"][k] / c["T_xx_true_over_U2"][k] - 1.0
        print(f"  {c['y_over_H'][k]:.3f}   {c['u_x_true_over_U'][k]:.4f}      {c['u_x_measured_over_U'][k]:.4f}     "
              f"{c['T_xx_true_over_U2'][k]:.5f}       {c['T_xx_measured_over_U2'][k]:.5f}   ({100 * err:+.1f}%)  "
              f"{c['tracked_fraction'][k]:.3f}    {c['alpha'][k]:.3f}")
    for w in m.warnings:
        print(f"  warning: {w}")
    print(f"  wrote {out / 'measured.csv'}, {out / 'summary.json'}, {out / 'profiles.png'}")
    return 0


def synth_command(args) -> int:
    from .synth import synthesize

    points = None if args.points is None else opt.count("--points", args.points, "grid intervals", minimum=4)
    cam = synthesize(args.source, output_directory("--out", args.out), frames=args.frames, frame_rate=args.frame_rate,
                     pixel_size=args.pixel_size,
                     diameter_px=args.diameter_px, width_px=args.width_px, noise=args.noise, blur=args.blur,
                     seed=args.seed, collisions=args.collisions, diameter=args.diameter, points=points,
                     quiet=_quiet(args), length_unit=args.length_unit, timestep=args.timestep)
    out = Path(args.out)
    print(f"{cam['frames']} frames of {cam['width_px']} × {cam['height_px']} pixels, p = {1e3 * cam['pixel_size_m']:.4g} "
          f"mm (d/p = {cam['diameter_px']:.4g}), F = {cam['frame_rate_per_s']:.4g}/s"
          + (f" (F/F0 = {cam['F_over_F0']:.4g})" if cam.get("F_over_F0") else ""))
    print(f"  wrote {out}/frame_*.png, {out / 'truth.csv'}, {out / 'camera.json'}")
    return 0


def track_command(args) -> int:
    from .track import track
    from .validate import compare_detections

    r = track(args.frames_dir, output_directory("--out", args.out), diameter_px=args.diameter_px,
              tracking_limit=args.tracking_limit,
              linker=args.linker, strip=args.strip, pixel_size=args.pixel_size, frame_rate=args.frame_rate,
              rescan_every=args.rescan_every, refine=args.refine, match_threshold=args.match_threshold,
              overlay_frame=args.overlay_frame, quiet=_quiet(args))
    s = r.summary
    print(f"{s['frames']} frames: {s['detections_per_frame']:.1f} spheres per frame, {s['trajectories']} trajectories "
          f"(mean {s['mean_trajectory_length_frames']:.1f} frames), {s['velocity_samples']} velocity samples, "
          f"{s['frames_per_second_processed']:.1f} frames/s")
    truth = Path(args.frames_dir) / "truth.csv"
    if truth.is_file():
        print("  against truth.csv: " + compare_detections(r.out / "tracks.csv", truth, float(args.diameter_px)).describe())
    print(f"  wrote {r.out / 'tracks.csv'}, {r.out / 'strips.csv'}, {r.out / 'summary.json'}, {r.out / 'overlay.png'}")
    return 0


COMMANDS = {"camera-window": camera_window_command, "measure": measure_command, "synth": synth_command,
            "track": track_command}

