// fusionnav episode viewer: plays the episode embedded in the page (#episode-data) with a time
// slider. Positions in the data are grid units (cells from the lower-left, y up). No network.
// Tolerant of what a frame lacks (no rollout, no critic scores, no sub-goal): it draws what exists.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("episode-data").textContent);
  const frames = data.frames;
  const recoveries = data.recoveries || [];
  const map = data.map;
  const COLORS = {
    free: "#ffffff", occupied: "#000000", unknown: "#96afdc", unknownObstacle: "#6e6e6e",
    path: "#dc1e1e", keyNode: "#f07800", subgoal: "#00b9cd", start: "#1e50dc", goal: "#14aa3c",
    moving: "#e6be00", robot: "#8c28b4", rollout: "#14aa3c", event: "#783c00", alert: "#c80000", recovery: "#0a64a0",
    slow: [30, 30, 120], medium: [0, 150, 150], fast: [150, 220, 0], costLow: [255, 228, 242], costHigh: [196, 48, 150],
  };
  const CRITIC_COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd"];

  // ---- the map canvas: view, scale, and the static background drawn once
  const canvas = document.getElementById("map");
  const ctx = canvas.getContext("2d");
  const [vx0, vy0, vx1, vy1] = map.view;
  const vw = vx1 - vx0, vh = vy1 - vy0;
  const scale = Math.max(0.5, Math.min(720 / vw, 560 / vh));
  canvas.width = Math.ceil(vw * scale);
  canvas.height = Math.ceil(vh * scale);
  const px = (p) => [(p[0] - vx0) * scale, (vy1 - p[1]) * scale];

  function mix(a, b, t) {
    t = Math.max(0, Math.min(1, t));
    return "rgb(" + a.map((v, i) => Math.round(v + (b[i] - v) * t)).join(",") + ")";
  }
  // Navy (stopped) through teal to lime (max_speed), as the figures' trajectory ramp.
  function speedColor(v) {
    const t = Math.min(1, Math.abs(v) / (data.robot.max_speed || 1));
    return t <= 0.5 ? mix(COLORS.slow, COLORS.medium, 2 * t) : mix(COLORS.medium, COLORS.fast, 2 * t - 1);
  }

  const background = document.createElement("canvas");
  background.width = vw;
  background.height = vh;
  (function drawBackground() {
    const b = background.getContext("2d");
    const img = b.createImageData(vw, vh);
    const rgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.substr(i, 2), 16));
    const free = rgb(COLORS.free), occ = rgb(COLORS.occupied), unk = rgb(COLORS.unknown);
    for (let y = vy0; y < vy1; y++) {
      for (let x = vx0; x < vx1; x++) {
        const i = y * map.width + x;
        const s = map.cells[i];
        let c = s === "#" ? occ : s === "?" ? unk : free;
        const k = map.cost.charCodeAt(i) - 48;
        if (s === "." && k > 0) {
          const t = k / 9;
          c = COLORS.costLow.map((v, j) => Math.round(v + (COLORS.costHigh[j] - v) * t));
        }
        const o = ((vy1 - 1 - y) * vw + (x - vx0)) * 4;
        img.data[o] = c[0]; img.data[o + 1] = c[1]; img.data[o + 2] = c[2]; img.data[o + 3] = 255;
      }
    }
    b.putImageData(img, 0, 0);
  })();

  function line(points, color, width, alpha) {
    if (!points || points.length < 2) return;
    ctx.save();
    ctx.globalAlpha = alpha === undefined ? 1 : alpha;
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.lineJoin = "round";
    ctx.lineCap = "round";
    ctx.beginPath();
    points.forEach((p, i) => { const q = px(p); if (i) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]); });
    ctx.stroke();
    ctx.restore();
  }
  function marker(p, shape, color, size) {
    const [x, y] = px(p);
    const r = size / 2;
    ctx.save();
    ctx.fillStyle = color;
    ctx.strokeStyle = shape === "square" ? color : "#ffffff";
    ctx.lineWidth = shape === "square" ? 2 : 1;
    ctx.beginPath();
    if (shape === "circle") ctx.arc(x, y, r, 0, 2 * Math.PI);
    else if (shape === "triangle") { ctx.moveTo(x, y - r); ctx.lineTo(x - r, y + r); ctx.lineTo(x + r, y + r); ctx.closePath(); }
    else if (shape === "diamond") { ctx.moveTo(x, y - r); ctx.lineTo(x + r, y); ctx.lineTo(x, y + r); ctx.lineTo(x - r, y); ctx.closePath(); }
    else if (shape === "square") { ctx.rect(x - r, y - r, size, size); }
    if (shape === "square") { ctx.stroke(); }
    else if (shape === "cross") { ctx.strokeStyle = color; ctx.lineWidth = 3; ctx.moveTo(x - r, y - r); ctx.lineTo(x + r, y + r); ctx.moveTo(x - r, y + r); ctx.lineTo(x + r, y - r); ctx.stroke(); }
    else { ctx.fill(); ctx.stroke(); }
    ctx.restore();
  }

  const lw = Math.max(1.5, Math.min(5, scale * 0.2));
  let current = 0;

  function drawMap(k) {
    const f = frames[k];
    const t = f.t;
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(background, 0, 0, canvas.width, canvas.height);
    // Unknown obstacles: grey until seen, then black.
    for (const u of data.unknown_obstacles) {
      const [x, y] = px([u.cell[0], u.cell[1] + 1]);
      ctx.fillStyle = u.seen !== null && u.seen <= t ? COLORS.occupied : COLORS.unknownObstacle;
      ctx.fillRect(x, y, scale, scale);
    }
    // Plans made so far: the one in force opaque, older ones fainter.
    const made = data.plans.filter((p) => p.time <= t + 1e-9);
    made.forEach((p, i) => {
      const age = made.length - 1 - i;
      line(p.waypoints, COLORS.path, lw, age === 0 ? 1 : Math.max(0.2, 0.6 - 0.1 * age));
    });
    if (made.length) for (const n of made[made.length - 1].key_nodes) marker(n, "square", COLORS.keyNode, Math.max(7, Math.min(12, scale * 0.6)));
    // Moving obstacles' paths, then the trajectory so far by speed.
    for (const m of data.movers) line(m.path, COLORS.moving, Math.max(1, lw * 0.6), 0.6);
    for (let i = 0; i < k; i++) line([[frames[i].x, frames[i].y], [frames[i + 1].x, frames[i + 1].y]], speedColor(frames[i].v), lw * 1.2);
    marker(data.start, "triangle", COLORS.start, 14);
    marker(data.goal, "circle", COLORS.goal, 14);
    // Events so far.
    for (const e of data.events) {
      if (e.time > t + 1e-9 || e.kind === "reached") continue;
      marker(e.at, e.kind === "replan" ? "diamond" : "cross", e.kind === "replan" ? COLORS.event : COLORS.alert, 11);
    }
    // Recoveries so far (episodes recorded before they were kept have none).
    for (const r of recoveries) if (r.time <= t + 1e-9) marker(r.at, "circle", COLORS.recovery, 9);
    // The chosen rollout and the sub-goal.
    line(f.rollout, COLORS.rollout, Math.max(1.5, lw * 0.8));
    if (f.sub) marker(f.sub, "diamond", COLORS.subgoal, 12);
    // Moving obstacles now.
    for (const m of data.movers) {
      if (!m.track || !m.track[k]) continue;
      const [x, y] = px(m.track[k]);
      ctx.beginPath();
      ctx.arc(x, y, Math.max(2, m.radius * scale), 0, 2 * Math.PI);
      ctx.fillStyle = COLORS.moving; ctx.globalAlpha = 0.85; ctx.fill(); ctx.globalAlpha = 1;
      ctx.strokeStyle = "#000"; ctx.lineWidth = 1; ctx.stroke();
    }
    // The robot: disc, collision circle, heading.
    const [rx, ry] = px([f.x, f.y]);
    const rr = Math.max(3, data.robot.radius * scale);
    ctx.beginPath(); ctx.arc(rx, ry, rr, 0, 2 * Math.PI); ctx.fillStyle = COLORS.robot; ctx.fill();
    ctx.beginPath(); ctx.setLineDash([3, 2]); ctx.arc(rx, ry, data.robot.collision_radius * scale, 0, 2 * Math.PI);
    ctx.strokeStyle = COLORS.robot; ctx.lineWidth = 1; ctx.stroke(); ctx.setLineDash([]);
    const hl = Math.max(scale, rr * 2);
    ctx.beginPath(); ctx.moveTo(rx, ry); ctx.lineTo(rx + hl * Math.cos(f.theta), ry - hl * Math.sin(f.theta));
    ctx.strokeStyle = COLORS.robot; ctx.lineWidth = 2; ctx.stroke();
    canvas.dataset.robotX = rx.toFixed(1);
    canvas.dataset.robotY = ry.toFixed(1);
    canvas.dataset.frame = String(k);
  }

  // ---- plots over time with a cursor at the current frame
  function plot(id, title, unit, series) {
    const c = document.getElementById(id);
    const g = c.getContext("2d");
    const W = c.width, H = c.height, L = 52, R = 10, T = 22, B = 26;
    const t0 = frames[0].t, t1 = Math.max(frames[frames.length - 1].t, t0 + 1e-9);
    let lo = Infinity, hi = -Infinity;
    for (const s of series) for (const v of s.values) if (v !== null && isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (!(lo <= hi)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) { hi = lo + 1; }
    lo = Math.min(lo, 0);
    const X = (t) => L + (t - t0) / (t1 - t0) * (W - L - R);
    const Y = (v) => T + (1 - (v - lo) / (hi - lo)) * (H - T - B);
    return function draw(k) {
      g.clearRect(0, 0, W, H);
      g.fillStyle = "#fff"; g.fillRect(0, 0, W, H);
      g.fillStyle = "#222"; g.font = "12px 'DejaVu Sans', sans-serif"; g.textAlign = "left";
      g.fillText(title + " / " + unit, 6, 14);
      g.strokeStyle = "#444"; g.lineWidth = 1;
      g.beginPath(); g.moveTo(L, T); g.lineTo(L, H - B); g.lineTo(W - R, H - B); g.stroke();
      g.font = "10px 'DejaVu Sans', sans-serif"; g.textAlign = "right";
      for (const v of [lo, (lo + hi) / 2, hi]) { g.fillText(v.toFixed(2), L - 4, Y(v) + 3); }
      [t0, (t0 + t1) / 2, t1].forEach((t, i) => {
        g.textAlign = ["left", "center", "right"][i];
        g.fillText(t.toFixed(1) + " s", X(t), H - 8);
      });
      let lx = L + 140;
      series.forEach((s) => {
        g.strokeStyle = s.color; g.lineWidth = 1.5; g.beginPath();
        let pen = false;
        s.values.forEach((v, i) => {
          if (v === null || !isFinite(v)) { pen = false; return; }
          if (pen) g.lineTo(X(frames[i].t), Y(v)); else { g.moveTo(X(frames[i].t), Y(v)); pen = true; }
        });
        g.stroke();
        if (series.length > 1) {
          g.fillStyle = s.color; g.fillRect(lx, 6, 10, 10);
          g.fillStyle = "#222"; g.textAlign = "left"; g.fillText(s.name, lx + 13, 15);
          lx += 20 + g.measureText(s.name).width;
        }
      });
      g.strokeStyle = "#c80000"; g.lineWidth = 1;
      g.beginPath(); g.moveTo(X(frames[k].t), T); g.lineTo(X(frames[k].t), H - B); g.stroke();
    };
  }
  const plots = [
    plot("plot-speed", "speed", "m/s", [{ name: "v", color: "#8c28b4", values: frames.map((f) => f.v) }]),
    plot("plot-clearance", "clearance to the true obstacles", "m", [{ name: "clearance", color: "#1e78e6", values: frames.map((f) => f.clearance) }]),
    plot("plot-critics", "critics' parts of the score G", "1", data.critic_names.map((n, j) => ({
      name: n, color: CRITIC_COLORS[j % CRITIC_COLORS.length], values: frames.map((f) => (f.critics ? f.critics[j] : null)),
    }))),
  ];

  // ---- legend of what the map can show
  const legend = document.getElementById("legend");
  const entries = [["free", COLORS.free], ["occupied", COLORS.occupied], ["inflation", mix(COLORS.costLow, COLORS.costHigh, 0.7)]];
  if (map.cells.indexOf("?") >= 0) entries.push(["unknown", COLORS.unknown]);
  if (data.unknown_obstacles.length) entries.push(["obstacle unknown to the robot (black once seen)", COLORS.unknownObstacle]);
  entries.push(["global path (older fainter)", COLORS.path], ["key node", COLORS.keyNode], ["sub-goal", COLORS.subgoal],
    ["chosen rollout", COLORS.rollout], ["robot", COLORS.robot], ["trajectory: stopped", speedColor(0)],
    ["max speed", speedColor(data.robot.max_speed)], ["start", COLORS.start], ["goal", COLORS.goal]);
  if (data.movers.length) entries.push(["moving obstacle", COLORS.moving]);
  if (data.events.some((e) => e.kind === "replan")) entries.push(["replan", COLORS.event]);
  if (recoveries.length) entries.push(["recovery", COLORS.recovery]);
  if (data.events.some((e) => e.kind !== "replan" && e.kind !== "reached")) entries.push([data.outcome, COLORS.alert]);
  for (const [name, color] of entries) {
    const s = document.createElement("span");
    const sw = document.createElement("span");
    sw.className = "sw"; sw.style.background = color;
    s.appendChild(sw); s.appendChild(document.createTextNode(name));
    legend.appendChild(s);
  }

  // ---- controls
  const slider = document.getElementById("slider");
  const clock = document.getElementById("clock");
  const status = document.getElementById("status");
  const play = document.getElementById("play");
  slider.max = String(frames.length - 1);
  function show(k) {
    current = Math.max(0, Math.min(frames.length - 1, k | 0));
    slider.value = String(current);
    const f = frames[current];
    clock.textContent = "t = " + f.t.toFixed(1) + " s";
    drawMap(current);
    for (const p of plots) p(current);
    const crit = f.critics ? data.critic_names.map((n, j) => n + " " + f.critics[j].toFixed(3)).join(", ") : "";
    const done = recoveries.filter((r) => r.time <= f.t + 1e-9);
    const last = done.length ? done[done.length - 1] : null;
    status.textContent = "frame " + current + " of " + (frames.length - 1) + "; v " + f.v.toFixed(2) + " m/s, omega " +
      f.w.toFixed(2) + " rad/s" + (f.clearance !== null ? ", clearance " + f.clearance.toFixed(2) + " m" : "") +
      (f.braking ? ", braking" : "") + (crit ? "; " + crit : "") +
      (last ? "; last recovery: " + last.kind + " at " + last.time.toFixed(1) + " s (" + last.reason + ")" : "") +
      "; episode: " + data.outcome + " at " + data.nav_time_s.toFixed(1) + " s";
  }
  slider.addEventListener("input", () => show(Number(slider.value)));
  let timer = null;
  play.addEventListener("click", () => {
    if (timer) { clearInterval(timer); timer = null; play.textContent = "Play"; return; }
    if (current >= frames.length - 1) show(0);
    play.textContent = "Pause";
    timer = setInterval(() => {
      if (current >= frames.length - 1) { clearInterval(timer); timer = null; play.textContent = "Play"; return; }
      show(current + 1);
    }, 50);
  });
  window.fusionnavViewer = { show: show, frames: frames.length };
  show(0);
})();
