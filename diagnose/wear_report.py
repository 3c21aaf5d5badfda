"""What a wear diagnosis writes: ``diagnosis.json``, ``diagnosis.nc`` and ``report.html``
(measured against predicted per wheel and cycle, before and after the verdict's fit)."""

from __future__ import annotations

import html
import json
from pathlib import Path

import numpy as np
import xarray as xr

from diagnose.report import json_ready
from diagnose.wear import WearDiagnosis
from diagnose.wear_prediction import Prediction
from toolbox.figures import png_base64, pyplot
from toolbox.files import atomic_output, write_netcdf

MG_PER_KM = 1e9  # kg/m to mg/km


def summary(d: WearDiagnosis, prediction: Prediction, extra: dict) -> dict:
    """The JSON-ready summary (``diagnosis.json``)."""
    data = d.data
    cycles = [{"cycle": c, "severity_m_s2": round(float(prediction.severity[i]), 4),
               "mean_speed_m_s": round(float(prediction.speed[i]), 3),
               "outside_map_share": round(float(prediction.outside[i]), 4),
               **({"surface": data.surfaces[i]} if data.surfaces else {})}
              for i, c in enumerate(data.cycles)]
    return json_ready({
        "verdict": d.verdict,
        "outcome": d.outcome,
        "mechanism": d.mechanism,
        "locations": d.locations,
        "parameters": d.parameters,
        "heldout_error_before": round(d.heldout_error_before, 4),
        "heldout_error_after": round(d.heldout_error_after, 4),
        "heldout_error_unit": "RMS of log(measured / predicted) on held-out cycles, in units "
                              "of the measurement noise (1: the noise alone)",
        "measurements": "wear (mass loss rate per wheel and cycle)",
        "calibration": d.calibration,
        "noise": {"relative": d.noise.relative, "weighing_resolution_kg": d.noise.resolution,
                  "source": d.noise.source},
        "chi_square": round(d.chi2, 3), "degrees_of_freedom": d.dof,
        "p_value": d.p_value,
        "ranking": d.ranking,
        "features": d.features,
        "prediction": prediction.method,
        "cycles": cycles,
        "notes": prediction.notes,
        **extra,
    })


def dataset(d: WearDiagnosis, prediction: Prediction) -> xr.Dataset:
    """Measured, predicted before and after, and the normalised residuals per cycle and wheel
    (``diagnosis.nc``)."""
    data = d.data
    dims = ("cycle", "wheel")
    ds = xr.Dataset(
        {"measured": (dims, data.measured), "predicted_model": (dims, data.predicted),
         "predicted_before": (dims, d.predicted_before),
         "predicted_after": (dims, d.predicted_after),
         "residual_before": (dims, d.z_before), "residual_after": (dims, d.z_after),
         "noise": (dims, data.sigma),
         "severity": (("cycle",), prediction.severity),
         "mean_speed": (("cycle",), prediction.speed),
         "outside_map_share": (("cycle",), prediction.outside)},
        coords={"cycle": ("cycle", list(data.cycles)), "wheel": ("wheel", list(data.wheels))})
    for name, text in (("measured", "measured tread mass lost per distance"),
                       ("predicted_model", "model's wear per distance, nominal wear law"),
                       ("predicted_before", "model's wear per distance, abrasion factor "
                        "calibrated"),
                       ("predicted_after", "model's wear per distance with the verdict's "
                        "hypothesis fitted")):
        ds[name].attrs.update(units="kg m-1", long_name=text)
    for name in ("residual_before", "residual_after"):
        ds[name].attrs.update(units="1", long_name="log(measured / predicted) / noise")
    ds["noise"].attrs.update(units="1", long_name="standard error of log(measured)")
    ds["severity"].attrs.update(units="m s-2", long_name="distance-weighted mean of "
                                "hypot(ax, ay) over the cycle")
    ds["mean_speed"].attrs.update(units="m s-1", long_name="mean speed over the cycle")
    ds["outside_map_share"].attrs.update(units="1", long_name="share of the cycle's distance "
                                         "outside the wear map's hull")
    ds.attrs.update(title="diagnosis of wear measurements", verdict=d.verdict,
                    outcome=d.outcome, mechanism=d.mechanism or "none",
                    prediction=prediction.method)
    return ds


