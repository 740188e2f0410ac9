#!/usr/bin/env python3
"""Figures for dempack output folders, drawn from their CSV files only.

Usage:
    dempack_plot.py run DIR     # a `dempack pack` or `dempack analyze` output folder
    dempack_plot.py study DIR   # a `dempack study` folder

Figures go to DIR/figures/ as PNG and SVG; the path of every file written is printed.
Exit status: 0 on success, 2 when an input file is missing or malformed (the message names
the file and the column).

run DIR reads, each when present:
    rdf.csv                          -> rdf          g(r) against r/d
    solid_fraction_profile.csv       -> solid_fraction_profile   phi, phi_smoothed against z/d
    coordination_distribution.csv    -> coordination_distribution
    force_distribution_pair.csv,
    force_distribution_wall.csv,
    net_force_distribution.csv       -> force_distributions   density against f/<f>
    force_distribution_pair_signed.csv,
    force_distribution_wall_signed.csv -> normal_force_signed  density against the signed F_n
                                                     (< 0: tensile, held by cohesion)
    thermo.csv                       -> thermo       mean speed and kinetic energy against time
    structure.csv                    -> structure    porosity, Z and the stop rules' equilibrium
                                                     ratios against time

study DIR reads study_info.csv, axes.csv and cells.csv (required) and curves_rdf.csv,
curves_force.csv (optional). When the axes are the paper's (radius, distribution, model,
cohesion) it draws the paper's Figures 5-14 (fig05_porosity, fig06_coordination,
fig07_rdf_75um .. fig11_rdf_120um, fig12_force_75um_gaussian, fig13_force_75um_monosized,
fig14_force_75um_uniform) plus quantity_<q> for the other quantities of cells.csv; otherwise
one quantity_<q> figure per quantity against the first numeric axis.

Requires Python 3.11, matplotlib and numpy (Debian: apt-get install python3-matplotlib).
"""
from __future__ import annotations

import argparse
import csv
import itertools
import math
import sys
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display on build machines
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# Reproducible SVGs: fixed id salt, no date stamp (see save()).
matplotlib.rcParams["svg.hashsalt"] = "dempack"
matplotlib.rcParams["font.size"] = 9
matplotlib.rcParams["axes.grid"] = True
matplotlib.rcParams["grid.alpha"] = 0.3

PAPER_AXES = ("radius", "distribution", "model", "cohesion")
PAPER_RADII_UM = (75.0, 85.0, 100.0, 110.0, 120.0)  # Figures 7-11, in this order
FORCE_FIGURES = {"gaussian": 12, "monosized": 13, "uniform": 14}  # Figures 12-14 at 75 um
FORCE_RADIUS_UM = 75.0

QUANTITY_LABELS = {
    "porosity": "porosity (-)",
    "coordination_number": "coordination number (-)",
    "mean_net_force_N": "mean net contact force per particle (N)",
    "mean_contact_force_N": "mean contact force (N)",
    "rdf_first_peak_r_over_d": "RDF first peak r/d (-)",
}
UNIT_SUFFIXES = {"_N": "N", "_m": "m", "_s": "s", "_J": "J", "_Pa": "Pa", "_um": "um", "_m_s": "m/s"}
COHESION_STYLES = ("-", "--", ":", "-.")
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")


class InputError(Exception):
    """A missing or malformed input file; the message names the file and the column."""

    def __init__(self, path: Path, message: str, column: str | None = None, line: int | None = None):
        where = str(path)
        if line is not None:
            where += f", line {line}"
        if column is not None:
            where += f", column '{column}'"
        super().__init__(f"{where}: {message}")


# ----------------------------------------------------------------------------- CSV reading


@dataclass
class Table:
    """A CSV file as rows of strings, with typed column access that reports bad cells."""

    path: Path
    columns: list[str]
    rows: list[dict[str, str]]
    _index: dict = field(default_factory=dict, repr=False)

    def index(self, columns: tuple[str, ...]) -> dict[tuple[str, ...], list[tuple[int, dict[str, str]]]]:
        """(line, row) pairs grouped by the labels in `columns`; built once, as figures look cells up often."""
        if columns not in self._index:
            groups: dict[tuple[str, ...], list[tuple[int, dict[str, str]]]] = {}
            for line, r in enumerate(self.rows, start=2):
                groups.setdefault(tuple(r[c].strip() for c in columns), []).append((line, r))
            self._index[columns] = groups
        return self._index[columns]

    def text(self, row: dict[str, str], column: str) -> str:
        return row[column].strip()

    def number(self, row: dict[str, str], column: str, line: int, optional: bool = False) -> float:
        """The cell as a float; empty cells are NaN when `optional`, an error otherwise."""
        s = row[column].strip()
        if s == "":
            if optional:
                return math.nan
            raise InputError(self.path, "empty cell where a number is needed", column, line)
        try:
            return float(s)  # accepts the program's "nan" too
        except ValueError:
            raise InputError(self.path, f"'{s}' is not a number", column, line) from None

    def numbers(self, column: str, optional: bool = False) -> np.ndarray:
        return np.array([self.number(r, column, i + 2, optional) for i, r in enumerate(self.rows)])


