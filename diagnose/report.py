"""What a diagnosis writes: ``diagnosis.json``, ``diagnosis.nc`` and a self-contained
``report.html`` with the mismatch, the verdict and the fit before and after plotted."""

from __future__ import annotations

import html
import json
import math
from pathlib import Path

import numpy as np
import xarray as xr

from diagnose.diagnosis import Diagnosis
from toolbox.figures import png_base64, pyplot
from toolbox.files import atomic_output, write_netcdf


def json_ready(value):
    """``value`` with numpy scalars made Python numbers and non-finite floats None (JSON has
    no NaN), through nested dicts, lists and tuples."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_ready(v) for v in value]
    if isinstance(value, np.floating | np.integer):
        return json_ready(value.item())
    return value


def summary(d: Diagnosis) -> dict:
    """The JSON-ready summary (``diagnosis.json``)."""
    return json_ready({
        "verdict": d.verdict,
        "outcome": d.outcome,
        "mechanism": d.mechanism,
        "locations": [{"section": loc.label, "kind": loc.kind, "s_from_m": round(loc.s0, 1),
                       "s_to_m": round(loc.s1, 1), "t_from_s": round(loc.t0, 2),
                       "t_to_s": round(loc.t1, 2), "series": loc.series, "share": loc.share,
                       "p_value": loc.p_value} for loc in d.locations],
        "parameters": d.parameters,
        "heldout_error_before": round(d.heldout_error_before, 4),
        "heldout_error_after": round(d.heldout_error_after, 4),
        "heldout_error_unit": "RMS of the smoothed residual above the replay's floor, in "
                              "units of the noise (1: the noise alone)",
        "mismatching_series": d.mismatching,
        "series_energy": d.energies,
        "calibration": {"factors": d.calibration.factors, "errors": d.calibration.errors,
                        "strained_free_fit": d.strained},
        "ranking": d.ranking,
        "features": d.features,
        "operating_regions": d.regions,
        "replay_mode": d.replay.mode,
        "sections": [{"section": a, "kind": b, "s_from_m": round(c, 1), "s_to_m": round(e, 1)}
                     for a, b, c, e in d.replay.sections],
        "evaluations": d.evaluations,
        "wall_time_s": round(d.wall_time, 1),
    })


def dataset(d: Diagnosis) -> xr.Dataset:
    """Recorded, simulated before and after, and residual series over time (``diagnosis.nc``)."""
    comp = d.comparison
    keys = list(comp.keys)
    ds = xr.Dataset(
        {"recorded": (("time", "series"), comp.recorded),
         "simulated_before": (("time", "series"), d.simulated_before),
         "simulated_after": (("time", "series"), d.simulated_after),
         "residual_before": (("time", "series"), d.baseline.values),
         "noise": (("series",), comp.noise),
         "distance": (("time",), comp.s),
         "section": (("time",), comp.section.astype(np.int16)),
         "compared": (("time",), comp.use.astype(np.int8)),
         "heldout": (("time",), comp.test.astype(np.int8))},
        coords={"time": ("time", comp.time), "series": ("series", keys)})
    ds["time"].attrs.update(units="s", long_name="recording time")
    ds["distance"].attrs.update(units="m", long_name="distance along the replayed path")
    ds["residual_before"].attrs.update(units="1", long_name="(simulated - recorded) / noise, "
                                       "calibrated car, sensor offsets removed")
    ds["noise"].attrs.update(long_name="noise of each series (its own unit)")
    ds["compared"].attrs.update(long_name="1 where the sample is compared")
    ds["heldout"].attrs.update(long_name="1 where the sample is held out for judging")
    if d.best is not None and d.best.residual is not None:
        ds["residual_after"] = (("time", "series"), d.best.residual.values)
        ds["residual_after"].attrs.update(units="1", long_name="residual with the verdict's "
                                          "effect fitted")
    ds.attrs.update(title="diagnosis of a recording", verdict=d.verdict,
                    outcome=d.outcome, mechanism=d.mechanism or "none",
                    sections=json.dumps([list(s) for s in d.replay.sections]))
    return ds


def _shade(ax, d: Diagnosis) -> None:
    for loc in d.locations:
        ax.axvspan(loc.t0, loc.t1, color="tab:red", alpha=0.12, lw=0)


def fit_figure(d: Diagnosis) -> str:
    """Recorded against simulated (calibrated car, and with the verdict's effect) for the
    mismatching series, or the main ones when nothing mismatches (PNG, base64)."""
    plt = pyplot()
    comp = d.comparison
    keys = d.mismatching or [k for k in ("ay", "yaw_rate", "ax", "pedal_force", "vx")
                             if k in comp.keys][:3]
    keys = keys[:6] or comp.keys[:3]
    fig, axes = plt.subplots(len(keys), 1, figsize=(11, 2.2 * len(keys) + 0.6), sharex=True,
                             squeeze=False)
    use = comp.use
    for ax, key in zip(axes[:, 0], keys, strict=True):
        j = comp.column(key)
        t = np.where(use, comp.time, np.nan)
        ax.plot(t, comp.recorded[:, j], color="0.55", lw=0.6, label="recorded")
        ax.plot(t, d.simulated_before[:, j], color="tab:blue", lw=1.0,
                label="model, calibrated")
        if d.best is not None:
            ax.plot(t, d.simulated_after[:, j], color="tab:red", lw=1.0,
                    label=f"with {d.mechanism}")
        _shade(ax, d)
        ax.set_ylabel(key)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="upper right", fontsize=8, ncol=3)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle("Recorded and simulated (shaded: where the mismatch is located)")
    fig.tight_layout()
    return png_base64(fig, dpi=90)


def residual_figure(d: Diagnosis) -> str:
    """Smoothed normalised residuals before (and after) the fit, with the sections (PNG)."""
    plt = pyplot()
    comp = d.comparison
    fig, ax = plt.subplots(figsize=(11, 3.6))
    keys = d.mismatching or list(comp.keys)
    t = np.where(comp.use, comp.time, np.nan)
    for key in keys[:6]:
        j = comp.column(key)
        line, = ax.plot(t, d.baseline.smooth[:, j], lw=1.0, label=f"{key} before")
        if d.best is not None and d.best.residual is not None:
            ax.plot(t, d.best.residual.smooth[:, j], lw=1.0, ls="--", color=line.get_color(),
                    label=f"{key} after")
    for label, _kind, s0, s1 in d.replay.sections:
        inside = comp.use & (comp.s >= s0) & (comp.s < s1)
        if inside.any():
            ax.axvline(comp.time[inside][0], color="0.8", lw=0.8)
            ax.text(comp.time[inside][0], 1.0, f" {label}", transform=ax.get_xaxis_transform(),
                    va="top", fontsize=7, color="0.4")
    _shade(ax, d)
    ax.axhspan(-2, 2, color="0.9", zorder=0)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("residual / noise (0.5 s window)")
    ax.legend(fontsize=7, ncol=4)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return png_base64(fig, dpi=90)


def ranking_figure(d: Diagnosis) -> str:
    """Held-out error reduction of every hypothesis fitted in full (PNG, base64)."""
    plt = pyplot()
    rows = d.ranking[:10]
    fig, ax = plt.subplots(figsize=(8, 0.45 * max(len(rows), 1) + 1.2))
    if rows:
        names = [r["hypothesis"] for r in rows][::-1]
        values = [max(r["reduction"], -0.2) for r in rows][::-1]
        ax.barh(names, values, color=["tab:red" if v >= 0.3 else "tab:gray" for v in values])
        ax.axvline(0.3, color="k", lw=0.8, ls=":")
    else:
        ax.text(0.5, 0.5, "no hypothesis needed: nothing stands above the noise",
                ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel("held-out error reduction (dotted: what explains)")
    fig.tight_layout()
    return png_base64(fig, dpi=90)


def write(d: Diagnosis, out: Path, *, recording: str, scenario: str) -> list[Path]:
    """Write ``diagnosis.json``, ``diagnosis.nc`` and ``report.html`` into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    info = summary(d)
    info["recording"] = recording
    info["scenario"] = scenario
    written = []
    path = out / "diagnosis.json"
    with atomic_output(path) as temporary:
        temporary.write_text(json.dumps(info, indent=2), encoding="utf-8")
    written.append(path)
    written.append(write_netcdf(dataset(d), out / "diagnosis.nc"))
    images = {"Recorded and simulated": fit_figure(d),
              "Where the mismatch is": residual_figure(d),
              "Hypotheses judged on held-out data": ranking_figure(d)}
    figures = "".join(f"<h2>{html.escape(k)}</h2><img src='data:image/png;base64,{v}'/>"
                      for k, v in images.items())
    params = "".join(
        f"<tr><td>{html.escape(k)}</td><td>{v['value']:.4g} {html.escape(v['unit'])}</td>"
        f"<td>{v['error']:.2g}</td></tr>" for k, v in d.parameters.items())
    cal = "".join(f"<tr><td>{html.escape(k)}</td><td>{v:.3f}</td>"
                  f"<td>{d.calibration.errors.get(k, float('nan')):.2g}</td></tr>"
                  for k, v in d.calibration.factors.items())
    locations = "".join(
        f"<tr><td>{html.escape(x.label)}</td><td>{html.escape(x.kind)}</td>"
        f"<td>{x.s0:.0f}-{x.s1:.0f} m</td><td>{x.t0:.1f}-{x.t1:.1f} s</td>"
        f"<td>{html.escape(', '.join(x.series))}</td><td>{x.share:.0%}</td></tr>"
        for x in d.locations)
    page = f"""<!DOCTYPE html><html><head><meta charset='utf-8'><title>diagnosis</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:auto}}table{{border-collapse:collapse}}
td,th{{border:1px solid #999;padding:4px 8px}}img{{max-width:100%}}
.verdict{{font-size:1.1em;background:#f4f4f4;padding:10px;border-left:4px solid #c33}}</style>
</head><body><h1>Diagnosis of {html.escape(recording)}</h1>
<p>Model: {html.escape(scenario)} (replayed on the recording's {html.escape(d.replay.mode)})</p>
<p class='verdict'>{html.escape(d.verdict)}</p>
<p>Held-out error before: {d.heldout_error_before:.2f}, after: {d.heldout_error_after:.2f}
(RMS smoothed residual above the replay's floor, noise units).</p>
<h2>Fitted parameters</h2><table><tr><th>parameter</th><th>value</th><th>standard error</th>
</tr>{params or '<tr><td colspan=3>none</td></tr>'}</table>
<h2>Where it shows</h2><table><tr><th>section</th><th>kind</th><th>distance</th><th>time</th>
<th>series</th><th>share</th></tr>{locations or '<tr><td colspan=6>nowhere</td></tr>'}</table>
<h2>Calibration of the nominal car</h2><table><tr><th>factor</th><th>value</th>
<th>standard error</th></tr>{cal}</table>{figures}</body></html>"""
    path = out / "report.html"
    with atomic_output(path) as temporary:
        temporary.write_text(page, encoding="utf-8")
    written.append(path)
    return written