def fit_figure(d: WearDiagnosis) -> str:
    """Measured against predicted per wheel over the cycles, before and after (PNG)."""
    plt = pyplot()
    data = d.data
    n_w = len(data.wheels)
    fig, axes = plt.subplots(1, n_w + 1, figsize=(4.0 * (n_w + 1), 4.2), squeeze=False)
    axes = axes[0]
    x = np.arange(len(data.cycles))
    for w, (ax, wheel) in enumerate(zip(axes[:n_w], data.wheels, strict=True)):
        measured = data.measured[:, w] * MG_PER_KM
        error = measured * data.sigma[:, w]
        ax.errorbar(x, measured, yerr=error, fmt="o", color="k", ms=4, capsize=2,
                    label="measured")
        ax.plot(x, d.predicted_before[:, w] * MG_PER_KM, "s", color="tab:blue", mfc="none",
                label="model, calibrated")
        if d.mechanism:
            ax.plot(x, d.predicted_after[:, w] * MG_PER_KM, "D", color="tab:red", ms=4,
                    label=f"with {d.mechanism}")
        ax.set_title(wheel)
        ax.set_xticks(x, data.cycles, rotation=60, fontsize=7)
        ax.set_ylabel("wear [mg/km]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    ax = axes[-1]
    top = 0.0
    for label, predicted, marker, colour in (
            ("calibrated", d.predicted_before, "s", "tab:blue"),
            *([(f"with {d.mechanism}", d.predicted_after, "D", "tab:red")]
              if d.mechanism else [])):
        ax.plot(predicted.ravel() * MG_PER_KM, data.measured.ravel() * MG_PER_KM, marker,
                color=colour, mfc="none" if marker == "s" else colour, ms=4, label=label)
        top = max(top, np.nanmax(predicted) * MG_PER_KM)
    top = max(top, np.nanmax(data.measured) * MG_PER_KM) * 1.1
    ax.plot([0, top], [0, top], color="0.5", lw=0.8)
    ax.set_xlim(0, top)
    ax.set_ylim(0, top)
    ax.set_xlabel("predicted [mg/km]")
    ax.set_ylabel("measured [mg/km]")
    ax.set_title("all wheels and cycles")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.suptitle("Measured and predicted wear per wheel and cycle (error bars: the noise)")
    fig.tight_layout()
    return png_base64(fig, dpi=80)


def residual_figure(d: WearDiagnosis) -> str:
    """Normalised residual per cycle and wheel before and after, as two maps (PNG)."""
    plt = pyplot()
    data = d.data
    panels = [("before (calibrated)", d.z_before)]
    if d.mechanism:
        panels.append((f"after ({d.mechanism})", d.z_after))
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 0.35 *
                                                       len(data.cycles) + 2.0), squeeze=False)
    limit = max(3.0, float(np.nanmax(np.abs(d.z_before))) if np.isfinite(d.z_before).any()
                else 3.0)
    for ax, (title, z) in zip(axes[0], panels, strict=True):
        image = ax.imshow(z, cmap="RdBu_r", vmin=-limit, vmax=limit, aspect="auto")
        ax.set_xticks(range(len(data.wheels)), data.wheels)
        ax.set_yticks(range(len(data.cycles)), data.cycles, fontsize=7)
        for (c, w), value in np.ndenumerate(z):
            if np.isfinite(value):
                ax.text(w, c, f"{value:+.1f}", ha="center", va="center", fontsize=7)
        ax.set_title(title)
        fig.colorbar(image, ax=ax, label="log(measured / predicted) / noise")
    fig.tight_layout()
    return png_base64(fig, dpi=80)