def read_table(path: Path, required: list[str]) -> Table:
    """Reads a CSV with a header row and checks the columns and the field count of every row."""
    if not path.is_file():
        raise InputError(path, "file not found")
    with path.open(newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if not header:
            raise InputError(path, "empty file (no header row)")
        header = [h.strip() for h in header]
        for c in required:
            if c not in header:
                raise InputError(path, "column missing from the header", c)
        rows = []
        for line, fields in enumerate(reader, start=2):
            if not fields or all(x.strip() == "" for x in fields):
                continue  # tolerate blank lines (e.g. a trailing one)
            if len(fields) != len(header):
                raise InputError(path, f"{len(fields)} fields, the header has {len(header)}",
                                 header[min(len(fields), len(header)) - 1], line)
            rows.append(dict(zip(header, fields)))
    return Table(path, header, rows)


def read_optional(path: Path, required: list[str]) -> Table | None:
    return read_table(path, required) if path.is_file() else None


# ----------------------------------------------------------------------------- figure helpers


def save(fig, out_dir: Path, stem: str, written: list[Path]) -> None:
    """Writes stem.png and stem.svg; bbox 'tight' keeps banners placed above the axes area."""
    out_dir.mkdir(parents=True, exist_ok=True)
    for ext, meta in (("png", {"Software": None}), ("svg", {"Date": None})):
        path = out_dir / f"{stem}.{ext}"
        fig.savefig(path, dpi=150, bbox_inches="tight", metadata=meta)
        written.append(path)
        print(path)
    plt.close(fig)


def header(fig, title: str, lines: list[str], banner: str = "") -> None:
    """Title plus caption lines; a non-empty `banner` is drawn in red above them, on every figure."""
    fig.suptitle("\n".join([title] + lines), fontsize=9)
    if banner:
        # Above the figure's top edge: save()'s tight bbox grows the canvas to include it.
        fig.text(0.5, 1.0, banner, ha="center", va="bottom", color="darkred", fontsize=9, fontweight="bold",
                 bbox=dict(boxstyle="round", facecolor="#fff0f0", edgecolor="darkred"))


def panel_letter(i: int) -> str:
    return f"({chr(ord('a') + i)})"


def quantity_label(q: str) -> str:
    if q in QUANTITY_LABELS:
        return QUANTITY_LABELS[q]
    for suffix, unit in sorted(UNIT_SUFFIXES.items(), key=lambda kv: -len(kv[0])):
        if q.endswith(suffix):
            return f"{q[: -len(suffix)].replace('_', ' ')} ({unit})"
    return q.replace("_", " ")


def log_scale_useful(values: np.ndarray, decades: float = 2.0) -> bool:
    """Log y when the positive values span more than `decades` orders of magnitude."""
    v = values[np.isfinite(values) & (values > 0)]
    return v.size > 1 and np.log10(v.max() / v.min()) > decades


def t_quantile_975(df: int) -> float:
    """Student t 97.5% quantile (two-sided 95%); table to df=30, then a 1/df expansion (<0.1% off)."""
    table = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
             2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
             2.052, 2.048, 2.045, 2.042)
    if df < 1:
        return math.nan
    return table[df - 1] if df <= len(table) else 1.95996 + 2.5 / df


