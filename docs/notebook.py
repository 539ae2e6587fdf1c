# %% [markdown]
# # StabDB from a notebook
#
# The example notebook of `app.client` (jupytext "percent" format: open it in Jupyter with jupytext, or run it as a
# script). `tests/client/test_client.py` runs it top to bottom against a real server. Start one with `make run`;
# set STABDB_URL (default http://127.0.0.1:8000) and, for writes on a keyed server, STABDB_KEY.

# %%
import os

from app.client import Client

db = Client(os.environ.get("STABDB_URL", "http://127.0.0.1:8000"), key=os.environ.get("STABDB_KEY"))

# %% [markdown]
# A derivative curve: one row per stored point, every source that holds it.

# %%
curve = db.curves("btt-missile", "Cm_q", mach=0.8)
print(curve[["source", "alpha_deg", "value", "uncertainty"]].head())

# %% [markdown]
# The whole stored table of one coefficient and source as an `xarray.DataArray` (NaN where nothing is stored),
# ready for `.interp()` or plotting.

# %%
cm_q = db.table("btt-missile", "Cm_q", "seed003-btt-datcom")
print(cm_q.dims, cm_q.attrs["source_kind"])

# %% [markdown]
# The modes of the stored model at a flight condition (in a notebook, `modes` alone shows the mode table).

# %%
modes = db.modes({"stored": {"configuration": "btt-missile", "condition": {"mach": 0.8, "altitude": 3048},
                             "motion": {"alpha_deg": 1.5, "load_factor": 1}}})
print(modes.table[["mode", "wn", "zeta", "t_half"]])

# %% [markdown]
# What Cm_q does to them: a root locus, one row per branch point.

# %%
locus = db.root_locus({"stored": {"configuration": "btt-missile", "condition": {"mach": 0.8, "altitude": 3048},
                                  "motion": {"alpha_deg": 1.5}}, "derivative": "Cm_q", "steps": 101})
print(locus.groupby("mode_at_nominal")["zeta"].agg(["min", "max"]))
