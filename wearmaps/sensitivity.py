"""Sensitivity of tyre wear to the tyre's parameters: one-at-a-time tables in the shape of
Tables 3-4 of seed 002, their rank agreement with the paper's, Morris screening, the plots.

Functions of a combined sweep Dataset (:func:`scenarios.sweep_run.combine`): ``case`` with
coords ``parameter``, ``factor`` and ``mode``, and ``front_wear_mass`` [kg].
"""

from __future__ import annotations

import csv
from importlib import resources

import numpy as np
import pandas as pd
import xarray as xr

#: Tables 3-4 of seed 002, transcribed (``wearmaps/data/sensitivity_pm25_seed002.csv``).
PAPER_TABLE = "sensitivity_pm25_seed002.csv"


def paper_table() -> pd.DataFrame:
    """Seed 002's change of the front tyres' wear [%] at -25 % / +25 %, by symbol."""
    text = resources.files("wearmaps").joinpath("data", PAPER_TABLE).read_text("utf-8")
    rows = [row for row in csv.DictReader(line for line in text.splitlines()
                                          if not line.startswith("#"))]
    table = pd.DataFrame(rows).set_index("symbol")
    for column in ("wear_change_minus25_pct", "wear_change_plus25_pct"):
        table[column] = pd.to_numeric(table[column].replace("", np.nan))
    return table


def oat_changes(sweep: xr.Dataset, mode: str, figure: str = "front_wear_mass"
                ) -> pd.DataFrame:
    """Change [%] of ``figure`` against the nominal case of ``mode``, one row per parameter
    and one column per factor (``wear_change_minus25_pct`` / ``..._plus25_pct`` for 0.75 and
    1.25, ``wear_change_x<factor>_pct`` otherwise)."""
    in_mode = sweep["mode"].values == mode
    parameters = sweep["parameter"].values
    nominal = sweep[figure].values[in_mode & (parameters == "nominal")]
    if nominal.size != 1:
        raise ValueError(f"the sweep has no nominal case in mode {mode}")
    rows: dict[str, dict[str, float]] = {}
    for k in np.flatnonzero(in_mode & (parameters != "nominal") & (parameters != "morris")):
        factor = float(sweep["factor"].values[k])
        column = {0.75: "wear_change_minus25_pct", 1.25: "wear_change_plus25_pct"}.get(
            round(factor, 9), f"wear_change_x{factor:g}_pct")
        rows.setdefault(str(parameters[k]), {})[column] = float(
            100.0 * (sweep[figure].values[k] / nominal[0] - 1.0))
    table = pd.DataFrame.from_dict(rows, orient="index")
    table.index.name = "symbol"
    return table


def largest_effect(table: pd.DataFrame) -> pd.Series:
    """The larger |change| of each parameter over its factors [%] (NaN-aware)."""
    return table.abs().max(axis=1, skipna=True)


def rank_agreement(ours: pd.DataFrame, paper: pd.DataFrame) -> tuple[float, int]:
    """Spearman's rank correlation of |effect| between two tables over their common
    symbols, and how many symbols it is taken over."""
    from scipy.stats import spearmanr

    common = [s for s in ours.index if s in paper.index]
    mine = largest_effect(ours.loc[common])
    theirs = largest_effect(paper.loc[common, ["wear_change_minus25_pct",
                                               "wear_change_plus25_pct"]])
    keep = np.isfinite(mine.values) & np.isfinite(theirs.values)
    if keep.sum() < 3:
        return float("nan"), int(keep.sum())
    rho = spearmanr(mine.values[keep], theirs.values[keep]).statistic
    return float(rho), int(keep.sum())


def side_by_side(ours: pd.DataFrame, paper: pd.DataFrame) -> pd.DataFrame:
    """Ours and the paper's -25 % / +25 % columns for every swept symbol, ours' order."""
    columns = ["wear_change_minus25_pct", "wear_change_plus25_pct"]
    table = ours.reindex(columns=columns).copy()
    for column in columns:
        table[f"paper_{column}"] = paper[column].reindex(table.index)
    return table


def morris_indices(sweep: xr.Dataset, problem: dict, trajectories: int, levels: int,
                   figure: str = "front_wear_mass") -> pd.DataFrame:
    """Morris's mu* and sigma of ``figure`` (SALib) from the sweep's Morris points, which
    must be in the order SALib's sampler gave them."""
    from SALib.analyze import morris as morris_analyze
    from SALib.sample import morris as morris_sample

    points = morris_sample.sample(problem, N=trajectories, num_levels=levels, seed=0)
    morris = sweep["parameter"].values == "morris"
    values = sweep[figure].values[morris]
    if values.size != points.shape[0]:
        raise ValueError(f"{values.size} Morris cases finished of {points.shape[0]}")
    result = morris_analyze.analyze(problem, points, values, num_levels=levels, seed=0)
    table = pd.DataFrame({"mu_star": result["mu_star"], "sigma": result["sigma"],
                          "mu_star_conf": result["mu_star_conf"]}, index=problem["names"])
    table.index.name = "symbol"
    return table.sort_values("mu_star", ascending=False)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def tornado(table: pd.DataFrame, paper: pd.DataFrame | None, path, title: str):
    """Tornado plot of the -25 % / +25 % changes [%], largest first, the paper's as marks."""
    plt = _pyplot()
    order = largest_effect(table).sort_values().index
    fig, ax = plt.subplots(figsize=(8, 0.32 * len(order) + 1.5))
    y = np.arange(len(order))
    for column, colour, label in (("wear_change_minus25_pct", "tab:blue", "-25 %"),
                                  ("wear_change_plus25_pct", "tab:red", "+25 %")):
        if column in table:
            ax.barh(y, table.loc[order, column].values, color=colour, alpha=0.75, label=label)
            if paper is not None:
                ax.plot(paper[column].reindex(order).values, y, "o", color=colour, mfc="white",
                        label=f"{label}, seed 002")
    ax.set_yticks(y, order)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("change of the front tyres' wear [%]")
    ax.set_title(title)
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def morris_plot(table: pd.DataFrame, path):
    """mu* against sigma of Morris's elementary effects, each parameter labelled."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 5))
    ax.scatter(table["mu_star"] * 1e6, table["sigma"] * 1e6)
    for name, row in table.iterrows():
        ax.annotate(str(name), (row["mu_star"] * 1e6, row["sigma"] * 1e6), fontsize=8)
    ax.set_xlabel("mu* of the front tyres' wear [mg]")
    ax.set_ylabel("sigma [mg]")
    ax.set_title("Morris screening (elementary effects)")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