def mean_and_ci(samples: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean over axis 0 and the 95% Student-t half-width, each column over its own non-NaN values
    (a bin outside one replicate's range has fewer); NaN where a column has fewer than 2."""
    with warnings.catch_warnings():  # all-NaN columns (bins outside a replicate's range) stay NaN quietly
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(samples, axis=0)
        n = np.sum(~np.isnan(samples), axis=0)
        t = np.array([t_quantile_975(int(c) - 1) for c in np.ravel(n)]).reshape(np.shape(n))
        half = t * np.nanstd(samples, axis=0, ddof=1) / np.sqrt(np.maximum(n, 1))
        return mean, np.where(n >= 2, half, math.nan)


# ----------------------------------------------------------------------------- run folders


def plot_rdf_run(d: Path, out: Path, title: str, written: list[Path]) -> None:
    t = read_optional(d / "rdf.csv", ["r_over_d", "g"])
    if t is None:
        return
    fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
    ax.plot(t.numbers("r_over_d"), t.numbers("g"), lw=1.2, label="g(r), over the bed (floor to surface)")
    if "g_centres" in t.columns:  # written since 2026-12-21: over the region the centres reach (rdf.hpp)
        ax.plot(t.numbers("r_over_d"), t.numbers("g_centres", optional=True), lw=1.0, ls=":",
                label="g(r), over the region the centres reach")
    ax.axhline(1.0, color="grey", lw=0.8, ls="--", label="g = 1")
    ax.set_xlabel("r / d (d: mean diameter)")
    ax.set_ylabel("radial distribution function g(r) (-)")
    ax.legend()
    header(fig, title, ["radial distribution function"])
    save(fig, out, "rdf", written)


def plot_profile_run(d: Path, out: Path, title: str, written: list[Path]) -> None:
    t = read_optional(d / "solid_fraction_profile.csv", ["z_mid_over_d", "phi", "phi_smoothed"])
    if t is None:
        return
    z = t.numbers("z_mid_over_d")
    fig, ax = plt.subplots(figsize=(5, 6), layout="constrained")
    # Height on the vertical axis, as the bed stands.
    ax.plot(t.numbers("phi"), z, lw=0.8, alpha=0.6, label="phi (per bin)")
    ax.plot(t.numbers("phi_smoothed"), z, lw=1.6, label="phi smoothed")
    ax.set_xlabel("solid fraction phi (-)")
    ax.set_ylabel("height above the floor z / d (-)")
    ax.legend()
    header(fig, title, ["solid fraction profile"])
    save(fig, out, "solid_fraction_profile", written)


def plot_coordination_run(d: Path, out: Path, title: str, written: list[Path]) -> None:
    t = read_optional(d / "coordination_distribution.csv", ["Z", "fraction_pairs_only", "fraction_with_walls"])
    if t is None:
        return
    z = t.numbers("Z")
    fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
    for shift, col, lab in ((-0.2, "fraction_pairs_only", "particle-particle contacts"),
                            (0.2, "fraction_with_walls", "including wall contacts")):
        frac = t.numbers(col)
        mean = float(np.sum(z * frac) / np.sum(frac)) if np.sum(frac) > 0 else math.nan
        ax.bar(z + shift, frac, width=0.4, label=f"{lab} (mean {mean:.3g})")
    ax.set_xlabel("coordination number Z (contacts per particle)")
    ax.set_ylabel("fraction of particles (-)")
    ax.set_xticks(z)
    ax.legend()
    header(fig, title, ["coordination number distribution"])
    save(fig, out, "coordination_distribution", written)


def force_density_over_mean(t: Table) -> tuple[np.ndarray, np.ndarray] | None:
    """(f/<f>, density per unit f/<f>) from a histogram table, None when it is empty.

    <f> is recovered from f_mid_over_mean; the program writes an empty histogram (no contacts)
    as placeholder bins with f_mid_over_mean = nan and zero density."""
    lo, hi = t.numbers("f_lo_N"), t.numbers("f_hi_N")
    x, dens = t.numbers("f_mid_over_mean", optional=True), t.numbers("probability_density_per_N", optional=True)
    ratio = 0.5 * (lo + hi)[np.isfinite(x) & (x != 0)] / x[np.isfinite(x) & (x != 0)]
    if ratio.size == 0 or not np.nansum(dens) > 0:
        return None
    return x, dens * abs(float(np.median(ratio)))  # the same <f> on every row


def density_curves(curves: list[tuple[str, np.ndarray, np.ndarray]]):
    """One axis with a line per (label, x, density); empty bins not drawn, log scale where useful."""
    fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
    for (label, x, y), m in zip(curves, MARKERS):
        ax.plot(x, np.where(y > 0, y, np.nan), marker=m, ms=3, lw=1, label=label)
    if log_scale_useful(np.concatenate([c[2] for c in curves])):
        ax.set_yscale("log")
    return fig, ax


def plot_forces_run(d: Path, out: Path, title: str, written: list[Path]) -> None:
    cols = ["f_lo_N", "f_hi_N", "f_mid_over_mean", "probability_density_per_N"]
    files = (("force_distribution_pair.csv", "particle-particle normal force"),
             ("force_distribution_wall.csv", "particle-wall normal force"),
             ("net_force_distribution.csv", "net contact force per particle"))
    curves, empty = [], []
    for name, label in files:
        t = read_optional(d / name, cols)
        if t is None:
            continue
        xy = force_density_over_mean(t)
        if xy is None:
            empty.append(label)
        else:
            curves.append((label, *xy))
    if not curves:
        return
    fig, ax = density_curves(curves)
    ax.set_xlabel("f / <f> (each distribution over its own mean)")
    ax.set_ylabel("probability density per unit f/<f> (-)")
    ax.legend()
    lines = ["contact force distributions (empty bins not drawn)"]
    if empty:
        lines.append("no samples: " + ", ".join(empty))
    header(fig, title, lines)
    save(fig, out, "force_distributions", written)


def plot_signed_forces_run(d: Path, out: Path, title: str, written: list[Path]) -> None:
    cols = ["f_lo_N", "f_hi_N", "count", "probability_density_per_N"]
    files = (("force_distribution_pair_signed.csv", "particle-particle"),
             ("force_distribution_wall_signed.csv", "particle-wall"))
    curves, lines = [], ["signed normal contact force (< 0: tensile, held by cohesion; empty bins not drawn)"]
    for name, label in files:
        t = read_optional(d / name, cols)
        if t is None:
            continue
        lo, hi, count = t.numbers("f_lo_N"), t.numbers("f_hi_N"), t.numbers("count")
        total = float(np.sum(count))
        if not total > 0:
            lines.append("no samples: " + label)
            continue
        mid = 0.5 * (lo + hi)
        tensile = float(np.sum(count[mid < 0]))  # 0 is a bin edge: these bins hold the F_n < 0
        curves.append((label, mid, t.numbers("probability_density_per_N")))
        lines.append(f"{label}: {total:.0f} contacts, {tensile / total:.0%} tensile")
    if not curves:
        return
    fig, ax = density_curves(curves)
    ax.axvline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("normal contact force F_n (N)")
    ax.set_ylabel("probability density (1/N)")
    ax.legend()
    header(fig, title, lines)
    save(fig, out, "normal_force_signed", written)


def plot_thermo_run(d: Path, out: Path, title: str, written: list[Path]) -> None:
    t = read_optional(d / "thermo.csv", ["time_s", "mean_speed_m_s", "kinetic_energy_J"])
    if t is None or not t.rows:
        return
    time = t.numbers("time_s")
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 6), sharex=True, layout="constrained")
    v = t.numbers("mean_speed_m_s")
    mk = "o" if len(time) < 50 else None  # sparse progress rows: show where they are
    a1.plot(time, np.where(v > 0, v, np.nan), lw=1.2, marker=mk, ms=3, label="mean speed")
    if "max_speed_m_s" in t.columns:
        vmax = t.numbers("max_speed_m_s", optional=True)
        a1.plot(time, np.where(vmax > 0, vmax, np.nan), lw=0.8, ls="--", label="max speed")
    moving = v[np.isfinite(v) & (v > 0)]
    if moving.size and moving.min() < 1e-6:  # only once the bed nears rest, or the line squashes the curve
        a1.axhline(1e-8, color="grey", ls=":", lw=0.8, label="paper's rest criterion 1e-8 m/s")
    a1.set_yscale("log")
    a1.set_ylabel("speed (m/s)")
    a1.set_title("(a) particle speed", loc="left")
    a1.legend()
    ke = t.numbers("kinetic_energy_J")
    a2.plot(time, np.where(ke > 0, ke, np.nan), lw=1.2, marker=mk, ms=3, color="C2")
    a2.set_yscale("log")
    a2.set_ylabel("kinetic energy (J)")
    a2.set_xlabel("simulated time (s)")
    a2.set_title("(b) kinetic energy", loc="left")
    header(fig, title, ["run progress (thermo.csv)"])
    save(fig, out, "thermo", written)


