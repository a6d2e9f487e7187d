#!/usr/bin/env python3
"""What-if sweep of WheelsetTrackStability.fmu with fmpy: traction angle x friction coefficient.

The FMU (DESIGN.md section 6, docs/fmu.md) analyses, at every fmi2DoStep, the operating point
given by its inputs at the end of the step. It keeps the prepared analysis (finite-element
model, real modes, projected matrices) between steps and rebuilds it only when a contact
angle, a normal force or a fixed parameter changes; a change of the friction state -- `mu`
(the one tunable parameter), a traction angle, a creep sign, a saturation -- only re-forms
the rank-one friction terms on the cached modes. A sweep over the traction angle alpha (both
wheels, 0 = lateral creep force, 90 = longitudinal) and mu at fixed contact angles and normal
forces therefore costs one model build and one small complex eigenproblem per point.

This script drives one FMU instance through fmpy's low-level API (`instantiate_fmu`, an
`FMU2Slave`): it sets the configuration, initialises at the first point, then for each point
sets `mu` and the inputs, does one step of 1 s and reads the outputs. It prints a table and
writes a CSV (one row per point, in the grid's canonical order: alpha outer, mu inner; floats
as Python's round-trip repr, so equal results give byte-equal files).

    cargo run --release -- fmu                      # writes target/fmu/WheelsetTrackStability.fmu
    python examples/python/fmpy_sweep.py --quick --config small.toml
    python examples/python/fmpy_sweep.py --alphas 0,15,30,45,60,75,90 --mus 0.2,0.3,0.4,0.5

`--config FILE.toml` is passed as the FMU's `configFile` String parameter (as an absolute
path) and, when the file sets `track.track_length_m`, that value is also set as the
`trackLength` parameter; every parameter set through fmi2Set* overrides the file's value
(docs/fmu.md, "The configuration rule"). `--set NAME=VALUE` sets further fixed inputs or Real
parameters (e.g. `--set contactAngleLow=3 --set normalForceHigh=86000`) for all points.

`examples/python/dask_sweep.py` runs the same sweep on a dask.distributed cluster, with the
same functions (`evaluate_points`, the per-process instance cache) and the same CSV.

Needs fmpy (`pip install fmpy`).
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import os
import re
import shutil
import sys
import threading
import time
from pathlib import Path

# The workspace root: examples/python/ -> ../..
ROOT = Path(__file__).resolve().parents[2]
DEFAULT_FMU = ROOT / "target" / "fmu" / "WheelsetTrackStability.fmu"

DEFAULT_ALPHAS = [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0]
DEFAULT_MUS = [0.2, 0.3, 0.4, 0.5, 0.6]
QUICK_ALPHAS = [0.0, 60.0]
QUICK_MUS = [0.3, 0.5]

# The CSV's columns: the point, its swept values, then FMU outputs under their FMU names.
OUTPUTS_INTEGER = ["nUnstable", "nModes"]
OUTPUTS_REAL = [
    "minDampingRatio",
    "frequencyAtMin",
    "wavelengthAtMin",
    "lowRailShareAtMin",
    "highRailShareAtMin",
]
SWEPT = ["mu", "tractionAngleHigh", "tractionAngleLow"]
COLUMNS = ["point"] + SWEPT + OUTPUTS_INTEGER + OUTPUTS_REAL

STEP_SIZE = 1.0


class SweepError(Exception):
    """A failure with a message for the user (missing file, FMU error, bad argument)."""


def fail(message: str) -> None:
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def import_fmpy():
    try:
        import fmpy  # noqa: F401
        from fmpy import extract, read_model_description
        from fmpy.simulation import instantiate_fmu
    except ImportError as e:
        raise SweepError(f"fmpy is not importable ({e}): pip install fmpy") from e
    return extract, read_model_description, instantiate_fmu


# ---------------------------------------------------------------------------------------
# The sweep's definition: the grid and the fixed settings.


def grid(alphas: list[float], mus: list[float]) -> list[dict]:
    """The points in canonical order (alpha outer, mu inner), each with its index."""
    points = []
    for alpha in alphas:
        for mu in mus:
            points.append(
                {
                    "point": len(points),
                    "mu": float(mu),
                    "tractionAngleHigh": float(alpha),
                    "tractionAngleLow": float(alpha),
                }
            )
    return points


def parse_floats(text: str, what: str) -> list[float]:
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise SweepError(f"{what}: {text!r} is not a comma-separated list of numbers")
    if not values or not all(math.isfinite(v) for v in values):
        raise SweepError(f"{what}: {text!r} needs at least one finite number")
    return values


def read_toml(path: Path) -> dict:
    try:
        import tomllib  # Python >= 3.11
    except ImportError:  # pragma: no cover - older Pythons
        try:
            import tomli as tomllib
        except ImportError:
            raise SweepError("reading --config needs Python >= 3.11 (tomllib) or tomli")
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except (OSError, ValueError) as e:
        raise SweepError(f"cannot read the config {path}: {e}")


def fixed_settings(config: str | None, sets: list[str]) -> tuple[str, tuple]:
    """The configFile value (absolute path or "") and the Real values set for every point.

    Returned as hashable values: they are the key of the per-process instance cache."""
    reals: dict[str, float] = {}
    config_file = ""
    if config:
        path = Path(config).expanduser().resolve()
        if not path.is_file():
            raise SweepError(f"the config file {path} does not exist")
        config_file = str(path)
        track_length = read_toml(path).get("track", {}).get("track_length_m")
        if track_length is not None:
            reals["trackLength"] = float(track_length)
    for item in sets:
        name, sep, value = item.partition("=")
        if not sep:
            raise SweepError(f"--set {item!r}: expected NAME=VALUE")
        if name.strip() in SWEPT:
            raise SweepError(f"--set {item!r}: {name.strip()} is swept (use --alphas, --mus)")
        try:
            reals[name.strip()] = float(value)
        except ValueError:
            raise SweepError(f"--set {item!r}: {value!r} is not a number")
    return config_file, tuple(sorted(reals.items()))


def check_fmu(fmu: str | os.PathLike) -> str:
    path = Path(fmu).expanduser().resolve()
    if not path.is_file():
        raise SweepError(
            f"the FMU {path} does not exist: package it with `cargo run --release -- fmu` "
            f"(writes target/fmu/WheelsetTrackStability.fmu) or pass --fmu PATH"
        )
    return str(path)


# ---------------------------------------------------------------------------------------
# One FMU instance, reused across points.


_LOGGED: set = set()


def _log_to_stderr(component_environment, instance_name, status, category, message):
    """The FMU's log (warnings and errors; logEvents is off) on stderr, each kind of warning
    once per process: a solver doubt about the cached modes recurs at every step."""
    label = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]
    label = label[status] if 0 <= status < len(label) else str(status)
    text = message.decode("utf-8", "replace") if isinstance(message, bytes) else str(message)
    name = instance_name.decode("utf-8", "replace") if isinstance(instance_name, bytes) else instance_name
    # "fmi2DoStep: reason" and "fmi2ExitInitializationMode: reason" are the same reason, and
    # so are reasons that differ only in their numbers.
    key = (status, re.sub(r"[-+]?\d[\d.eE+-]*", "#", text.split(": ", 1)[-1]))
    if status == 1 and key in _LOGGED:
        return
    _LOGGED.add(key)
    again = " (later warnings of this kind not shown)" if status == 1 else ""
    print(f"[{label}] {name} (pid {os.getpid()}): {text}{again}", file=sys.stderr, flush=True)


class Sweeper:
    """An initialised FMU2Slave at fixed settings; `evaluate(point)` does one step per point.

    The first point is analysed at fmi2ExitInitializationMode (the model build); a step
    with the same inputs then keeps those outputs without solving, so every point costs
    one analysis."""

    def __init__(self, fmu: str, config_file: str, reals: tuple, first_point: dict):
        extract, read_model_description, instantiate_fmu = import_fmpy()
        self.fmu_path = fmu
        self.md = read_model_description(fmu)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        kinds = {v.name: (v.type, v.causality) for v in self.md.modelVariables}
        for name, _ in reals:
            if name not in self.vr:
                raise SweepError(f"the FMU has no variable {name!r}")
            if kinds[name][0] != "Real" or kinds[name][1] not in ("parameter", "input"):
                raise SweepError(f"{name!r} is not a Real parameter or input of the FMU")
        self.unzipdir = extract(fmu)
        self.instance = None
        try:
            self.instance = instantiate_fmu(
                self.unzipdir, self.md, fmi_type="CoSimulation", logger=_log_to_stderr
            )
            inst = self.instance
            inst.setupExperiment(startTime=0.0)
            if config_file:
                inst.setString([self.vr["configFile"]], [config_file])
            if reals:
                inst.setReal([self.vr[n] for n, _ in reals], [v for _, v in reals])
            inst.enterInitializationMode()
            self._set_point(first_point)
            t0 = time.perf_counter()
            inst.exitInitializationMode()  # reads the config, builds the model, analyses
            self.build_seconds = time.perf_counter() - t0
        except Exception as e:
            self.close()
            if isinstance(e, SweepError):
                raise
            raise SweepError(f"initialising {fmu}: {e} (the FMU's log above says why)") from e
        self.time = 0.0
        self.points_done = 0

    def _set_point(self, point: dict) -> None:
        self.instance.setReal([self.vr[n] for n in SWEPT], [point[n] for n in SWEPT])

    def evaluate(self, point: dict) -> dict:
        inst = self.instance
        try:
            self._set_point(point)
            inst.doStep(currentCommunicationPoint=self.time, communicationStepSize=STEP_SIZE)
            self.time += STEP_SIZE
            ints = inst.getInteger([self.vr[n] for n in OUTPUTS_INTEGER])
            reals = inst.getReal([self.vr[n] for n in OUTPUTS_REAL])
        except Exception as e:
            raise SweepError(f"point {point}: {e} (the FMU's log above says why)") from e
        self.points_done += 1
        row = dict(point)
        row.update({n: int(v) for n, v in zip(OUTPUTS_INTEGER, ints)})
        row.update({n: float(v) for n, v in zip(OUTPUTS_REAL, reals)})
        return row

    def close(self) -> None:
        if self.instance is not None:
            try:
                self.instance.terminate()
            except Exception:
                pass
            try:
                self.instance.freeInstance()
            except Exception:
                pass
            self.instance = None
        if getattr(self, "unzipdir", None):
            shutil.rmtree(self.unzipdir, ignore_errors=True)
            self.unzipdir = None


# One Sweeper per (FMU, configFile, fixed Reals, thread) in this process: under dask each
# worker process keeps its own, built at its first chunk and reused by every later one (an
# FMI instance is used by one thread at a time, hence the thread in the key).
_SWEEPERS: dict[tuple, Sweeper] = {}


def evaluate_points(fmu: str, config_file: str, reals: tuple, points: list[dict]) -> dict:
    """Evaluates `points` on this process's cached instance; returns the rows and timings."""
    if not points:
        return {"rows": [], "build_seconds": 0.0, "seconds": 0.0, "pid": os.getpid()}
    t0 = time.perf_counter()
    key = (fmu, config_file, reals, threading.get_ident())
    sweeper = _SWEEPERS.get(key)
    built = sweeper is None
    if built:
        sweeper = Sweeper(fmu, config_file, reals, points[0])
        _SWEEPERS[key] = sweeper
    rows = [sweeper.evaluate(p) for p in points]
    return {
        "rows": rows,
        "build_seconds": sweeper.build_seconds if built else 0.0,
        "seconds": time.perf_counter() - t0,
        "pid": os.getpid(),
    }


