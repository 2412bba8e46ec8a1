// encroute's page: the chart as a map, a vessel form, start and goal by click or text, the
// route with its waypoints, report, Table 1 and downloads. Everything it loads comes from the
// server that served it; window.encroute exposes the state for tests.
"use strict";

const state = { info: null, from: null, to: null, route: null, request: null, pending: 0 };
const $ = (id) => document.getElementById(id);
const form = $("vessel");
const STORE = "encroute.vessel";

// ---- positions as mariners write them ----------------------------------------------------
function dm(value, pos, neg, width) {
  const hemi = value < 0 ? neg : pos;
  const a = Math.abs(value);
  let deg = Math.floor(a);
  let min = (a - deg) * 60;
  if (min >= 59.9995) { deg += 1; min = 0; }
  return String(deg).padStart(width, "0") + "°" + min.toFixed(3).padStart(6, "0") + "′" + hemi;
}
function formatDM(lat, lon) { return dm(lat, "N", "S", 2) + " " + dm(lon, "E", "W", 3); }
function formatPos(lat, lon) { return lat.toFixed(5) + "," + lon.toFixed(5); }

// ---- the map -----------------------------------------------------------------------------
const map = L.map("map", { zoomControl: true, maxZoom: 18, minZoom: 2 });
let chartLayer = null;
let gridLayer = null;

const NmScale = L.Control.extend({
  options: { position: "bottomleft" },
  onAdd() {
    this.el = L.DomUtil.create("div", "nm-scale");
    map.on("zoomend moveend", () => this.update());
    return this.el;
  },
  update() {
    const y = map.getSize().y / 2;
    const a = map.containerPointToLatLng([0, y]);
    const b = map.containerPointToLatLng([100, y]);
    const nmPer100 = map.distance(a, b) / 1852;
    const steps = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000];
    const nm = steps.filter((s) => s <= nmPer100 * 1.5).pop() || steps[0];
    this.el.style.width = Math.round((100 * nm) / nmPer100) + "px";
    this.el.textContent = nm + " NM";
  },
});
L.control.scale({ metric: true, imperial: false }).addTo(map);
new NmScale().addTo(map);

map.on("mousemove", (e) => { $("cursor").textContent = formatDM(e.latlng.lat, e.latlng.lng); });

const routeLayer = L.polyline([], { color: "#d61828", weight: 4 }).addTo(map);
const waypointLayer = L.layerGroup().addTo(map);
const noteLayer = L.layerGroup().addTo(map);
function endMarker(colour) {
  return L.circleMarker([0, 0], { radius: 8, color: "#fff", weight: 2, fillColor: colour, fillOpacity: 1 });
}
const markers = { from: null, to: null };

function place(which, latlng) {
  state[which] = { lat: latlng.lat, lon: latlng.lng };
  $(which).value = formatPos(latlng.lat, latlng.lng);
  if (!markers[which]) {
    // Circle markers cannot be dragged in Leaflet: a draggable marker with the default icon
    // carries the point, and the circle shows which end it is.
    const m = L.marker(latlng, { draggable: true, title: which === "from" ? "start" : "goal" });
    m.on("dragend", () => { place(which, m.getLatLng()); plan(); });
    m.bindTooltip(which === "from" ? "start" : "goal", { permanent: true, direction: "right", className: "end-label" });
    markers[which] = m.addTo(map);
  } else {
    markers[which].setLatLng(latlng);
  }
}

map.on("click", (e) => {
  if (!state.from || (state.from && state.to)) {
    if (state.from && state.to) { clearEnds(); }
    place("from", e.latlng);
  } else {
    place("to", e.latlng);
    plan();
  }
});

// ---- the vessel form, remembered between visits ---------------------------------------------
function readForm() {
  const f = new FormData(form);
  const num = (k) => { const v = f.get(k); return v === null || v === "" ? null : Number(v); };
  return {
    draft: num("draft"), ukc: num("ukc") || 0, clearance: num("clearance") || 0,
    air_draft: num("air_draft"), turn_radius: num("turn_radius"), cell_m: num("cell_m"),
    algorithm: f.get("algorithm") || null, weights: f.get("weights") || "",
    smooth: form.elements.smooth.checked, overlay: form.elements.overlay.checked,
  };
}
function saveForm() { localStorage.setItem(STORE, JSON.stringify(readForm())); }
function loadForm() {
  let saved = null;
  try { saved = JSON.parse(localStorage.getItem(STORE) || "null"); } catch (e) { saved = null; }
  if (!saved) return;
  for (const [k, v] of Object.entries(saved)) {
    const el = form.elements[k];
    if (!el) continue;
    if (el.type === "checkbox") el.checked = !!v; else el.value = v === null ? "" : v;
  }
}
function vessel(v) {
  const out = { draft: v.draft, ukc: v.ukc, clearance: v.clearance };
  if (v.air_draft !== null) out.air_draft = v.air_draft;
  if (v.turn_radius) out.turn_radius = v.turn_radius;
  if (v.cell_m !== null) out.cell_m = v.cell_m;
  return out;
}
function vesselQuery(v) {
  return Object.entries(vessel(v)).map(([k, x]) => k + "=" + encodeURIComponent(x)).join("&");
}
function safetyDepth(v) { return (v.draft || 0) + (v.ukc || 0); }