def ranking_figure(d: WearDiagnosis) -> str:
    """Held-out error reduction of every hypothesis (PNG)."""
    plt = pyplot()
    rows = d.ranking[:12]
    fig, ax = plt.subplots(figsize=(8, 0.4 * max(len(rows), 1) + 1.2))
    if rows:
        ax.barh([r["hypothesis"] for r in rows][::-1],
                [max(r["reduction"], -0.2) for r in rows][::-1],
                color=["tab:red" if r["hypothesis"] == d.ranking[0]["hypothesis"] and d.mechanism
                       else "tab:gray" for r in rows][::-1])
        ax.axvline(0.3, color="k", lw=0.8, ls=":")
    else:
        ax.text(0.5, 0.5, "no hypothesis tried: nothing stands above the noise (or too few "
                "cycles)", ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel("held-out error reduction (dotted: what explains)")
    fig.tight_layout()
    return png_base64(fig, dpi=80)


def write(d: WearDiagnosis, prediction: Prediction, out: Path, *, recording: str,
          scenario: str, extra: dict | None = None) -> list[Path]:
    """Write ``diagnosis.json``, ``diagnosis.nc`` and ``report.html`` into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    info = summary(d, prediction, {"recording": recording, "scenario": scenario,
                                   **(extra or {})})
    written = []
    path = out / "diagnosis.json"
    with atomic_output(path) as temporary:
        temporary.write_text(json.dumps(info, indent=2), encoding="utf-8")
    written.append(path)
    written.append(write_netcdf(dataset(d, prediction), out / "diagnosis.nc"))
    images = {"Measured and predicted wear": fit_figure(d),
              "Where the mismatch is (normalised residual per cycle and wheel)":
                  residual_figure(d),
              "Hypotheses judged on held-out cycles": ranking_figure(d)}
    figures = "".join(f"<h2>{html.escape(k)}</h2><img src='data:image/png;base64,{v}'/>"
                      for k, v in images.items())
    params = "".join(
        f"<tr><td>{html.escape(k)}</td><td>{v['value']:.4g} "
        f"{'' if v['unit'] == '1' else html.escape(v['unit'])}</td>"
        f"<td>{v['error']:.2g}</td></tr>" for k, v in {**d.calibration,
                                                        **d.parameters}.items())
    locations = "".join(
        f"<tr><td>{html.escape(x['cycle'])}</td><td>{x['wheel']}</td>"
        f"<td>{x['measured_mg_per_km']:.1f}</td><td>{x['z_before']:+.1f}</td>"
        f"<td>{'' if x['z_after'] is None else format(x['z_after'], '+.1f')}</td></tr>"
        for x in d.locations)
    notes = "".join(f"<li>{html.escape(n)}</li>" for n in prediction.notes)
    page = f"""<!DOCTYPE html><html><head><meta charset='utf-8'><title>wear diagnosis</title>
<style>body{{font-family:sans-serif;max-width:1300px;margin:auto}}table{{border-collapse:collapse}}
td,th{{border:1px solid #999;padding:4px 8px}}img{{max-width:100%}}
.verdict{{font-size:1.1em;background:#f4f4f4;padding:10px;border-left:4px solid #c33}}</style>
</head><body><h1>Wear diagnosis of {html.escape(recording)}</h1>
<p>Model: {html.escape(scenario)}; prediction: {html.escape(prediction.method)}
{html.escape(str((extra or {}).get('wear_map', '')))}</p>
<p class='verdict'>{html.escape(d.verdict)}</p>
<p>Held-out error before: {d.heldout_error_before:.2f}, after: {d.heldout_error_after:.2f}
(RMS of log(measured / predicted) on held-out cycles, noise units). Noise:
{html.escape(d.noise.source)}.</p>{'<ul>' + notes + '</ul>' if notes else ''}
<h2>Calibration and fitted parameters</h2><table><tr><th>parameter</th><th>value</th>
<th>standard error</th></tr>{params}</table>
<h2>Where it shows</h2><table><tr><th>cycle</th><th>wheel</th><th>measured [mg/km]</th>
<th>residual before</th><th>after</th></tr>
{locations or '<tr><td colspan=5>nowhere above the noise</td></tr>'}</table>{figures}
</body></html>"""
    path = out / "report.html"
    with atomic_output(path) as temporary:
        temporary.write_text(page, encoding="utf-8")
    written.append(path)
    return written
