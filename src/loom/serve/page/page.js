// The page of `loom serve` (docs/serve.md): its controls post settings, a long poll of
// /status brings each new image. Each tab is its own session; ?session=ID names one, and
// ?pattern=..., ?view=..., ?density=... choose settings as the controls would.
"use strict";

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);

function randomId() {
  const bytes = crypto.getRandomValues(new Uint8Array(8));
  return Array.from(bytes, (b) => b.toString(16).padStart(2, "0")).join("");
}
const session = params.get("session") || sessionStorage.getItem("loom-session") || randomId();
sessionStorage.setItem("loom-session", session);
const tag = "session=" + encodeURIComponent(session);

let shown = 0;  // samples per pixel of the image on the page

function tint(hex) {  // "#rrggbb" -> [r, g, b] in (0, 1]
  return [1, 3, 5].map((i) => Math.max(parseInt(hex.substr(i, 2), 16), 1) / 255);
}
function hex(t) {
  return "#" + t.map((v) => Math.round(v * 255).toString(16).padStart(2, "0")).join("");
}

function fill(select, items) {
  const value = select.value;
  const ids = items.map((i) => i.id).join("|");
  if (select.dataset.ids === ids) return;
  select.dataset.ids = ids;
  select.replaceChildren(...items.map((i) => new Option(i.name, i.id)));
  if (value) select.value = value;
}

function drawDraft(d) {
  const canvas = $("draft"), g = canvas.getContext("2d");
  const cell = Math.max(1, Math.floor(Math.min(canvas.width / d.ends, canvas.height / d.picks)));
  g.fillStyle = "#fff";
  g.fillRect(0, 0, canvas.width, canvas.height);
  for (let p = 0; p < d.picks; p++)
    for (let e = 0; e < d.ends; e++) {
      // Black where the warp end lies over the pick; the first pick at the bottom.
      g.fillStyle = d.warp_over[p * d.ends + e] === "1" ? "#000" : "#fff";
      g.fillRect(e * cell, (d.picks - 1 - p) * cell, cell, cell);
    }
  g.strokeStyle = "#999";
  for (let e = 0; e <= d.ends; e++) g.strokeRect(e * cell, 0, 0, d.picks * cell);
  for (let p = 0; p <= d.picks; p++) g.strokeRect(0, p * cell, d.ends * cell, 0);
}

function show(status) {
  const s = status.settings;
  fill($("pattern"), status.patterns.map((p) => ({ id: p, name: p })).concat(status.drafts));
  fill($("warp"), status.threads);
  fill($("weft"), status.threads);
  const set = (id, value) => { if (document.activeElement !== $(id)) $(id).value = value; };
  set("pattern", s.pattern);
  set("warp", s.warp);
  set("weft", s.weft);
  set("warp_tint", hex(s.warp_tint));
  set("weft_tint", hex(s.weft_tint));
  set("density", s.density[0]);
  set("thickness", s.thickness);
  set("view", s.view);
  set("light_turn", s.light_turn);
  set("res", String(s.res));
  drawDraft(status.draft);
  document.body.dataset.pattern = s.pattern;
  $("status").textContent = status.error ? "failed" :
    `${status.stage}: ${status.samples} samples per pixel, ${status.seconds.toFixed(1)} s`;
  if (status.error) $("error").textContent = status.error;
}

async function request(path, options) {
  const reply = await fetch(path + (path.includes("?") ? "&" : "?") + tag, options);
  const body = await reply.json();
  if (!reply.ok) throw new Error(body.error || reply.statusText);
  return body;
}

async function send(settings) {
  try {
    show(await request("/settings", { method: "POST", body: JSON.stringify(settings),
                                      headers: { "Content-Type": "application/json" } }));
    $("error").textContent = "";
    shown = 0;
    document.body.dataset.samples = 0;
  } catch (e) {
    $("error").textContent = e.message;
  }
}

async function upload(kind, file) {
  const name = encodeURIComponent(file.name);
  return request(`/upload?kind=${kind}&name=${name}`, { method: "POST", body: file });
}

const changes = {
  pattern: (v) => ({ pattern: v }),
  warp: (v) => ({ warp: v }),
  weft: (v) => ({ weft: v }),
  warp_tint: (v) => ({ warp_tint: tint(v) }),
  weft_tint: (v) => ({ weft_tint: tint(v) }),
  density: (v) => ({ density: Number(v) }),
  thickness: (v) => ({ thickness: Number(v) }),
  view: (v) => ({ view: v }),
  light_turn: (v) => ({ light_turn: Number(v) }),
  res: (v) => ({ res: Number(v) }),
};
for (const [id, make] of Object.entries(changes))
  $(id).addEventListener("change", () => send(make($(id).value)));

$("wif").addEventListener("change", async () => {
  try {
    const u = await upload("wif", $("wif").files[0]);
    await send({ pattern: u.id });
  } catch (e) { $("error").textContent = e.message; }
});
$("thread").addEventListener("change", async () => {
  try {
    const u = await upload("thread", $("thread").files[0]);
    await send({ warp: u.id, weft: u.id });
  } catch (e) { $("error").textContent = e.message; }
});

$("png").href = "/preview.png?" + tag;
$("exr").href = "/preview.exr?" + tag;
$("patch").href = "/patch.png?" + tag;

function loadImage(samples) {
  return new Promise((resolve) => {
    const img = new Image();
    img.onload = () => {
      $("preview").src = img.src;
      shown = samples;
      document.body.dataset.samples = samples;  // for scripts and tests
      resolve();
    };
    img.onerror = () => resolve();
    img.src = `/preview.png?${tag}&n=${samples}`;
  });
}

const pause = (ms) => new Promise((r) => setTimeout(r, ms));

async function poll() {
  for (;;) {
    try {
      // The server answers when the image has more samples than shown (or in 2 s).
      const status = await request(`/status?after=${shown}`);
      show(status);
      if (status.samples > shown) await loadImage(status.samples);
      await pause(status.stage === "rendering" ? 500 : 250);  // about twice a second
    } catch (e) {
      $("status").textContent = "the server does not answer: " + e.message;
      await pause(1000);
    }
  }
}

async function start() {
  // The session, with the settings the address names, then the controls as they are.
  await send({});
  for (const id of Object.keys(changes)) {
    if (!params.has(id)) continue;
    const control = $(id);
    if (control.tagName === "SELECT" && ![...control.options].some((o) => o.value === params.get(id)))
      control.append(new Option(params.get(id), params.get(id)));
    control.value = params.get(id);
    control.dispatchEvent(new Event("change"));
  }
  poll();
}
start();