function refreshLayers() {
  const v = readForm();
  const chartUrl = "/tiles/chart/{z}/{x}/{y}.png?safety_depth=" + safetyDepth(v);
  if (!chartLayer) {
    chartLayer = L.tileLayer(chartUrl, { maxZoom: 18, attribution: "ENC: NOAA · not for navigation" }).addTo(map);
  } else {
    chartLayer.setUrl(chartUrl);
  }
  if (gridLayer) { map.removeLayer(gridLayer); gridLayer = null; }
  if (v.overlay && v.draft !== null) {
    gridLayer = L.tileLayer("/tiles/grid/{z}/{x}/{y}.png?" + vesselQuery(v), { maxZoom: 18, opacity: 1 }).addTo(map);
  }
}

form.addEventListener("change", () => { saveForm(); refreshLayers(); if (state.from && state.to) plan(); });

// ---- requests ----------------------------------------------------------------------------
function busy(on, text) {
  state.pending += on ? 1 : -1;
  $("busy").hidden = state.pending <= 0;
  if (text) $("busy-text").textContent = text;
}
function showError(body) {
  noteLayer.clearLayers();
  const el = $("error");
  if (!body) { el.hidden = true; el.textContent = ""; return; }
  el.hidden = false;
  el.textContent = body.error || String(body);
  if (body.nearest) {
    const n = body.nearest;
    L.circleMarker([n.lat, n.lon], { radius: 7, color: "#0a7", weight: 3, fill: false })
      .bindTooltip("nearest navigable water (" + Math.round(n.distance_m) + " m)", { permanent: true })
      .addTo(noteLayer);
  }
  if (body.no_route) drawNoRoute(body.no_route);
}
// Why no route exists: the way nearest to open (dashed), each blocked stretch (from its first
// to its last cell) and its deciding cell, with the cause and what opens it.
function drawNoRoute(why) {
  if (why.way.length > 1) {
    L.polyline(why.way.map((p) => [p.lat, p.lon]), { color: "#b35c00", weight: 3, dashArray: "6 6" }).addTo(noteLayer);
  }
  why.blocked.forEach((b) => {
    if (b.cells > 1) {
      L.polyline([[b.from.lat, b.from.lon], [b.to.lat, b.to.lon]], { color: "#d00", weight: 6, opacity: 0.7 }).addTo(noteLayer);
    }
    L.circleMarker([b.lat, b.lon], { radius: 8, color: "#d00", weight: 3, fillColor: "#fff", fillOpacity: 0.8 })
      .bindTooltip(b.cause + (b.opens ? " — opens with " + b.opens : ""), { permanent: true, className: "no-route" })
      .addTo(noteLayer);
  });
}
async function post(path, body) {
  const r = await fetch(path, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  if (!r.ok) {
    let e;
    try { e = await r.json(); } catch (x) { e = { error: r.status + " " + r.statusText }; }
    throw e;
  }
  return r;
}
async function watchBuild() {
  // While a request waits, say whether a grid is being built.
  while (state.pending > 0) {
    try {
      const s = await (await fetch("/api/status")).json();
      const building = s.grids.some((g) => g.state === "building");
      $("busy-text").textContent = building ? "building the grid for this vessel…" : "planning…";
    } catch (e) { /* the answer will say */ }
    await new Promise((r) => setTimeout(r, 400));
  }
}

function request() {
  const v = readForm();
  const body = { from: $("from").value.trim(), to: $("to").value.trim(), vessel: vessel(v), smooth: v.smooth };
  if (v.algorithm) body.algorithm = v.algorithm;
  if (v.weights) body.weights = v.weights === "on";
  return body;
}

async function plan() {
  const body = request();
  if (!body.from || !body.to) return;
  showError(null);
  state.status = "planning";
  document.body.dataset.status = "planning";
  busy(true, "planning…");
  watchBuild();
  try {
    const route = await (await post("/api/plan", body)).json();
    state.route = route;
    state.request = body;
    drawRoute(route);
    document.body.dataset.status = "route";
  } catch (e) {
    state.route = null;
    clearRoute();
    showError(e);
    document.body.dataset.status = "error";
  } finally {
    busy(false);
  }
}

// ---- the route ---------------------------------------------------------------------------
function clearRoute() {
  routeLayer.setLatLngs([]);
  waypointLayer.clearLayers();
  $("result").hidden = true;
  $("table1").hidden = true;
  $("compare").disabled = true;
}
function clearEnds() {
  for (const k of ["from", "to"]) {
    if (markers[k]) { map.removeLayer(markers[k]); markers[k] = null; }
    state[k] = null;
    $(k).value = "";
  }
  clearRoute();
  showError(null);
}
function row(cells, tag) {
  const tr = document.createElement("tr");
  for (const c of cells) { const td = document.createElement(tag || "td"); td.textContent = c; tr.appendChild(td); }
  return tr;
}
const METRICS = [
  ["distance_nm", "distance (NM)", 2], ["route_nodes", "waypoints", 0], ["turns", "turns", 0],
  ["total_turn_deg", "total turn (°)", 1], ["potential_hazards", "potential hazards", 0],
  ["min_clearance_m", "clearance (m)", 1], ["grid_clearance_m", "grid clearance (m)", 1],
  ["cost", "cost", 1], ["nodes_traversed", "cells traversed", 0], ["time_ms", "search (ms)", 1],
  ["algorithm", "algorithm"], ["weights", "weights"], ["smoothed", "smoothed"],
];
function fmt(v, digits) {
  if (v === null || v === undefined) return "–";
  if (typeof v === "number" && digits !== undefined) return v.toFixed(digits);
  return String(v);
}
function drawRoute(route) {
  const pts = route.waypoints.map((w) => [w.lat, w.lon]);
  routeLayer.setLatLngs(pts);
  waypointLayer.clearLayers();
  pts.slice(1, -1).forEach((p) => L.circleMarker(p, { radius: 4, color: "#d61828", weight: 2, fillColor: "#fff", fillOpacity: 1 }).addTo(waypointLayer));
  const metrics = $("metrics");
  metrics.replaceChildren(...METRICS.map(([k, label, d]) => row([label, fmt(route[k], d)])));
  const tbody = $("waypoints").querySelector("tbody");
  tbody.replaceChildren(...route.waypoints.map((w, i) => {
    const leg = i > 0 ? route.legs_table[i - 1] : null;
    return row([w.name, formatDM(w.lat, w.lon),
      leg ? leg.course_deg.toFixed(1).padStart(5, "0") + "°" : "", leg ? leg.distance_nm.toFixed(2) + " NM" : ""]);
  }));
  // The route report in plan route's words (the server's report_lines): the clearance, the
  // charts and zones of confidence, each area once with the legs it touches.
  const items = [];
  for (const s of route.snaps || []) items.push(s.which + " moved " + Math.round(s.distance_m) + " m to navigable water");
  for (const line of route.report_lines || []) items.push(line.trim());
  $("report").replaceChildren(...items.map((t) => { const li = document.createElement("li"); li.textContent = t; return li; }));
  $("result").hidden = false;
  $("compare").disabled = false;
}

async function compare() {
  if (!state.request) return;
  busy(true, "planning with every algorithm…");
  showError(null);
  try {
    const t = await (await post("/api/compare", state.request)).json();
    const head = row(["algorithm", "smoothed", "NM", "nodes", "turns", "hazards", "ms"], "th");
    const rows = t.rows.map((r) => row([r.algorithm, r.smoothed ? "yes" : "no", fmt(r.distance_nm, 2), fmt(r.route_nodes),
      fmt(r.turns), fmt(r.potential_hazards), fmt(r.time_ms, 1)]));
    $("table1-rows").replaceChildren(head, ...rows);
    $("table1").hidden = false;
    document.body.dataset.table1 = "shown";
  } catch (e) {
    showError(e);
  } finally {
    busy(false);
  }
}

async function download(format) {
  if (!state.request) return;
  busy(true, "writing " + format.toUpperCase() + "…");
  try {
    const r = await post("/api/export/" + format, state.request);
    const blob = await r.blob();
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = "route." + format;
    document.body.appendChild(a);
    a.click();
    setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
  } catch (e) {
    showError(e);
  } finally {
    busy(false);
  }
}

$("plan").addEventListener("click", () => {
  // Typed positions: plan, and put the markers where the server read them.
  plan().then(() => {
    if (state.route) {
      const w = state.route.waypoints;
      place("from", L.latLng(w[0].lat, w[0].lon));
      place("to", L.latLng(w[w.length - 1].lat, w[w.length - 1].lon));
    }
  });
});
$("compare").addEventListener("click", compare);
$("clear").addEventListener("click", clearEnds);
$("downloads").addEventListener("click", (e) => { const f = e.target.dataset.format; if (f) download(f); });

// ---- start -------------------------------------------------------------------------------
async function start() {
  const info = await (await fetch("/api/info")).json();
  state.info = info;
  const select = form.elements.algorithm;
  select.replaceChildren(...info.algorithms.map((a) => { const o = document.createElement("option"); o.value = a.name; o.textContent = a.name; return o; }));
  select.value = info.defaults.algorithm;
  loadForm();
  refreshLayers();
  if (info.bbox) {
    const [w, s, e, n] = info.bbox;
    map.fitBounds([[s, w], [n, e]]);
  } else {
    map.setView([0, 0], 2);
  }
  document.body.dataset.status = "ready";
}
window.encroute = { map, state, routeLayer, place, plan, formatDM };
start();
