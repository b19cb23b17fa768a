"""Regenerate the measured tables of docs/separation.md (not collected by pytest).

Run: PYTHONPATH=$PWD python tests/separation/doc_tables.py

The seed's Figs. 6-11 show each artefact's profile by ADMsys (complete and simplified
models) against the reversal method. Here: the simulated rig in the seed's
configuration, k_B calibrated on a separate granite session whose profile is known to
0.5 um (standard; the seed's reversal gave 1.5 +- 1.0 um, 2 sigma), then each artefact.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import scipy.linalg

from gmpc.separation import (
    AdmsysRig,
    calibrate_kb,
    coefficient_matrix,
    readings_vector,
    s3p_profile,
    separate,
    simulate_admsys,
    unknown_layout,
)

DOC = Path(__file__).resolve().parents[2] / "docs" / "separation.md"
ARTS = (("granite", "granite straightedge", "6, 7"), ("artefact1", "artefact No. 1", "8, 9"),
        ("artefact2", "artefact No. 2", "10, 11"))


def basic_solution_straightness(readings, model):
    """Straightness from a pivoted-QR basic solution (zeros on the dropped columns)."""
    n, m = readings.n_positions, readings.n_runs
    c = coefficient_matrix(n, m, model).toarray()
    s = readings_vector(readings)
    q, r, piv = scipy.linalg.qr(c, mode="economic", pivoting=True)
    d = np.abs(np.diag(r))
    rank = int((d > d[0] * max(c.shape) * np.finfo(float).eps).sum())
    x = np.zeros(c.shape[1])
    x[piv[:rank]] = scipy.linalg.solve_triangular(r[:rank, :rank], (q.T @ s)[:rank])
    p = x[unknown_layout(n, m, model)["RP"]]
    mm = np.arange(n + 2.0)
    p = p - np.polyval(np.polyfit(mm, p, 1), mm)
    return float(np.ptp(p))


def main() -> None:
    rig = AdmsysRig()
    ref = simulate_admsys("granite", rig=rig, rng=101)
    known = ref.profile + np.random.default_rng(102).normal(0, 0.5, ref.profile.shape)
    cal = calibrate_kb(ref.readings, known, reference_std=0.5)
    out = []
    out.append(f"k_B calibrated on the granite session: {cal.value:.3f} +- {cal.std:.3f} um "
               f"(true k_B - (k_A + k_C) / 2 = {ref.kb_effective.mean():.3f} um; "
               f"sigma of one reading {cal.sigma:.3f} um, {cal.dof} dof).\n")
    summary = []
    profiles = []
    for k, (name, label, figs) in enumerate(ARTS):
        sim = simulate_admsys(name, rig=rig, rng=200 + k)
        res = {}
        for model in ("complete", "simplified"):
            res[model] = separate(sim.readings, spacing=rig.spacing, model=model, kb=cal)
        free = separate(sim.readings, spacing=rig.spacing, draws=0)
        s3p = s3p_profile(sim.readings, spacing=rig.spacing, kb=0.0)
        diff = float(np.abs(res["complete"].profile - res["simplified"].profile).max())
        for model in ("complete", "simplified"):
            st = res[model].straightness
            lo, hi = st.least_squares_interval
            summary.append([label, model, f"{np.ptp(sim.profile):.1f}",
                            f"{st.least_squares:.1f} [{lo:.1f}, {hi:.1f}]",
                            f"{st.minimum_zone:.1f}",
                            f"{basic_solution_straightness(sim.readings, model):.1f}"])
        summary.append([label, "no k_B information", f"{np.ptp(sim.profile):.1f}",
                        "not determined" if not free.determined else "?", "-",
                        f"S3P with k_B = 0: {s3p.straightness:.1f}"])
        band = res["complete"].band(2.0)
        rows = []
        for m in range(sim.profile.shape[0]):
            rows.append([f"{res['complete'].positions[m] / 1000:.0f}",
                         f"{sim.profile[m]:.2f}", f"{res['complete'].profile[m]:.2f}",
                         f"{band[0][m]:.2f} .. {band[1][m]:.2f}",
                         f"{res['simplified'].profile[m]:.2f}"])
        profiles.append((label, figs, diff, rows))
    head = ["artefact", "model", "true LS straightness (um)",
            "ADMsys LS straightness [95 % band] (um)", "ADMsys MZ (um)",
            "seed-style basic QR solution, LS (um)"]
    out.append(_table(head, summary))
    for label, figs, diff, rows in profiles:
        same = "are identical" if diff == 0 else f"differ by at most {diff:.1e} um"
        title = label[0].upper() + label[1:]
        out.append(f"\n**{title}** (the seed's Figs. {figs}). The complete and "
                   f"simplified models' profiles {same}.\n")
        out.append(_table(["x (mm)", "true profile (um)", "complete (um)",
                           "complete +-2 sigma band (um)", "simplified (um)"], rows))
    text = DOC.read_text()
    block = "<!-- tables -->\n" + "\n".join(out).strip() + "\n<!-- /tables -->"
    DOC.write_text(re.sub(r"<!-- tables -->.*?<!-- /tables -->", lambda _: block, text,
                          flags=re.S))


def _table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


if __name__ == "__main__":
    main()
