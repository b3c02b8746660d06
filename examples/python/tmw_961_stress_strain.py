# SPDX-License-Identifier: MIT
# %% [markdown]
# # The 961-sphere TMW pellet in uniaxial compression, from Python
#
# Reproduces the stress-strain figure of `pelletdem run scenarios/paper/tmw_961_uniaxial_crm1.2.json`
# with the calibrated TMW parameters (docs/calibration/tmw_961.json) over Table 4's experimental
# band. Cells in the `# %%` form open as a notebook in Jupyter (jupytext) or VS Code; as a plain
# script: `PYTHONPATH=build/python python3 examples/python/tmw_961_stress_strain.py` from the
# repository root (a run takes 2-5 minutes of one core). Plots need matplotlib
# (Debian: python3-matplotlib).

# %%
import json
import pathlib

import pelletdem

root = pathlib.Path(__file__).resolve().parents[2] if "__file__" in globals() else pathlib.Path.cwd()
scenario = json.loads((root / "scenarios/paper/tmw_961_uniaxial_crm1.2.json").read_text())
calibrated = json.loads((root / "docs/calibration/tmw_961.json").read_text())["parameters"]

# %% Apply the calibrated parameters (JSON pointers into the scenario).
for pointer, value in calibrated.items():
    *parents, key = pointer.strip("/").split("/")
    node = scenario
    for p in parents:
        node = node.setdefault(p, {})
    node[key] = value

# %% Run it (outputs in out/python_tmw_961, the same files `pelletdem run` writes).
run = pelletdem.run(scenario, out=root / "out/python_tmw_961", overwrite=True,
                    base_dir=root / "scenarios/paper")
s = run.summary
print(f"σ_f = {s['peak_stress_Pa'] / 1e6:.2f} MPa, ε_f = {s['strain_at_peak']:.4f}, "
      f"E = {s['youngs_modulus_Pa'] / 1e6:.0f} MPa, {s['bonds']['bonds_broken']} bonds broken")

# %% The curve against Table 4's TMW row (mean ± σ).
tables = json.loads((root / "data/paper_tables.json").read_text())
tmw = next(e for e in tables["table4_experiments"] if e["code"] == "TMW")["uniaxial"]
try:
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
    print("matplotlib is not installed: the figure pelletdem drew is", run.directory / "stress_strain.png")
if plt:
    curve = run.curve
    fig, ax = plt.subplots(figsize=(7, 4.5))
    (s_m, s_sd), (e_m, e_sd) = tmw["stress_MPa"], tmw["strain"]
    ax.add_patch(plt.Rectangle((e_m - e_sd, s_m - s_sd), 2 * e_sd, 2 * s_sd, color="0.8",
                               label="Table 4: σ_f, ε_f mean ± σ"))
    ax.plot(curve["strain"], curve["stress_Pa"] / 1e6, lw=2, label="pelletdem, 961 spheres")
    ax.plot(s["strain_at_peak"], s["peak_stress_Pa"] / 1e6, "ko")
    ax.set_xlabel("strain (-)")
    ax.set_ylabel("stress (MPa)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2)
    fig.tight_layout()
    # Beside the run directory, not in it (a run directory holds only the files its run wrote).
    fig.savefig(root / "out/python_tmw_961_stress_strain.png", dpi=150)
