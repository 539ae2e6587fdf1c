"""A Python client for notebooks and scripts: every read and write route, answers as pandas and xarray objects.

It needs httpx, numpy, pandas and pyarrow (and xarray for ``table``), nothing of the server's own stack: it talks
HTTP to a StabDB server, local or remote. Errors come back as one exception, ``StabDBError``, carrying the
server's envelope (code, message, and the details: field or line, column, value, message).

    from app.client import Client
    db = Client("http://127.0.0.1:8000", key="sdb_…")
    db.curves("btt-missile", "Cm_q", mach=0.8)          # a DataFrame, one row per point
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import httpx
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

if TYPE_CHECKING:
    import xarray as xr

ARROW = "application/vnd.apache.arrow.stream"
#: The server's condition fields in its order (app.derivatives.models.CONDITION_FIELDS, pinned by a test: the
#: client imports nothing of the server).
CONDITION_FIELDS = ("mach", "alpha_deg", "beta_deg", "offset_x", "offset_y", "offset_z", "delta_deg", "k",
                    "amplitude_deg", "reynolds")
UNITS = {"mach": "-", "alpha_deg": "deg", "beta_deg": "deg", "delta_deg": "deg", "amplitude_deg": "deg", "k": "-",
         "reynolds": "-", "offset_x": "as stored", "offset_y": "as stored", "offset_z": "as stored"}


class StabDBError(Exception):
    """An error answer of the server: HTTP ``status``, the envelope's ``code`` and ``message``, and its
    ``details`` (each a dict with field or line, column, value and message)."""

    def __init__(self, status: int, code: str, message: str, details: list[dict[str, Any]]):
        super().__init__(f"{status} {code}: {message}")
        self.status, self.code, self.message, self.details = status, code, message, details


@dataclass(frozen=True)
class Modes:
    """A modal analysis: ``table`` (one row per mode: mode, eigenvalue [1/s], wn [rad/s], zeta, period [s], t_half
    and t_double [s], cycles_to_half, stable), the trim, the derivatives used, and the whole answer in ``raw``."""

    table: pd.DataFrame
    trim: dict[str, Any]
    used: pd.DataFrame
    warnings: list[str]
    raw: dict[str, Any]

    def _repr_html_(self) -> str:
        notes = "".join(f"<li>{w}</li>" for w in self.warnings)
        return str(self.table.to_html(index=False)) + (f"<ul>{notes}</ul>" if notes else "")


def _frame(content: bytes) -> pd.DataFrame:
    return pq.read_table(io.BytesIO(content)).to_pandas()


class Client:
    """One StabDB server. ``key``: an API key (``sdb_…``) for writes, or for reads on a server that needs one."""

    def __init__(self, base_url: str, key: str | None = None, timeout: float = 120.0) -> None:
        headers = {"Authorization": f"Bearer {key}"} if key else {}
        self.http = httpx.Client(base_url=base_url.rstrip("/"), headers=headers, timeout=timeout)

    def close(self) -> None:
        self.http.close()

    def __enter__(self) -> Client:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ---- transport --------------------------------------------------------------------------------------------

    def _call(self, method: str, path: str, **kw: Any) -> httpx.Response:
        r = self.http.request(method, path, **kw)
        if r.status_code >= 400:
            try:
                err = r.json()["error"]
                raise StabDBError(r.status_code, err["code"], err["message"], err.get("details") or [])
            except (ValueError, KeyError, TypeError):
                raise StabDBError(r.status_code, "http", r.text[:500], []) from None
        return r

    def _json(self, method: str, path: str, **kw: Any) -> Any:
        return self._call(method, path, **kw).json()

    # ---- configurations, sources, coefficients ----------------------------------------------------------------

    def configurations(self) -> pd.DataFrame:
        return pd.DataFrame(self._json("GET", "/api/v1/configurations"))

    def configuration(self, slug: str) -> dict[str, Any]:
        return self._json("GET", f"/api/v1/configurations/{slug}")  # type: ignore[no-any-return]

    def create_configuration(self, body: dict[str, Any]) -> dict[str, Any]:
        return self._json("POST", "/api/v1/configurations", json=body)  # type: ignore[no-any-return]

    def update_configuration(self, slug: str, patch: dict[str, Any]) -> dict[str, Any]:
        return self._json("PATCH", f"/api/v1/configurations/{slug}", json=patch)  # type: ignore[no-any-return]

    def put_mass_case(self, slug: str, name: str, body: dict[str, Any]) -> dict[str, Any]:
        return self._json("PUT", f"/api/v1/configurations/{slug}/mass-cases/{name}", json=body)  # type: ignore[no-any-return]

    def sources(self) -> pd.DataFrame:
        return pd.DataFrame(self._json("GET", "/api/v1/sources"))

    def source(self, slug: str) -> dict[str, Any]:
        return self._json("GET", f"/api/v1/sources/{slug}")  # type: ignore[no-any-return]

    def create_source(self, body: dict[str, Any]) -> dict[str, Any]:
        return self._json("POST", "/api/v1/sources", json=body)  # type: ignore[no-any-return]

    def update_source(self, slug: str, patch: dict[str, Any]) -> dict[str, Any]:
        return self._json("PATCH", f"/api/v1/sources/{slug}", json=patch)  # type: ignore[no-any-return]

    def coefficients(self, family: str | None = None) -> pd.DataFrame:
        return pd.DataFrame(self._json("GET", "/api/v1/coefficients", params={"family": family} if family else {}))

    # ---- reading values ---------------------------------------------------------------------------------------

    def derivatives(self, limit: int = 10_000, **filters: Any) -> pd.DataFrame:
        """Stored values matching ``filters`` (any query field of GET /api/v1/derivatives), every page read."""
        frames, offset = [], 0
        while True:
            r = self._call("GET", "/api/v1/derivatives", params={**filters, "limit": limit, "offset": offset,
                                                                  "format": "parquet"})
            t = pq.read_table(io.BytesIO(r.content))
            frames.append(t.to_pandas())
            total = int((t.schema.metadata or {}).get(b"total", b"0"))
            offset += limit
            if offset >= total:
                return pd.concat(frames, ignore_index=True)

    def curves(self, configuration: str, coefficient: str | list[str], mach: float | None = None,
               beta_deg: float = 0.0, source: str | list[str] | None = None, **index: Any) -> pd.DataFrame:
        """A tidy DataFrame of GET /api/v1/curves: one row per point (the x variable, value, uncertainty, batch,
        every index field, and configuration, coefficient, source, kind, axes, units, note). ``index``: the
        route's other options (x, alpha_deg, offset_x/y/z, units, axes)."""
        params = {"configuration": configuration, "coefficient": coefficient, "beta_deg": beta_deg,
                  "format": "parquet", **index}
        if mach is not None:
            params["mach"] = mach
        if source is not None:
            params["source"] = source
        return _frame(self._call("GET", "/api/v1/curves", params=params).content)

    def table(self, configuration: str, coefficient: str, source: str) -> xr.DataArray:
        """Every stored value of one coefficient from one source as an ``xarray.DataArray`` over the index fields
        that vary (mach, alpha_deg, beta_deg, offset_x, …), NaN where nothing is stored; units, axes and the
        source's provenance in ``attrs``, one-valued fields as scalar coordinates."""
        import xarray as xr

        df = self.derivatives(configuration=configuration, coefficient=coefficient, source=source)
        if df.empty:
            raise StabDBError(404, "not_found", f"no stored {coefficient} of {configuration} from {source}", [])
        dims = [f for f in CONDITION_FIELDS if df[f].notna().any() and df[f].nunique(dropna=False) > 1]
        fixed = {f: df[f].iloc[0] for f in CONDITION_FIELDS if f not in dims and df[f].notna().all()}
        if any(df[d].isna().any() for d in dims):
            bad = next(d for d in dims if df[d].isna().any())
            raise StabDBError(422, "invalid", f"{coefficient}: stored both with and without {bad}; "
                                              "ask for the single vehicle or the formation part with derivatives()", [])
        grid = df.set_index(dims)["value"]
        if grid.index.has_duplicates:
            raise StabDBError(422, "invalid", f"{coefficient}: several values at one point of {dims} (k, amplitude "
                                              "or Reynolds variants); use derivatives()", [])
        full = grid.to_xarray() if dims else xr.DataArray(float(grid.iloc[0]))
        src = self.source(source)
        axes = sorted(df["axes"].unique())
        full = full.assign_coords({k: float(v) for k, v in fixed.items()})
        full.name = coefficient
        full.attrs.update({"configuration": configuration, "source": source, "source_kind": src["kind"],
                           "source_name": src["name"], "citation": src.get("citation", ""), "axes": "/".join(axes),
                           "units": "per rad (derivatives) or absolute (coefficients)",
                           "stored_values": len(df),
                           "dimension_units": {d: UNITS[d] for d in dims}})
        return full

    def convert(self, kind: str, body: dict[str, Any]) -> dict[str, Any]:
        """POST /api/v1/convert/{axes|units|mrp|combined}: derivatives given in ``body``, converted."""
        return self._json("POST", f"/api/v1/convert/{kind}", json=body)  # type: ignore[no-any-return]

    def interpolate(self, configuration: str, coefficient: str, mach: float, alpha_deg: float, beta_deg: float = 0.0,
                    **options: Any) -> dict[str, Any]:
        return self._json("GET", "/api/v1/values/interpolate", params={  # type: ignore[no-any-return]
            "configuration": configuration, "coefficient": coefficient, "mach": mach, "alpha_deg": alpha_deg,
            "beta_deg": beta_deg, **options})

    def compare(self, configuration: str, coefficient: str, sources: list[str], mach: float, beta_deg: float = 0.0,
                **options: Any) -> pd.DataFrame:
        """GET /api/v1/compare as one row per common point: x, each source's value, difference, combined σ."""
        ans = self._json("GET", "/api/v1/compare", params={"configuration": configuration, "coefficient": coefficient,
                                                             "source": sources, "mach": mach, "beta_deg": beta_deg,
                                                             **options})
        rows = [{"x": p["x"], **{f"value_{s}": v for s, v in p["values"].items()}, "difference": p["difference"],
                 "combined_uncertainty": p["combined_uncertainty"], "exceeds": p["exceeds"]} for p in ans["points"]]
        frame = pd.DataFrame(rows)
        frame.attrs.update({k: v for k, v in ans.items() if k != "points"})
        return frame

    def quality(self, configuration: str, **options: Any) -> dict[str, Any]:
        return self._json("GET", "/api/v1/quality", params={"configuration": configuration, **options})  # type: ignore[no-any-return]

    def suspects(self, configuration: str | None = None, reviewed: bool | None = None) -> pd.DataFrame:
        """The sweeps the ingests flagged as suspect (GET /api/v1/derivatives/suspects), one row each."""
        params = {k: v for k, v in (("configuration", configuration),
                                    ("reviewed", None if reviewed is None else str(reviewed).lower())) if v is not None}
        return pd.DataFrame(self._json("GET", "/api/v1/derivatives/suspects", params=params))

    def review_suspect(self, flag_id: int) -> dict[str, Any]:
        """Mark a flag reviewed by this client's key (analyses stop warning of it)."""
        return self._json("POST", f"/api/v1/derivatives/suspects/{flag_id}/review")  # type: ignore[no-any-return]

    def index(self, configuration: str) -> dict[str, Any]:
        return self._json("GET", "/api/v1/index", params={"configuration": configuration})  # type: ignore[no-any-return]

    # ---- analysis ---------------------------------------------------------------------------------------------

    def modes(self, request: dict[str, Any]) -> Modes:
        """POST /api/v1/analysis/modes with the same body (``{"stored": {...}}`` or ``{"inline": {...}}``)."""
        ans = self._json("POST", "/api/v1/analysis/modes", json=request)
        rows = []
        for m in ans["modes"]:
            ev = m["eigenvalue"]
            rows.append({"mode": m["name"], "eigenvalue": complex(ev["re"], ev["im"]), "wn": m["wn"], "zeta": m["zeta"],
                         "period": m["period"], "t_half": m["t_half"], "t_double": m["t_double"],
                         "cycles_to_half": m["cycles_to_half"], "stable": m["stable"]})
        return Modes(pd.DataFrame(rows), ans.get("trim", {}), pd.DataFrame(ans.get("derivatives_used", [])),
                     list(ans.get("warnings", [])), ans)

    def root_locus(self, request: dict[str, Any]) -> pd.DataFrame:
        """POST /api/v1/analysis/root-locus as an Arrow stream: one row per (locus, branch, swept value) with
        derivative, branch, mode_at_nominal, upper, value [per rad], re [1/s], im [rad/s], wn, zeta, mode; the
        nominal roots, crossings and warnings in ``attrs``."""
        return self._arrow("/api/v1/analysis/root-locus", request)

    def sensitivity(self, request: dict[str, Any]) -> dict[str, Any]:
        return self._json("POST", "/api/v1/analysis/sensitivity", json=request)  # type: ignore[no-any-return]

    def uncertainty(self, request: dict[str, Any]) -> pd.DataFrame:
        """POST /api/v1/analysis/uncertainty as an Arrow stream: the cloud samples (mode, re, im), each mode's
        quantiles and probabilities in ``attrs["modes"]``."""
        return self._arrow("/api/v1/analysis/uncertainty", request)

    def response(self, request: dict[str, Any]) -> pd.DataFrame:
        """POST /api/v1/analysis/response as a DataFrame indexed by t [s]: states, alpha_deg, beta_deg, controls."""
        return self._arrow("/api/v1/analysis/response", request).set_index("t")

    def report(self, request: dict[str, Any]) -> str:
        return self._call("POST", "/api/v1/analysis/report", json=request).text

    def reduce(self, path: str | Path, **form: Any) -> dict[str, Any]:
        """POST /api/v1/reduction/oscillation with a time-history file and the form fields of the route."""
        p = Path(path)
        return self._json("POST", "/api/v1/reduction/oscillation",  # type: ignore[no-any-return]
                          files={"file": (p.name, p.read_bytes())}, data={k: str(v) for k, v in form.items()})

    def _arrow(self, path: str, request: dict[str, Any]) -> pd.DataFrame:
        import json

        r = self._call("POST", path, json=request, headers={"Accept": ARROW})
        table = pa.ipc.open_stream(r.content).read_all()
        frame = table.to_pandas()
        for col in frame.columns:  # dictionary-encoded names arrive as categories: plain strings are friendlier
            if isinstance(frame[col].dtype, pd.CategoricalDtype):
                frame[col] = frame[col].astype(str)
        frame.attrs.update({k.decode(): json.loads(v) for k, v in (table.schema.metadata or {}).items()})
        return frame

    # ---- writing ----------------------------------------------------------------------------------------------

    def ingest(self, data: pd.DataFrame | str | Path, *, configuration: str | None = None, source: str | None = None,
               on_conflict: str = "reject", units: str = "per_rad", angle_units: str = "deg", axes: str = "body",
               dry_run: bool = False) -> dict[str, Any]:
        """Send a DataFrame (as Parquet) or a CSV/Parquet file through POST /api/v1/ingest: the server's own
        validation, all or nothing. A rejected file raises StabDBError with each bad cell in ``details``."""
        if isinstance(data, pd.DataFrame):
            buf = io.BytesIO()
            pq.write_table(pa.Table.from_pandas(data, preserve_index=False), buf)
            name, content = "dataframe.parquet", buf.getvalue()
        else:
            p = Path(data)
            name, content = p.name, p.read_bytes()
        form = {"on_conflict": on_conflict, "units": units, "angle_units": angle_units, "axes": axes,
                "dry_run": str(dry_run).lower()}
        form.update({k: v for k, v in (("configuration", configuration), ("source", source)) if v is not None})
        return self._json("POST", "/api/v1/ingest", files={"file": (name, content)}, data=form)  # type: ignore[no-any-return]

    def write_values(self, values: list[dict[str, Any]], on_conflict: str = "reject",
                     dry_run: bool = False) -> dict[str, Any]:
        return self._json("POST", "/api/v1/derivatives", json={  # type: ignore[no-any-return]
            "values": values, "on_conflict": on_conflict, "dry_run": dry_run})

    def import_file(self, fmt: str, path: str | Path, **options: Any) -> dict[str, Any]:
        """POST /api/v1/import/{datcom|daveml|avl} with the file and the route's form options."""
        p = Path(path)
        return self._json("POST", f"/api/v1/import/{fmt}", files={"file": (p.name, p.read_bytes())},  # type: ignore[no-any-return]
                          data={k: str(v) for k, v in options.items() if v is not None})

    def export(self, fmt: str, configuration: str, source: str) -> bytes:
        """GET /api/v1/export/{daveml|jsbsim|mat}: the file's bytes."""
        return self._call("GET", f"/api/v1/export/{fmt}", params={"configuration": configuration,
                                                                  "source": source}).content

    def keys(self) -> pd.DataFrame:
        """API keys (admin key needed): id, role, name, prefix, created, revoked."""
        return pd.DataFrame(self._json("GET", "/api/v1/keys"))

    def create_key(self, role: str, name: str = "") -> dict[str, Any]:
        """A new key (admin key needed); the answer holds the key itself, shown this once."""
        return self._json("POST", "/api/v1/keys", json={"role": role, "name": name})  # type: ignore[no-any-return]

    def revoke_key(self, key_id: int) -> dict[str, Any]:
        return self._json("DELETE", f"/api/v1/keys/{key_id}")  # type: ignore[no-any-return]

    def batches(self) -> pd.DataFrame:
        return pd.DataFrame(self._json("GET", "/api/v1/ingest"))

    def batch(self, batch: int) -> dict[str, Any]:
        return self._json("GET", f"/api/v1/ingest/{batch}")  # type: ignore[no-any-return]

    def rollback(self, batch: int) -> dict[str, Any]:
        return self._json("DELETE", f"/api/v1/ingest/{batch}")  # type: ignore[no-any-return]


__all__ = ["Client", "Modes", "StabDBError"]
