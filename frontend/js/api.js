// Talking to the StabDB API: every failure becomes a sentence a user can act on.
// ``status`` and ``body`` keep what the server said (the error envelope: an ingest's report rides in it).
export class ApiError extends Error {
  constructor(message, status = 0, body = null) {
    super(message);
    this.status = status;
    this.body = body;
  }
}

function explain(status, body) {
  const err = body && body.error;
  if (!err) return `The server answered ${status} without an explanation.`;
  const details = (err.details || []).slice(0, 3).map((d) => {
    const where = [d.line != null ? `line ${d.line}` : "", d.field || d.column || ""].filter(Boolean).join(", ");
    return where ? `${where}: ${d.message}` : d.message;
  });
  return [err.message, ...details].filter(Boolean).join(" — ");
}

// The API key (when the server needs one for writes, or for reads): kept for this browser tab only.
export function authHeaders() {
  const key = sessionStorage.getItem("stabdb-key");
  return key ? { authorization: `Bearer ${key}` } : {};
}

export function setKey(key) {
  if (key) sessionStorage.setItem("stabdb-key", key); else sessionStorage.removeItem("stabdb-key");
}

// Read your own writes behind read replicas: a write's answer names the store version it made (StabDB-Version);
// every request sends the highest one seen back, so a read is answered from a replica that has it, or from the
// primary (docs/deployment.md). Kept for this tab, as the key is.
function sentVersion(headers) {
  const seen = sessionStorage.getItem("stabdb-version");
  if (seen) headers["stabdb-version"] = seen;
}

function keepVersion(response) {
  const v = Number(response.headers.get("stabdb-version"));
  if (Number.isSafeInteger(v) && v > Number(sessionStorage.getItem("stabdb-version") || 0)) {
    sessionStorage.setItem("stabdb-version", String(v));
  }
}

// ``raw``: the Response itself once it is known to be a success (downloads read it as a Blob); an error is
// always an ApiError with the envelope kept.
export async function api(path, { params = {}, body, method, form, raw = false } = {}) {
  const url = new URL(path, location.origin);
  for (const [k, v] of Object.entries(params)) {
    if (v === "" || v == null) continue;
    (Array.isArray(v) ? v : [v]).forEach((x) => url.searchParams.append(k, x));
  }
  const init = { method: method || (body || form ? "POST" : "GET"), headers: authHeaders() };
  if (body !== undefined) { init.body = JSON.stringify(body); init.headers["content-type"] = "application/json"; }
  if (form) init.body = form;
  sentVersion(init.headers);
  let r;
  try { r = await fetch(url, init); } catch (e) { throw new ApiError(`The StabDB server could not be reached (${e.message}).`); }
  keepVersion(r);
  if (raw && r.ok) return r;
  const text = await r.text();
  let data;
  try { data = text ? JSON.parse(text) : null; } catch { data = null; }
  if (!r.ok) throw new ApiError(explain(r.status, data), r.status, data);
  return data;
}

export function showError(message) {
  document.getElementById("error").textContent = message || "";
}


// One number format for every table and note: 4 significant digits, engineering notation (exponent a multiple
// of 3) outside 0.001 … 9999, so 6.32e-8 and 2.33e-6 read alike ("63.20e-9", "2.330e-6").
export function eng(x, digits = 4) {
  if (x == null || Number.isNaN(Number(x))) return "—";
  const v = Number(x);
  if (v === 0 || !Number.isFinite(v)) return String(v);
  const a = Math.abs(v);
  if (a >= 1e-3 && a < 1e4) return v.toPrecision(digits);
  const e3 = Math.floor(Math.log10(a) / 3) * 3;
  return `${(v / 10 ** e3).toPrecision(digits)}e${e3}`;
}
