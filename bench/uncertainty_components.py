"""Where the calibrated error bars' variance comes from, and how the few
degrees of freedom of the estimated σ could be counted (issue 18).

The virtual flights of bench/uncertainty.py (same seeds, same draws), the
calibrated case only.  For each held-out pixel the propagated horizontal
covariance is split into its components — the calibration's parameters
(their covariance), the photo's own tilt, heading and position (σ the
calibration estimated with ``photo_dof`` degrees of freedom), the pixel
and the ground — and the coverage of the 95 % radius is printed under
three ways of widening for the estimated σ:

- none: the σ as estimated;
- per component (DirectGeo's, ``uncertainty.ErrorModel.input_cov``): each
  estimated component's variance × ``widening_factor`` of its own
  degrees of freedom;
- Welch–Satterthwaite: the whole covariance × ``widening_factor`` of the
  effective degrees of freedom (Σ v)² / Σ v²/ν over the components'
  horizontal variances v (GUM G.4);

and, per component, with that one's σ taken as known (the others widened
as DirectGeo does): which widening a case's coverage rests on; and
DirectGeo's coverage apart for the flights whose calibration held the
position offset (the data did not determine it) and those that fitted it.

Not a gate: a tool for choosing how the degrees of freedom are counted.
Run: ``.venv/bin/python bench/uncertainty_components.py [--flights N]
[--cases nadir,hills]``.
"""

import math
import sys
import tempfile
from dataclasses import replace
from multiprocessing import Pool

import benchpath  # noqa: F401  (the plugin and tests/ on the path)
import numpy as np
import uncertainty as bench  # bench/uncertainty.py: its flights and draws

from directgeo.core import mapping
from directgeo.core.rigorous import uncertainty

COMPONENTS = ("parameters", "tilt", "heading", "position", "pixel and ground")


def one_flight(args):
    """(horizontal error (2,), {component: horizontal covariance (2, 2)},
    {component: degrees of freedom}, whether the calibration held the
    position offset) of each held-out pixel of a flight."""
    case, seed, folder = args
    drone, rng, metas, ref, result, ground, doc = bench.calibrated_flight(case, seed, folder)
    offset_held = not any(name in result.free for name in ("offset_east_m", "offset_north_m"))
    col, row = bench.pixels_of(case, len(metas), drone.flight.width, drone.flight.height)
    out = []
    for i, meta in enumerate(metas):
        if i in ref:
            continue
        truth, ok_t, _ = drone.true_ground_points(drone.shots[i], [col[i]], [row[i]])
        asked = (col[i] + rng.normal(0.0, bench.PIXEL_SIGMA_PX),
                 row[i] + rng.normal(0.0, bench.PIXEL_SIGMA_PX))
        mapper = mapping.mapper_for(meta, doc, ground, drone.epsg)
        point, ok, _ = mapper.pixel_to_ground([asked[0]], [asked[1]])
        if not (ok[0] and ok_t[0]):
            continue
        errors = mapping.error_model(mapper, doc, ground)
        prop = uncertainty.propagate(mapper.model, mapper.correction, meta, errors,
                                     [asked[0]], [asked[1]], mapper.surface)
        if not np.all(np.isfinite(prop.cov[0])):
            continue
        jac = prop.jacobian[0][:2]
        p, e = uncertainty._P, uncertainty._E
        columns = {"parameters": range(0, p), "tilt": [p, p + 1], "heading": [p + 2],
                   "position": [p + 3, p + 4, p + 5], "pixel and ground": range(e, e + 3)}
        # The input covariance with the photo's σ as estimated, not widened.
        base = replace(errors, photo_dof=(math.inf,) * 3).input_cov()
        parts = {}
        for name, cols in columns.items():
            cols = list(cols)
            parts[name] = jac[:, cols] @ base[np.ix_(cols, cols)] @ jac[:, cols].T
        tilt, heading, position = errors.photo_dof
        dof = {"parameters": math.inf, "tilt": tilt, "heading": heading,
               "position": position, "pixel and ground": math.inf}
        out.append((point[0, :2] - truth[0, :2], parts, dof, offset_held))
    return out


def r95(cov):
    return float(uncertainty.summarise(cov[None]).h95_m[0])


def report(case, rows):
    shares = {name: [] for name in COMPONENTS}
    estimated = ("tilt", "heading", "position")
    inside = {"none": [], "per component": [], "Welch–Satterthwaite": []}
    inside.update({"per component, %s known" % name: [] for name in estimated})
    inside.update({"per component, offset fitted": [], "per component, offset held": []})
    for err, parts, dof, offset_held in rows:
        total = sum(parts.values())
        trace = {name: float(np.trace(parts[name])) for name in COMPONENTS}
        for name in COMPONENTS:
            shares[name].append(trace[name] / sum(trace.values()))
        e = float(np.hypot(*err))
        inside["none"].append(e <= r95(total))
        widened = sum(parts[n] * uncertainty.widening_factor(dof[n]) for n in COMPONENTS)
        inside["per component"].append(e <= r95(widened))
        inside["per component, offset %s" % ("held" if offset_held else "fitted")].append(
            e <= r95(widened))
        for known in estimated:
            cov = sum(parts[n] * (1.0 if n == known else uncertainty.widening_factor(dof[n]))
                      for n in COMPONENTS)
            inside["per component, %s known" % known].append(e <= r95(cov))
        spread = sum(trace[n] ** 2 / dof[n] for n in COMPONENTS if math.isfinite(dof[n]))
        nu = sum(trace.values()) ** 2 / spread if spread > 0 else math.inf
        inside["Welch–Satterthwaite"].append(
            e <= r95(total * uncertainty.widening_factor(nu)))
    dof = rows[0][2]
    lines = ["%s, calibrated: %d pixels; degrees of freedom tilt %.1f, heading %.1f, "
             "position %.1f" % (case, len(rows), dof["tilt"], dof["heading"], dof["position"])]
    lines.append("  share of the horizontal variance (median): " + ", ".join(
        "%s %.2f" % (name, np.median(shares[name])) for name in COMPONENTS))
    for rule, hits in inside.items():
        if not hits:
            continue
        lo, hi = bench.wilson(int(np.sum(hits)), len(hits))
        lines.append("  coverage, widening %-35s %.1f %% (95 %% CI %.1f–%.1f %%, %d pixels)"
                     % (rule + ":", 100 * np.mean(hits), 100 * lo, 100 * hi, len(hits)))
    return lines


def main():
    flights = int(sys.argv[sys.argv.index("--flights") + 1]) if "--flights" in sys.argv \
        else 100
    cases = tuple(sys.argv[sys.argv.index("--cases") + 1].split(",")) if "--cases" in sys.argv \
        else ("nadir", "hills")
    lines = []
    with tempfile.TemporaryDirectory() as tmp, Pool(2) as pool:
        for case in cases:
            jobs = [(case, seed, tmp) for seed in range(flights)]
            rows = [r for flight in pool.map(one_flight, jobs, chunksize=4) for r in flight]
            lines += report(case, rows)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