def close_all() -> int:
    """Frees every cached instance of this process; returns how many there were."""
    n = len(_SWEEPERS)
    for sweeper in _SWEEPERS.values():
        sweeper.close()
    _SWEEPERS.clear()
    return n


# ---------------------------------------------------------------------------------------
# Output.


def csv_text(rows: list[dict]) -> str:
    """The CSV of `rows` in canonical order (by point index); floats as round-trip repr."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(COLUMNS)
    for row in sorted(rows, key=lambda r: r["point"]):
        writer.writerow([repr(row[c]) if isinstance(row[c], float) else row[c] for c in COLUMNS])
    return out.getvalue()


def write_csv(rows: list[dict], path: str | os.PathLike) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(csv_text(rows))
    return path


def print_table(rows: list[dict]) -> None:
    print(f"{'point':>5} {'alpha':>6} {'mu':>5} {'nUnst':>5} {'nModes':>6} "
          f"{'xi_min':>12} {'f@min Hz':>9} {'lambda@min m':>12} {'low':>5} {'high':>5}")
    for r in sorted(rows, key=lambda r: r["point"]):
        print(f"{r['point']:>5} {r['tractionAngleHigh']:>6.1f} {r['mu']:>5.2f} "
              f"{r['nUnstable']:>5} {r['nModes']:>6} {r['minDampingRatio']:>12.4e} "
              f"{r['frequencyAtMin']:>9.1f} {r['wavelengthAtMin']:>12.4f} "
              f"{r['lowRailShareAtMin']:>5.2f} {r['highRailShareAtMin']:>5.2f}")


def common_arguments(parser: argparse.ArgumentParser, default_out: Path) -> None:
    parser.add_argument("--fmu", default=str(DEFAULT_FMU),
                        help="the packaged FMU (default: %(default)s)")
    parser.add_argument("--config", metavar="FILE.toml",
                        help="StabilityConfig TOML passed as the FMU's configFile "
                             "(plus trackLength when it sets track.track_length_m)")
    parser.add_argument("--quick", action="store_true",
                        help=f"a 2x2 grid: alpha {QUICK_ALPHAS} x mu {QUICK_MUS}")
    parser.add_argument("--alphas", metavar="A,B,...",
                        help=f"traction angles of both wheels, deg (default {DEFAULT_ALPHAS})")
    parser.add_argument("--mus", metavar="A,B,...",
                        help=f"friction coefficients (default {DEFAULT_MUS})")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="a Real input or parameter fixed for all points (repeatable)")
    parser.add_argument("--out", metavar="FILE.csv", default=str(default_out),
                        help="the CSV written (default: %(default)s)")


def sweep_definition(args: argparse.Namespace) -> tuple[str, str, tuple, list[dict]]:
    """(FMU path, configFile, fixed Reals, points) from the parsed arguments."""
    fmu = check_fmu(args.fmu)
    config_file, reals = fixed_settings(args.config, args.set)
    alphas = parse_floats(args.alphas, "--alphas") if args.alphas else (
        QUICK_ALPHAS if args.quick else DEFAULT_ALPHAS)
    mus = parse_floats(args.mus, "--mus") if args.mus else (QUICK_MUS if args.quick else DEFAULT_MUS)
    return fmu, config_file, reals, grid(alphas, mus)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    common_arguments(parser, ROOT / "target" / "examples-out" / "fmpy_sweep.csv")
    args = parser.parse_args(argv)
    try:
        fmu, config_file, reals, points = sweep_definition(args)
        print(f"FMU {fmu}\nconfigFile {config_file or '(paper defaults)'}; fixed {dict(reals)}\n"
              f"{len(points)} points on one instance", flush=True)
        t0 = time.perf_counter()
        result = evaluate_points(fmu, config_file, reals, points)
        total = time.perf_counter() - t0
        close_all()
    except SweepError as e:
        fail(str(e))
    rows = result["rows"]
    print_table(rows)
    out = write_csv(rows, args.out)
    n = len(rows)
    per_point = (total - result["build_seconds"]) / max(n - 1, 1)
    print(f"wrote {out}: {n} rows; {total:.2f} s in all, model build and first point "
          f"{result['build_seconds']:.2f} s, then {per_point:.3f} s per point")
    return 0


if __name__ == "__main__":
    sys.exit(main())