def plot_structure_run(d: Path, out: Path, title: str, written: list[Path]) -> None:
    """How the packing settles: its structure and distance from equilibrium along the run."""
    t = read_optional(d / "structure.csv", ["time_s", "porosity", "coordination_number",
                                            "unbalanced_force_ratio", "kinetic_energy_ratio"])
    if t is None or len(t.rows) < 2:
        return
    time = t.numbers("time_s")
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 6), sharex=True, layout="constrained")
    a1.plot(time, t.numbers("porosity"), lw=1.2, color="C0")
    a1.set_ylabel("bed porosity (-)", color="C0")
    z = a1.twinx()
    z.plot(time, t.numbers("coordination_number"), lw=1.2, color="C3")
    z.set_ylabel("coordination number (-)", color="C3")
    a1.set_title("(a) structure", loc="left")
    for col, label, color in (("unbalanced_force_ratio", "unbalanced force ratio", "C1"),
                              ("kinetic_energy_ratio", "KE / sum m g d", "C2")):
        v = t.numbers(col)
        a2.plot(time, np.where(np.isfinite(v) & (v > 0), v, np.nan), lw=1.2, color=color, label=label)
    a2.set_yscale("log")
    a2.set_ylabel("ratio (-)")
    a2.set_xlabel("simulated time (s)")
    a2.set_title("(b) distance from equilibrium (the stop rules, docs/STOPPING.md)", loc="left")
    a2.legend()
    header(fig, title, ["structure along the run (structure.csv)"])
    save(fig, out, "structure", written)


RUN_PLOTS = (plot_rdf_run, plot_profile_run, plot_coordination_run, plot_forces_run, plot_signed_forces_run,
             plot_thermo_run, plot_structure_run)
RUN_FILES = ("rdf.csv", "solid_fraction_profile.csv", "coordination_distribution.csv",
             "force_distribution_pair.csv", "force_distribution_wall.csv", "net_force_distribution.csv",
             "force_distribution_pair_signed.csv", "force_distribution_wall_signed.csv", "thermo.csv",
             "structure.csv")


def cmd_run(d: Path) -> list[Path]:
    if not d.is_dir():
        raise InputError(d, "not a folder")
    if not any((d / f).is_file() for f in RUN_FILES):
        raise InputError(d, "no dempack output CSV here (looked for " + ", ".join(RUN_FILES) + ")")
    written: list[Path] = []
    for plot in RUN_PLOTS:
        plot(d, d / "figures", f"dempack run: {d.resolve().name}", written)
    return written


# ----------------------------------------------------------------------------- study folders


@dataclass
class Axis:
    name: str
    labels: list[str]                 # grid order
    numeric: dict[str, float]         # label -> numeric value (only when every value is numeric)
    paper: dict[str, str]             # label -> paper label

    @property
    def is_numeric(self) -> bool:
        return len(self.numeric) == len(self.labels) and len(self.labels) > 0


@dataclass
class Study:
    dir: Path
    name: str
    replicates: int
    note: str
    confidence: str
    axes: list[Axis]
    cells: Table
    rdf: Table | None
    force: Table | None
    quantities: list[str] = field(default_factory=list)
    progress: str = ""                # "finished of runs" when study_info.csv says the grid is incomplete

    def axis(self, name: str) -> Axis:
        return next(a for a in self.axes if a.name == name)

    @property
    def axis_names(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.axes)

    def key(self, **labels: str) -> tuple[str, ...]:
        """The grid-cell key (labels in axes.csv order); `labels` names every axis."""
        return tuple(labels[n] for n in self.axis_names)

    def rows_of(self, t: Table, **labels: str) -> list[tuple[int, dict[str, str]]]:
        """(line, row) pairs of one grid cell of `t`."""
        return t.index(self.axis_names).get(self.key(**labels), [])

    def shown(self, axis: str, label: str) -> str:
        """A label for legends and panel titles, with the paper's label when it differs (e.g. jkr)."""
        text = {"hertz": "Hertz", "hooke": "Hooke", "none": "no cohesion"}.get(label, label)
        paper = self.axis(axis).paper.get(label, "")
        return f"{text} (paper: {paper})" if paper and paper != label else text

    def caption(self, draws_ci: bool = True) -> list[str]:
        """The line every study figure carries: K and the confidence definition."""
        ks = sorted({int(float(r["replicates"])) for r in self.cells.rows if r["replicates"].strip()})
        k = f"K = {self.replicates} replicate{'s' if self.replicates != 1 else ''} per cell"
        if ks and (ks[0] != self.replicates or ks[-1] != self.replicates):
            k += f" (cells hold {ks[0]}..{ks[-1]})"  # failed replicates show here
        if self.replicates <= 1:
            ci = f"confidence: {self.confidence} (none with K = 1)"
        elif draws_ci:
            ci = f"error bars / bands: {self.confidence}"
        else:
            ci = f"confidence elsewhere: {self.confidence}; not drawn here"
        return [f"study '{self.name}'{self.progress}; {k}; {ci}"]


def read_info(path: Path) -> dict[str, str]:
    t = read_table(path, ["key", "value"])
    info = {t.text(r, "key"): r["value"].strip() for r in t.rows}
    for key in ("name", "replicates"):
        if key not in info:
            raise InputError(path, f"no row with key '{key}'", "key")
    try:
        int(info["replicates"])
    except ValueError:
        raise InputError(path, f"replicates '{info['replicates']}' is not an integer", "value") from None
    return info


def read_axes(path: Path) -> list[Axis]:
    t = read_table(path, ["axis", "position", "label", "numeric_value", "paper_label"])
    axes: dict[str, list[tuple[float, str, float, str]]] = {}
    for line, r in enumerate(t.rows, start=2):
        pos = t.number(r, "position", line)
        num = t.number(r, "numeric_value", line, optional=True)
        axes.setdefault(t.text(r, "axis"), []).append((pos, t.text(r, "label"), num, t.text(r, "paper_label")))
    if not axes:
        raise InputError(path, "no axis rows", "axis")
    out = []
    for name, vals in axes.items():  # axis order: first appearance in the file
        vals.sort(key=lambda v: v[0])
        out.append(Axis(name, [v[1] for v in vals], {v[1]: v[2] for v in vals if not math.isnan(v[2])},
                        {v[1]: v[3] for v in vals}))
    return out


def check_axis_columns(t: Table, axes: list[Axis]) -> None:
    """Every table keyed by the axes must have one column per axis, holding known labels."""
    for a in axes:
        if a.name not in t.columns:
            raise InputError(t.path, "axis column missing from the header", a.name)
        known = set(a.labels)
        for line, r in enumerate(t.rows, start=2):
            if r[a.name].strip() not in known:
                raise InputError(t.path, f"label '{r[a.name]}' is not in axes.csv", a.name, line)


def load_study(d: Path) -> Study:
    if not d.is_dir():
        raise InputError(d, "not a folder")
    info = read_info(d / "study_info.csv")
    axes = read_axes(d / "axes.csv")
    names = [a.name for a in axes]
    cells = read_table(d / "cells.csv", names + ["quantity", "replicates", "mean", "ci95_half", "paper"])
    check_axis_columns(cells, axes)
    for col, opt in (("mean", True), ("ci95_half", True), ("paper", True), ("replicates", False)):
        cells.numbers(col, optional=opt)  # validates every cell up front, naming the bad one
    rdf = read_optional(d / "curves_rdf.csv", names + ["replicate", "r_over_d", "g"])
    force = read_optional(d / "curves_force.csv", names + ["replicate", "kind", "f_lo_N", "f_hi_N",
                                                           "f_mid_over_mean", "probability_density_per_N"])
    for t, cols in ((rdf, ("r_over_d", "g")), (force, ("f_lo_N", "f_hi_N", "probability_density_per_N"))):
        if t is not None:
            check_axis_columns(t, axes)
            for c in cols:
                t.numbers(c, optional=True)
    for name, t in (("curves_rdf.csv", rdf), ("curves_force.csv", force)):
        if t is None:
            print(f"dempack_plot: note: {d / name} not found; its figures are skipped", file=sys.stderr)
    quantities = list(dict.fromkeys(cells.text(r, "quantity") for r in cells.rows))
    runs, finished = info.get("runs", ""), info.get("finished", "")
    progress = f" ({finished} of {runs} runs finished)" if runs and finished and runs != finished else ""
    return Study(d, info["name"], int(info["replicates"]), info.get("physics_note", ""),
                 info.get("confidence", "95% CI, Student t over replicates"), axes, cells, rdf, force, quantities,
                 progress)


def is_paper_layout(s: Study) -> bool:
    return set(s.axis_names) == set(PAPER_AXES)


def present(s: Study, t: Table | None, axis: str, **fixed: str) -> list[str]:
    """Labels of `axis`, in grid order, that occur in `t` among the cells matching `fixed`."""
    if t is None:
        return []
    names = s.axis_names
    pos = {names.index(k): v for k, v in fixed.items()}
    seen = {key[names.index(axis)] for key in t.index(names) if all(key[i] == v for i, v in pos.items())}
    return [lab for lab in s.axis(axis).labels if lab in seen]


def cell_values(s: Study, quantity: str) -> dict[tuple[str, ...], tuple[float, float, float, float]]:
    """(axis labels in axes order) -> (mean, ci95_half, paper, replicates behind it) for one quantity."""
    out = {}
    t = s.cells
    for line, r in enumerate(t.rows, start=2):
        if t.text(r, "quantity") != quantity:
            continue
        key = tuple(r[a].strip() for a in s.axis_names)
        out[key] = (t.number(r, "mean", line, True), t.number(r, "ci95_half", line, True),
                    t.number(r, "paper", line, True), t.number(r, "replicates", line))
    return out


def radius_um(s: Study, label: str) -> float:
    a = s.axis("radius")
    return a.numeric.get(label, float(label) if label.replace(".", "", 1).isdigit() else math.nan)


def draw_series(ax, x: np.ndarray, mean: np.ndarray, ci: np.ndarray, paper: np.ndarray, n: np.ndarray, color,
                marker: str, ls: str, label: str, replicated: bool) -> None:
    """Our values as filled markers with CI bars; the paper's as open markers of the same colour. Where
    the study has replicates (`replicated`), a cell of one seed, which has no CI, is a white-filled
    marker, so that it does not pass for a cell whose CI is too small to see; so is a cell whose seeds tied
    (equal values: no CI either)."""
    yerr = None if np.all(np.isnan(ci)) else np.where(np.isnan(ci), 0.0, ci)
    ax.errorbar(x, mean, yerr=yerr, color=color, marker=marker, ms=4, ls=ls, lw=1.2, capsize=2.5, label=label)
    one = (n == 1) | ((n > 1) & np.isnan(ci))
    if replicated and np.any(one):
        ax.plot(x[one], mean[one], ls="none", marker=marker, ms=4, mfc="white", mec=color, mew=1.0, zorder=3)
    if not np.all(np.isnan(paper)):
        ax.plot(x, paper, ls="none", marker=marker, ms=7, mfc="none", mec=color, mew=1.2)


def paper_marker_legend(ax, single_seed_cells: bool = False) -> None:
    """Adds the legend entries explaining the open markers (and the white-filled ones, where drawn)."""
    ax.plot([], [], ls="none", marker="o", ms=7, mfc="none", mec="black", label="open markers: paper (Tables 2-7)")
    if single_seed_cells:
        ax.plot([], [], ls="none", marker="o", ms=4, mfc="white", mec="black", label="white: one seed (or tied seeds), no CI")


def replicated_with_single_seeds(vals: dict) -> tuple[bool, bool]:
    """(the study has replicates, some of its cells have no CI: one seed only, or tied seeds)."""
    counts = [v[3] for v in vals.values() if not math.isnan(v[3])]
    replicated = bool(counts) and max(counts) > 1
    no_ci = any(v[3] == 1 or (v[3] > 1 and math.isnan(v[1])) for v in vals.values() if not math.isnan(v[3]))
    return replicated, replicated and no_ci


def plot_quantity_paper(s: Study, quantity: str, stem: str, written: list[Path]) -> None:
    """Figures 5-6 layout: quantity against radius, one panel per model, a line per distribution x cohesion."""
    vals = cell_values(s, quantity)
    if not vals:
        return
    replicated, single_seeds = replicated_with_single_seeds(vals)
    rad, dist, mod, coh = (s.axis(n) for n in ("radius", "distribution", "model", "cohesion"))
    models = [m for m in mod.labels if any(k[s.axis_names.index("model")] == m for k in vals)]
    fig, axs = plt.subplots(1, len(models), figsize=(5.2 * len(models) + 1.8, 4.2), squeeze=False,
                            layout="constrained", sharey=True)
    combos = [(dd, cc) for dd in dist.labels for cc in coh.labels]
    # A small sideways shift per line keeps overlapping error bars apart.
    span = np.ptp(list(rad.numeric.values())) if rad.is_numeric and len(rad.numeric) > 1 else 1.0
    shift = 0.006 * span
    for p, (ax, m) in enumerate(zip(axs[0], models)):
        for j, (dd, cc) in enumerate(combos):
            keys = [(r, s.key(radius=r, distribution=dd, model=m, cohesion=cc)) for r in rad.labels]
            if not any(k in vals for _, k in keys):
                continue
            # A missing cell stays a gap in the line rather than being bridged.
            pts = [(radius_um(s, r), *vals.get(k, (math.nan,) * 4)) for r, k in keys]
            x, mean, ci, paper, n = (np.array(c) for c in zip(*pts))
            draw_series(ax, x + (j - (len(combos) - 1) / 2) * shift, mean, ci, paper, n,
                        f"C{dist.labels.index(dd)}", MARKERS[coh.labels.index(cc) % len(MARKERS)],
                        COHESION_STYLES[coh.labels.index(cc) % len(COHESION_STYLES)],
                        f"{s.shown('distribution', dd)}, {s.shown('cohesion', cc)}", replicated)
        ax.set_title(f"{panel_letter(p)} {s.shown('model', m)}", loc="left")
        ax.set_xlabel("particle radius (um)")
        ticks = sorted({radius_um(s, r) for r in rad.labels})
        ax.set_xticks(ticks)
        # Every panel spans the whole radius axis, however few of its cells have run.
        pad = 0.06 * (ticks[-1] - ticks[0]) if len(ticks) > 1 else 1.0
        ax.set_xlim(ticks[0] - pad, ticks[-1] + pad)
    axs[0][0].set_ylabel(quantity_label(quantity))
    paper_marker_legend(axs[0][-1], single_seeds)
    # One legend for all panels: a line missing from the last panel still gets its entry.
    entries = {}
    for ax in axs[0]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            entries.setdefault(lab, h)
    grid_order = [f"{s.shown('distribution', dd)}, {s.shown('cohesion', cc)}" for dd, cc in combos]
    order = sorted(entries, key=lambda lab: grid_order.index(lab) if lab in grid_order else -1)
    axs[0][-1].legend([entries[k] for k in order], order, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    header(fig, f"{quantity_label(quantity)} against particle radius", s.caption(), s.note)
    save(fig, s.dir / "figures", stem, written)


def curve_groups(s: Study, t: Table, labels: dict[str, str], x_col: str,
                 y_col: str) -> list[tuple[np.ndarray, np.ndarray]]:
    """One (x, y) array pair, sorted by x, per replicate of the grid cell `labels`."""
    reps: dict[str, list[tuple[float, float]]] = {}
    for line, r in s.rows_of(t, **labels):
        reps.setdefault(r["replicate"].strip(), []).append(
            (t.number(r, x_col, line), t.number(r, y_col, line, optional=True)))
    out = []
    for pts in reps.values():
        pts.sort()
        out.append((np.array([p[0] for p in pts]), np.array([p[1] for p in pts])))
    return out


def average_on_first_grid(curves: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean and CI over replicates; the bins should be identical, else others are interpolated onto the first's."""
    x0 = curves[0][0]
    ys = [y if (x.shape == x0.shape and np.allclose(x, x0)) else np.interp(x0, x, y, left=np.nan, right=np.nan)
          for x, y in curves]
    mean, ci = mean_and_ci(np.vstack(ys))
    return x0, mean, ci


def panel_grid(s: Study, t: Table, radius: str, **fixed: str):
    """Rows = models, columns = cohesion conditions (paper: (a) Hertz cohesion, (b) Hertz none, ...)."""
    models = present(s, t, "model", radius=radius, **fixed)
    cohs = present(s, t, "cohesion", radius=radius, **fixed)
    if not models or not cohs:
        return None, [], []
    fig, axs = plt.subplots(len(models), len(cohs), figsize=(4.6 * len(cohs) + 1.6, 3.4 * len(models)),
                            squeeze=False, layout="constrained", sharex=True, sharey=True)
    return fig, axs, list(itertools.product(enumerate(models), enumerate(cohs)))


def radius_name(s: Study, label: str) -> str:
    r = radius_um(s, label)
    return f"{r:g}um" if not math.isnan(r) else label


def plot_rdf_paper(s: Study, radius: str, stem: str, written: list[Path]) -> None:
    """Figures 7-11: RDF at one radius, panels model x cohesion, a curve per distribution."""
    fig, axs, panels = panel_grid(s, s.rdf, radius)
    if fig is None:
        return
    dists = s.axis("distribution").labels
    for (i, m), (j, c) in panels:
        ax = axs[i][j]
        for dd in present(s, s.rdf, "distribution", radius=radius, model=m, cohesion=c):
            curves = curve_groups(s, s.rdf, dict(radius=radius, model=m, cohesion=c, distribution=dd),
                                  "r_over_d", "g")
            x, mean, ci = average_on_first_grid(curves)
            color = f"C{dists.index(dd)}"
            ax.plot(x, mean, color=color, lw=1.1, label=f"{s.shown('distribution', dd)} (mean of {len(curves)})")
            if not np.all(np.isnan(ci)):
                ax.fill_between(x, mean - ci, mean + ci, color=color, alpha=0.25, lw=0)
        ax.axhline(1.0, color="grey", lw=0.6, ls="--")
        ax.set_title(f"{panel_letter(i * axs.shape[1] + j)} {s.shown('model', m)}, {s.shown('cohesion', c)}",
                     loc="left")
        if i == axs.shape[0] - 1:
            ax.set_xlabel("r / d (d: mean diameter)")
        if j == 0:
            ax.set_ylabel("g(r) (-)")
        if i == 0 and j == 0:
            ax.legend(fontsize=7)
    header(fig, f"radial distribution function, radius {radius_name(s, radius).replace('um', ' um')}",
           s.caption() + (["shaded: CI of the mean over replicates (bins identical across replicates)"]
                          if s.replicates > 1 else []), s.note)
    save(fig, s.dir / "figures", stem, written)


def force_replicates(s: Study, labels: dict[str, str]) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(replicate, f_mid/<f>, density per unit f/<f>) per replicate of kind 'pair' in the grid cell `labels`.

    Each replicate keeps its own bins (they differ: 50 bins between its own min and max force);
    <f> is recovered from f_mid_over_mean. Empty histograms (no contacts, f_mid_over_mean nan) are left out."""
    t = s.force
    reps: dict[str, list[tuple[float, float, float]]] = {}
    for line, r in s.rows_of(t, **labels):
        if t.text(r, "kind") == "pair":
            reps.setdefault(r["replicate"].strip(), []).append(
                (t.number(r, "f_mid_over_mean", line, True),
                 0.5 * (t.number(r, "f_lo_N", line) + t.number(r, "f_hi_N", line)),
                 t.number(r, "probability_density_per_N", line, True)))
    out = []
    for rep, rows in reps.items():
        x, mid, dens = (np.array(c) for c in zip(*rows))
        ok = np.isfinite(x) & (x != 0)
        if ok.any() and np.nansum(dens) > 0:
            mean_f = abs(float(np.median(mid[ok] / x[ok])))
            order = np.argsort(x)
            out.append((rep, x[order], dens[order] * mean_f))
    return out


def plot_force_paper(s: Study, radius: str, dist: str, stem: str, written: list[Path]) -> None:
    """Figures 12-14: pair contact-force density at one radius and distribution, panels model x cohesion."""
    fig, axs, panels = panel_grid(s, s.force, radius, distribution=dist)
    if fig is None:
        return
    all_y = []
    for (i, m), (j, c) in panels:
        ax = axs[i][j]
        # Replicates overlaid on their own bins: averaging would need re-binning, whose partial
        # bin overlaps put spurious near-zero values into the sparse tail on a log axis.
        # Labelled and coloured by the replicate's own number, so that a replicate missing from
        # one panel shifts no other's name or colour.
        for rep, x, y in force_replicates(s, dict(radius=radius, distribution=dist, model=m, cohesion=c)):
            k = int(rep) - 1 if rep.isdecimal() and rep.isascii() else 0
            ax.plot(x, np.where(y > 0, y, np.nan), color=f"C{k % 10}", marker="o", ms=2, lw=0.9, alpha=0.85,
                    label=f"replicate {rep}")
            all_y.append(y)
        ax.set_title(f"{panel_letter(i * axs.shape[1] + j)} {s.shown('model', m)}, {s.shown('cohesion', c)}",
                     loc="left")
        if i == axs.shape[0] - 1:
            ax.set_xlabel("normal contact force f / <f> (particle-particle)")
        if j == 0:
            ax.set_ylabel("probability density per unit f/<f> (-)")
    # One legend, in the first panel, for every replicate drawn in any panel.
    handles = {}
    for ax in axs.flat:
        for line in ax.lines:
            handles.setdefault(line.get_label(), line)
    if handles:
        names = sorted(handles, key=lambda n: (len(n), n))
        axs.flat[0].legend([handles[n] for n in names], names, fontsize=7)
    if all_y and log_scale_useful(np.concatenate(all_y)):
        for ax in axs.flat:
            ax.set_yscale("log")
    header(fig, f"contact force distribution, radius {radius_name(s, radius).replace('um', ' um')}, {dist}",
           s.caption(draws_ci=False)
           + ["replicates overlaid, each on its own bins and over its own mean force <f>; empty bins not drawn"],
           s.note)
    save(fig, s.dir / "figures", stem, written)


def plot_paper_study(s: Study, written: list[Path]) -> None:
    plot_quantity_paper(s, "porosity", "fig05_porosity", written)
    plot_quantity_paper(s, "coordination_number", "fig06_coordination", written)
    for q in s.quantities:
        if q not in ("porosity", "coordination_number"):
            plot_quantity_paper(s, q, f"quantity_{q}", written)
    if s.rdf is not None:
        for r in present(s, s.rdf, "radius"):
            n = next((7 + k for k, v in enumerate(PAPER_RADII_UM) if abs(radius_um(s, r) - v) < 1e-6), None)
            stem = f"fig{n:02d}_rdf_{radius_name(s, r)}" if n else f"rdf_{radius_name(s, r)}"
            plot_rdf_paper(s, r, stem, written)
    if s.force is not None:
        for r in present(s, s.force, "radius"):
            if abs(radius_um(s, r) - FORCE_RADIUS_UM) > 1e-6:
                continue  # the paper shows 75 um only ("the graphs for other radii look similar")
            for dd in present(s, s.force, "distribution", radius=r):
                n = FORCE_FIGURES.get(dd)
                stem = f"fig{n:02d}_force_{radius_name(s, r)}_{dd}" if n else f"force_{radius_name(s, r)}_{dd}"
                plot_force_paper(s, r, dd, stem, written)


def plot_quantity_generic(s: Study, quantity: str, written: list[Path]) -> None:
    """The quantity against the first numeric axis (else the first axis), a line per other-axes combination."""
    vals = cell_values(s, quantity)
    if not vals:
        return
    replicated, single_seeds = replicated_with_single_seeds(vals)
    xi = next((i for i, a in enumerate(s.axes) if a.is_numeric), 0)
    xa = s.axes[xi]
    others = [i for i in range(len(s.axes)) if i != xi]
    combos = list(dict.fromkeys(tuple(k[i] for i in others) for k in vals))
    combos.sort(key=lambda c: [s.axes[i].labels.index(v) for i, v in zip(others, c)])
    xpos = {lab: (xa.numeric[lab] if xa.is_numeric else float(p)) for p, lab in enumerate(xa.labels)}
    fig, ax = plt.subplots(figsize=(7.5, 4.5), layout="constrained")
    for j, combo in enumerate(combos):
        pts = []
        for lab in xa.labels:
            key = [None] * len(s.axes)
            key[xi] = lab
            for i, v in zip(others, combo):
                key[i] = v
            if tuple(key) in vals:
                pts.append((xpos[lab], *vals[tuple(key)]))
        x, mean, ci, paper, n = (np.array(c) for c in zip(*pts))
        label = ", ".join(f"{s.axes[i].name}={v}" for i, v in zip(others, combo)) or quantity
        draw_series(ax, x, mean, ci, paper, n, f"C{j % 10}", MARKERS[j % len(MARKERS)], "-", label, replicated)
    xs = np.array(list(xpos.values()))
    if xa.is_numeric and np.all(xs > 0) and xs.max() / xs.min() > 30:
        ax.set_xscale("log")
    if not xa.is_numeric:
        ax.set_xticks(list(xpos.values()), xa.labels)
    ax.set_xlabel(xa.name)
    ax.set_ylabel(quantity_label(quantity))
    if any(not math.isnan(v[2]) for v in vals.values()):
        paper_marker_legend(ax, single_seeds)
    elif single_seeds:
        ax.plot([], [], ls="none", marker="o", ms=4, mfc="white", mec="black", label="white: one seed (or tied seeds), no CI")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    header(fig, f"{quantity_label(quantity)} against {xa.name}", s.caption(), s.note)
    save(fig, s.dir / "figures", f"quantity_{quantity}", written)


def cmd_study(d: Path) -> list[Path]:
    s = load_study(d)
    written: list[Path] = []
    if is_paper_layout(s):
        plot_paper_study(s, written)
    else:
        for q in s.quantities:
            plot_quantity_generic(s, q, written)
    return written


# ----------------------------------------------------------------------------- entry point


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    sub.add_parser("run", help="a `dempack pack` or `dempack analyze` output folder").add_argument("dir", type=Path)
    sub.add_parser("study", help="a `dempack study` folder").add_argument("dir", type=Path)
    args = p.parse_args(argv)
    try:
        written = cmd_run(args.dir) if args.command == "run" else cmd_study(args.dir)
    except InputError as e:
        print(f"dempack_plot: error: {e}", file=sys.stderr)
        return 2
    if not written:
        print(f"dempack_plot: note: nothing to plot in {args.dir}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
