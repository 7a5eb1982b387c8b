// The report page: a 3D view of the map (three.js), the altitude plots, the
// floors' top views with the routes, the itineraries' timelines and the
// evaluation tables, all from the JSON that `munes report` embedded.
(function () {
  'use strict';
  const scriptStartMs = performance.now();  // after the page and three.js were parsed
  const errors = [];
  window.addEventListener('error', (e) => errors.push(String(e.message)));
  const consoleError = console.error;
  console.error = function (...args) {
    errors.push(args.map(String).join(' '));
    consoleError.apply(console, args);
  };

  const data = JSON.parse(document.getElementById('munes-data').textContent);
  const map = data.map;
  const floors = map.floors;
  const FLOOR_COLOURS = ['#4e79a7', '#f28e2b', '#59a14f', '#e15759', '#76b7b2',
    '#edc948', '#b07aa1', '#ff9da7', '#9c755f', '#bab0ac'];
  const MODE_COLOURS = { walk: '#59a14f', stairs: '#4e79a7', wait: '#bab0ac',
    door: '#edc948', elevator: '#f28e2b' };
  const CEILING_M = 2.0;  // points this high above their floor are its ceiling
  const ROUTE_COLOURS = ['#ff2d55', '#00c7be', '#ffcc00', '#af52de', '#34c759'];
  const floorIndex = (label) => floors.findIndex((f) => f.index === label);
  const floorColour = (label) => {
    const i = floorIndex(label);
    return i < 0 ? '#888888' : FLOOR_COLOURS[i % FLOOR_COLOURS.length];
  };
  const fmt = (v, digits) => (v === null || v === undefined || !isFinite(v) ? '-' : Number(v).toFixed(digits));
  const el = (tag, attrs, text) => {
    const e = document.createElement(tag);
    Object.entries(attrs || {}).forEach(([k, v]) => e.setAttribute(k, v));
    if (text !== undefined) e.textContent = text;
    return e;
  };

  // ------------------------------------------------------------ the cloud
  function decode(b64) {
    const s = atob(b64 || '');
    const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; ++i) out[i] = s.charCodeAt(i);
    return out;
  }
  const cloud = (() => {
    const c = data.cloud;
    const n = c.count || 0;
    const q = new Uint16Array(decode(c.xyz).buffer);
    const xyz = new Float32Array(3 * n);
    for (let i = 0; i < 3 * n; ++i) xyz[i] = c.origin[i % 3] + q[i] * c.step_m;
    return { n, xyz, floor: decode(c.floor), intensity: decode(c.intensity) };
  })();
  const bounds = (() => {
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    const add = (x, y, z) => {
      [x, y, z].forEach((v, a) => { lo[a] = Math.min(lo[a], v); hi[a] = Math.max(hi[a], v); });
    };
    for (let i = 0; i < cloud.n; ++i) add(cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]);
    map.trajectory.forEach((p) => add(p[1], p[2], p[3]));
    if (!isFinite(lo[0])) { add(0, 0, 0); add(1, 1, 1); }
    return { lo, hi };
  })();

  // Every route's polylines with the floors they belong to.
  function routeSegments(plan) {
    const out = [];
    plan.legs.forEach((leg) => leg.segments.forEach((s) => out.push(s)));
    return out;
  }

  // ------------------------------------------------------------ 3D view
  const view = { ok: false };
  function hexColour(hex) { return new THREE.Color(hex); }

  function cloudColours(mode, indices) {
    const colours = new Float32Array(3 * indices.length);
    const zlo = bounds.lo[2], zspan = Math.max(0.1, bounds.hi[2] - bounds.lo[2]);
    const c = new THREE.Color();
    indices.forEach((i, k) => {
      if (mode === 'height') c.setHSL(0.7 * (1 - (cloud.xyz[3 * i + 2] - zlo) / zspan), 0.8, 0.5);
      else if (mode === 'intensity') { const v = 0.15 + 0.85 * cloud.intensity[i] / 255; c.setRGB(v, v, v); }
      else {
        const f = cloud.floor[i];
        c.set(f === 255 ? '#888888' : FLOOR_COLOURS[f % FLOOR_COLOURS.length]);
      }
      colours[3 * k] = c.r; colours[3 * k + 1] = c.g; colours[3 * k + 2] = c.b;
    });
    return colours;
  }

  function lineObject(points, colour) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(points.flat()), 3));
    return new THREE.Line(g, new THREE.LineBasicMaterial({ color: hexColour(colour) }));
  }

  function boxObject(cx, cy, cz, sx, sy, sz, yawDeg, colour) {
    const g = new THREE.BoxGeometry(Math.max(sx, 0.05), Math.max(sy, 0.05), Math.max(sz, 0.05));
    const mesh = new THREE.Mesh(g, new THREE.MeshBasicMaterial({
      color: hexColour(colour), transparent: true, opacity: 0.35, depthWrite: false }));
    const edges = new THREE.LineSegments(new THREE.EdgesGeometry(g),
      new THREE.LineBasicMaterial({ color: hexColour(colour) }));
    const group = new THREE.Group();
    group.add(mesh); group.add(edges);
    group.position.set(cx, cy, cz);
    group.rotation.z = yawDeg * Math.PI / 180;
    return group;
  }

  function groundZ(label) {
    const f = floors.find((x) => x.index === label);
    return f ? f.ground_z_m : 0;
  }

  function buildView() {
    const host = document.getElementById('view3d');
    let renderer;
    try {
      renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    } catch (e) {
      host.textContent = 'This browser cannot draw WebGL: the 3D view is off (' + e.message + ').';
      return;
    }
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(host.clientWidth, host.clientHeight);
    host.appendChild(renderer.domElement);
    renderer.domElement.id = 'view3d-canvas';
    const scene = new THREE.Scene();
    scene.background = new THREE.Color('#111111');
    const centre = new THREE.Vector3((bounds.lo[0] + bounds.hi[0]) / 2,
      (bounds.lo[1] + bounds.hi[1]) / 2, (bounds.lo[2] + bounds.hi[2]) / 2);
    const size = Math.max(bounds.hi[0] - bounds.lo[0], bounds.hi[1] - bounds.lo[1], bounds.hi[2] - bounds.lo[2], 1);
    const camera = new THREE.PerspectiveCamera(50, host.clientWidth / host.clientHeight, size / 1000, size * 20);
    camera.up.set(0, 0, 1);
    camera.position.set(centre.x - 0.35 * size, centre.y - 0.6 * size, centre.z + 0.5 * size);
    const controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(centre);
    controls.update();

    // One cloud per floor label, so each floor can be hidden, and the points
    // above head height apart (ceilings hide the floors from above).
    const byFloor = new Map();
    for (let i = 0; i < cloud.n; ++i) {
      const f = cloud.floor[i];
      const ceiling = f !== 255 && cloud.xyz[3 * i + 2] - floors[f].ground_z_m > CEILING_M;
      const key = f * 2 + (ceiling ? 1 : 0);
      if (!byFloor.has(key)) byFloor.set(key, []);
      byFloor.get(key).push(i);
    }
    const clouds = [];
    const vertexColors = THREE.VertexColors !== undefined ? THREE.VertexColors : true;
    byFloor.forEach((indices, key) => {
      const f = key >> 1, ceiling = (key & 1) === 1;
      const g = new THREE.BufferGeometry();
      const pos = new Float32Array(3 * indices.length);
      indices.forEach((i, k) => { pos.set(cloud.xyz.subarray(3 * i, 3 * i + 3), 3 * k); });
      g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
      g.setAttribute('color', new THREE.BufferAttribute(cloudColours('floor', indices), 3));
      const points = new THREE.Points(g, new THREE.PointsMaterial({ size: 2, sizeAttenuation: false, vertexColors }));
      points.visible = !ceiling;
      scene.add(points);
      clouds.push({ f, ceiling, indices, points });
    });

    const trajectory = lineObject(map.trajectory.map((p) => [p[1], p[2], p[3]]), '#ffffff');
    scene.add(trajectory);
    const routes = new THREE.Group();
    data.plans.forEach((plan, k) => {
      routeSegments(plan).forEach((s) => {
        if (s.points.length > 1)
          routes.add(lineObject(s.points.map((p) => [p[0], p[1], p[2] + 0.3]), ROUTE_COLOURS[k % ROUTE_COLOURS.length]));
      });
    });
    scene.add(routes);
    const objects = new THREE.Group();
    map.elevators.forEach((e) => {
      const top = e.z_max_m + 2.4;
      objects.add(boxObject(e.x_m, e.y_m, (e.z_min_m + top) / 2, e.width_m || 1.5, e.depth_m || 1.5,
        top - e.z_min_m, e.yaw_deg, '#ff7f0e'));
    });
    map.stairs.forEach((s) => {
      const z0 = groundZ(s.from_floor), z1 = groundZ(s.to_floor);
      objects.add(boxObject((s.x_min_m + s.x_max_m) / 2, (s.y_min_m + s.y_max_m) / 2, (z0 + z1) / 2,
        s.x_max_m - s.x_min_m, s.y_max_m - s.y_min_m, Math.abs(z1 - z0), 0, '#1f9bff'));
    });
    scene.add(objects);

    const render = () => renderer.render(scene, camera);
    controls.addEventListener('change', render);
    window.addEventListener('resize', () => {
      camera.aspect = host.clientWidth / host.clientHeight;
      camera.updateProjectionMatrix();
      renderer.setSize(host.clientWidth, host.clientHeight);
      render();
    });
    const toggles = document.getElementById('floor-toggles');
    // A floor shows when its box is ticked; its ceiling also needs the ceilings box.
    const shown = new Map();
    let ceilings = false;
    const update = () => {
      clouds.forEach((c) => { c.points.visible = shown.get(c.f) !== false && (!c.ceiling || ceilings); });
      render();
    };
    const toggle = (label, checked, onChange) => {
      const box = el('input', { type: 'checkbox' });
      box.checked = checked;
      box.addEventListener('change', () => { onChange(box.checked); update(); });
      const l = el('label');
      l.appendChild(box);
      l.appendChild(document.createTextNode(' ' + label));
      toggles.appendChild(l);
    };
    [...new Set(clouds.map((c) => c.f))].sort((a, b) => a - b).forEach((f) => {
      toggle(f === 255 ? 'no floor' : 'floor ' + floors[f].index, true, (on) => shown.set(f, on));
    });
    toggle('ceilings', false, (on) => { ceilings = on; });
    const bind = (id, object) => document.getElementById(id).addEventListener('change', (e) => {
      object.visible = e.target.checked; render();
    });
    bind('show-trajectory', trajectory);
    bind('show-routes', routes);
    bind('show-objects', objects);
    document.getElementById('colour-by').addEventListener('change', (e) => {
      clouds.forEach((c) => {
        c.points.geometry.setAttribute('color', new THREE.BufferAttribute(cloudColours(e.target.value, c.indices), 3));
      });
      render();
    });
    document.getElementById('view3d-caption').textContent =
      cloud.n.toLocaleString() + ' of ' + (data.cloud.map_points || 0).toLocaleString() +
      ' map points shown; white: the optimised trajectory; orange: elevator shafts; blue: stairs; ' +
      'coloured lines: the planned routes.';
    render();
    view.ok = true;
    view.renderer = renderer;
  }

  // ------------------------------------------------------------ 2D plots
  function niceStep(span, count) {
    const raw = span / Math.max(1, count);
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
    return 10 * p;
  }

  // Axes in box {x, y, w, h} for ranges xr, yr; returns the data-to-pixel map.
  function axes(ctx, box, xr, yr, xlabel, ylabel, noYTicks) {
    const sx = (x) => box.x + (x - xr[0]) / (xr[1] - xr[0]) * box.w;
    const sy = (y) => box.y + box.h - (y - yr[0]) / (yr[1] - yr[0]) * box.h;
    ctx.strokeStyle = '#999'; ctx.fillStyle = '#444'; ctx.lineWidth = 1;
    ctx.font = '11px sans-serif';
    ctx.strokeRect(box.x, box.y, box.w, box.h);
    const xs = niceStep(xr[1] - xr[0], 10), ys = niceStep(yr[1] - yr[0], 5);
    ctx.textAlign = 'center';
    for (let x = Math.ceil(xr[0] / xs) * xs; x <= xr[1]; x += xs) {
      ctx.beginPath(); ctx.moveTo(sx(x), box.y + box.h); ctx.lineTo(sx(x), box.y + box.h + 4); ctx.stroke();
      ctx.fillText(String(+x.toFixed(6)), sx(x), box.y + box.h + 15);
    }
    ctx.textAlign = 'right';
    for (let y = Math.ceil(yr[0] / ys) * ys; !noYTicks && y <= yr[1]; y += ys) {
      ctx.strokeStyle = '#eee';
      ctx.beginPath(); ctx.moveTo(box.x, sy(y)); ctx.lineTo(box.x + box.w, sy(y)); ctx.stroke();
      ctx.fillText(String(+y.toFixed(6)), box.x - 5, sy(y) + 4);
    }
    ctx.strokeStyle = '#999';
    ctx.textAlign = 'center';
    ctx.fillText(xlabel, box.x + box.w / 2, box.y + box.h + 30);
    ctx.save(); ctx.translate(14, box.y + box.h / 2); ctx.rotate(-Math.PI / 2);
    ctx.fillText(ylabel, 0, 0); ctx.restore();
    return { sx, sy };
  }

  function range(values, pad) {
    let lo = Infinity, hi = -Infinity;
    values.forEach((v) => { if (v !== null && isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } });
    if (!isFinite(lo)) return [0, 1];
    const p = Math.max((hi - lo) * pad, 1e-3);
    return [lo - p, hi + p];
  }

  function shadeTransitions(ctx, box, m, t0) {
    map.transitions.forEach((t) => {
      ctx.fillStyle = t.kind === 'elevator' ? 'rgba(255,127,14,0.18)' : 'rgba(31,155,255,0.18)';
      const x0 = m.sx(t.t_start_s - t0), x1 = m.sx(t.t_end_s - t0);
      ctx.fillRect(x0, box.y, Math.max(1, x1 - x0), box.h);
      ctx.fillStyle = '#333';
      ctx.fillText(t.kind + ' ' + t.from_floor + '\u2192' + t.to_floor, (x0 + x1) / 2, box.y + 12);
    });
  }

  function drawAltitudePlots() {
    const series = map.altitude;
    const t0 = series.length ? series[0][0] : 0;
    const xr = range(series.map((s) => s[0] - t0), 0);
    const pressure = document.getElementById('plot-pressure').getContext('2d');
    const box = { x: 70, y: 10, w: 1010, h: 170 };
    const havePressure = series.some((s) => s[1] !== null);
    if (!havePressure) {
      pressure.fillStyle = '#666'; pressure.font = '14px sans-serif';
      pressure.fillText('No barometer in this map: floors came from the LiDAR\'s z.', 80, 100);
    } else {
      const m = axes(pressure, box, xr, range(series.map((s) => s[1] === null ? null : s[1] / 100), 0.05), 'time [s]', 'pressure [hPa]');
      shadeTransitions(pressure, box, m, t0);
      pressure.strokeStyle = '#333'; pressure.beginPath();
      series.forEach((s, i) => { if (s[1] !== null) pressure[i ? 'lineTo' : 'moveTo'](m.sx(s[0] - t0), m.sy(s[1] / 100)); });
      pressure.stroke();
    }
    const altitude = document.getElementById('plot-altitude').getContext('2d');
    const abox = { x: 70, y: 10, w: 1010, h: 210 };
    const yr = range(series.map((s) => s[2]).concat(floors.map((f) => f.altitude_m)), 0.08);
    const m = axes(altitude, abox, xr, yr, 'time [s]', 'altitude [m]');
    shadeTransitions(altitude, abox, m, t0);
    floors.forEach((f) => {
      altitude.strokeStyle = floorColour(f.index); altitude.setLineDash([6, 4]);
      altitude.beginPath(); altitude.moveTo(abox.x, m.sy(f.altitude_m)); altitude.lineTo(abox.x + abox.w, m.sy(f.altitude_m)); altitude.stroke();
      altitude.setLineDash([]);
      altitude.fillStyle = floorColour(f.index); altitude.textAlign = 'left';
      altitude.fillText('floor ' + f.index + ' (' + fmt(f.altitude_m, 2) + ' m)', abox.x + 4, m.sy(f.altitude_m) - 4);
    });
    series.forEach((s) => {
      altitude.fillStyle = floorColour(s[3]);
      altitude.fillRect(m.sx(s[0] - t0) - 1, m.sy(s[2]) - 1, 2, 2);
    });
  }

  function drawTopViews() {
    const host = document.getElementById('topviews');
    const w = bounds.hi[0] - bounds.lo[0], h = bounds.hi[1] - bounds.lo[1];
    const scale = Math.min(540 / Math.max(w, 1), 400 / Math.max(h, 1));
    const cw = Math.ceil(w * scale) + 20, ch = Math.ceil(h * scale) + 20;
    const px = (x) => 10 + (x - bounds.lo[0]) * scale, py = (y) => ch - 10 - (y - bounds.lo[1]) * scale;
    floors.forEach((f, fi) => {
      const fig = el('figure');
      const canvas = el('canvas', { width: cw, height: ch, id: 'topview-' + f.index });
      fig.appendChild(canvas);
      fig.appendChild(el('figcaption', { class: 'caption' }, 'floor ' + f.index + ': points above the floor dark, ' +
        'the trajectory grey, stairs blue, elevators orange, routes in their colours'));
      host.appendChild(fig);
      const ctx = canvas.getContext('2d');
      ctx.fillStyle = '#ffffff'; ctx.fillRect(0, 0, cw, ch);
      for (let i = 0; i < cloud.n; ++i) {
        if (cloud.floor[i] !== fi) continue;
        const above = cloud.xyz[3 * i + 2] - f.ground_z_m;
        if (above > CEILING_M) continue;  // ceilings would hide the plan
        ctx.fillStyle = above > 0.3 ? 'rgba(40,40,40,0.5)' : 'rgba(170,170,170,0.25)';
        ctx.fillRect(px(cloud.xyz[3 * i]), py(cloud.xyz[3 * i + 1]), 1, 1);
      }
      ctx.strokeStyle = 'rgba(120,120,120,0.8)'; ctx.lineWidth = 1; ctx.beginPath();
      let drawing = false;
      map.trajectory.forEach((p) => {
        const on = Math.abs(p[3] - f.ground_z_m) < 1.8;
        if (on) ctx[drawing ? 'lineTo' : 'moveTo'](px(p[1]), py(p[2]));
        drawing = on;
      });
      ctx.stroke();
      map.stairs.filter((s) => s.from_floor === f.index || s.to_floor === f.index).forEach((s) => {
        ctx.fillStyle = 'rgba(31,155,255,0.3)'; ctx.strokeStyle = '#1f9bff';
        ctx.fillRect(px(s.x_min_m), py(s.y_max_m), (s.x_max_m - s.x_min_m) * scale, (s.y_max_m - s.y_min_m) * scale);
        ctx.strokeRect(px(s.x_min_m), py(s.y_max_m), (s.x_max_m - s.x_min_m) * scale, (s.y_max_m - s.y_min_m) * scale);
      });
      map.elevators.filter((e) => e.floors_served.includes(f.index)).forEach((e) => {
        const hw = (e.width_m || 1.5) / 2 * scale, hd = (e.depth_m || 1.5) / 2 * scale;
        ctx.save(); ctx.translate(px(e.x_m), py(e.y_m)); ctx.rotate(-e.yaw_deg * Math.PI / 180);
        ctx.fillStyle = 'rgba(255,127,14,0.35)'; ctx.strokeStyle = '#ff7f0e';
        ctx.fillRect(-hw, -hd, 2 * hw, 2 * hd); ctx.strokeRect(-hw, -hd, 2 * hw, 2 * hd);
        ctx.restore();
        ctx.fillStyle = '#a04a00'; ctx.fillText(e.id, px(e.x_m) + hw + 2, py(e.y_m));
      });
      data.plans.forEach((plan, k) => {
        ctx.strokeStyle = ROUTE_COLOURS[k % ROUTE_COLOURS.length]; ctx.lineWidth = 2.5;
        routeSegments(plan).filter((s) => s.floor_start === f.index || s.floor_end === f.index).forEach((s) => {
          if (s.mode === 'elevator') return;
          ctx.beginPath();
          s.points.forEach((p, i) => ctx[i ? 'lineTo' : 'moveTo'](px(p[0]), py(p[1])));
          ctx.stroke();
        });
      });
      ctx.lineWidth = 1;
    });
  }

  function drawTimelines() {
    const host = document.getElementById('timelines');
    if (!data.plans.length) { host.appendChild(el('p', {}, 'No plans were given (munes report --plan FILE).')); return; }
    const legend = el('p', { class: 'legend' });
    Object.entries(MODE_COLOURS).forEach(([mode, colour]) => {
      const s = el('span'); const i = el('i'); i.style.background = colour;
      s.appendChild(i); s.appendChild(document.createTextNode(mode === 'elevator' ? 'ride' : mode));
      legend.appendChild(s);
    });
    host.appendChild(legend);
    const longest = Math.max(...data.plans.map((p) => p.total_time_s), 1);
    data.plans.forEach((plan, k) => {
      const title = el('p', {}, '');
      const swatch = el('i'); swatch.style.cssText = 'display:inline-block;width:18px;height:4px;vertical-align:middle;margin-right:6px;background:' + ROUTE_COLOURS[k % ROUTE_COLOURS.length];
      title.appendChild(swatch);
      title.appendChild(document.createTextNode(plan.name + ': ' + fmt(plan.total_time_s, 1) + ' s, stops ' +
        plan.legs.map((l) => l.from).concat(plan.legs.length ? [plan.legs[plan.legs.length - 1].to] : []).join(' \u2192 ')));
      host.appendChild(title);
      const canvas = el('canvas', { class: 'plot', width: 1100, height: 90, id: 'timeline-' + k });
      host.appendChild(canvas);
      const ctx = canvas.getContext('2d');
      const box = { x: 70, y: 8, w: 1010, h: 34 };
      const m = axes(ctx, box, [0, longest], [0, 1], 'time [s]', '', true);
      const bar = (t0, t1, colour, label) => {
        ctx.fillStyle = colour;
        ctx.fillRect(m.sx(t0), box.y + 2, Math.max(1, m.sx(t1) - m.sx(t0)), box.h - 4);
        if (m.sx(t1) - m.sx(t0) > 40) {
          ctx.fillStyle = '#111'; ctx.textAlign = 'center';
          ctx.fillText(label, (m.sx(t0) + m.sx(t1)) / 2, box.y + box.h / 2 + 4);
        }
      };
      routeSegments(plan).forEach((s) => {
        if (s.mode !== 'elevator') { bar(s.t_start_s, s.t_end_s, MODE_COLOURS[s.mode] || '#999', s.mode + ' ' + fmt(s.t_end_s - s.t_start_s, 1) + ' s'); return; }
        let t = s.t_start_s;
        bar(t, t + s.wait_s, MODE_COLOURS.wait, 'wait ' + fmt(s.wait_s, 1) + ' s'); t += s.wait_s;
        bar(t, t + s.door_s, MODE_COLOURS.door, 'doors'); t += s.door_s;
        bar(t, s.t_end_s, MODE_COLOURS.elevator, 'ride ' + s.board_floor + '\u2192' + s.exit_floor);
      });
    });
  }

  // ------------------------------------------------------------ tables
  function table(host, headers, rows) {
    const t = el('table');
    const head = el('tr');
    headers.forEach((h, i) => head.appendChild(el('th', i ? {} : { class: 'text' }, h)));
    t.appendChild(head);
    rows.forEach((r) => {
      const tr = el('tr');
      r.forEach((cell, i) => {
        const td = el('td', i ? {} : { class: 'text' }, typeof cell === 'object' && cell ? cell.text : String(cell));
        if (cell && cell.bad) td.classList.add('bad');
        tr.appendChild(td);
      });
      t.appendChild(tr);
    });
    host.appendChild(t);
  }

  function drawSummary() {
    const host = document.getElementById('summary');
    const s = map.summary || {};
    const loops = s.loops || {};
    table(host, ['what', 'value'], [
      ['scans', s.scans ?? '-'], ['keyframes', s.keyframes ?? '-'], ['map points', s.map_points ?? '-'],
      ['floors', floors.map((f) => f.index + ' (' + fmt(f.altitude_m, 2) + ' m)').join(', ')],
      ['transitions', map.transitions.map((t) => t.kind + ' ' + t.from_floor + '\u2192' + t.to_floor).join(', ') || 'none'],
      ['elevators', map.elevators.map((e) => e.id + ' at (' + fmt(e.x_m, 2) + ', ' + fmt(e.y_m, 2) + ')').join(', ') || 'none'],
      ['stairs', String(map.stairs.length)],
      ['loops accepted', loops.accepted ?? '-'],
      ['mapping speed', s.real_time_factor ? fmt(s.real_time_factor, 1) + 'x real time' : '-'],
    ]);
    document.getElementById('subtitle').textContent = data.map_dir + ': ' + floors.length + ' floors, ' +
      map.transitions.length + ' transitions, ' + map.elevators.length + ' elevators, ' + data.plans.length + ' routes';
  }

  function drawEvaluation() {
    const host = document.getElementById('evaluation');
    const ev = data.evaluation;
    if (!ev) { host.appendChild(el('p', {}, 'No ground truth was given (munes report --truth DIR).')); return; }
    table(host, ['trajectory', 'value'], [
      ['ATE RMSE [m]', fmt(ev.ate_rmse_m, 3)], ['ATE max [m]', fmt(ev.ate_max_m, 3)],
      ['poses compared', ev.ate_pairs], ['RPE over 10 m [%]', fmt(ev.rpe_translation_percent, 2)],
      ['RPE rotation [deg/m]', fmt(ev.rpe_rotation_deg_per_m, 4)]]);
    table(host, ['floor', 'mapped altitude [m]', 'true altitude [m]', 'error [m]'], ev.floors.map((f) => [
      String(f.index), f.found ? fmt(f.mapped_altitude_m, 3) : { text: 'missing', bad: true }, fmt(f.true_altitude_m, 3),
      f.found ? fmt(Math.abs(f.mapped_altitude_m - f.true_altitude_m), 3) : '-']));
    table(host, ['transition', 'true kind', 'mapped kind', 'true start [s]'], ev.transitions.map((t) => [
      t.from_floor + ' \u2192 ' + t.to_floor, t.true_kind,
      t.mapped_kind ? { text: t.mapped_kind, bad: t.mapped_kind !== t.true_kind } : { text: 'missed', bad: true },
      fmt(t.t_start_s - (map.altitude.length ? map.altitude[0][0] : 0), 1)]));
    table(host, ['elevator', 'ridden', 'mapped centre error [m]'], ev.elevators.map((e) => [
      e.id, e.ridden ? 'yes' : 'no', e.error_m < 0 ? (e.ridden ? { text: 'not mapped', bad: true } : '-') : fmt(e.error_m, 2)]));
  }

  // ------------------------------------------------------------ self-test
  // What a headless browser test reads when it opens the page as
  // report.html#selftest: script errors and, per canvas, how many colours
  // it holds (one colour: nothing was drawn). Reading the pixels back takes
  // seconds with a software renderer, so a plain visit skips it.
  function selfTest() {
    const canvases = [];
    document.querySelectorAll('canvas').forEach((c) => {
      let pixels;
      if (c.id === 'view3d-canvas') {
        const gl = view.renderer.getContext();
        pixels = new Uint8Array(gl.drawingBufferWidth * gl.drawingBufferHeight * 4);
        gl.readPixels(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      } else {
        pixels = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      }
      const colours = new Set();
      const step = Math.max(1, Math.floor(pixels.length / 4 / 200000)) * 4;
      for (let i = 0; i < pixels.length && colours.size < 1000; i += step)
        colours.add((pixels[i] << 16) | (pixels[i + 1] << 8) | pixels[i + 2]);
      canvases.push({ id: c.id, colours: colours.size });
    });
    document.body.setAttribute(
        'data-selftest',
        JSON.stringify({webgl: view.ok, errors, canvases, draw_ms: Math.round(drawnMs),
                        self_test_ms: Math.round(performance.now() - drawnMs),
                        script_start_ms: Math.round(scriptStartMs), step_ms: stepMs}));
  }

  const stepMs = {};
  [drawSummary, buildView, drawAltitudePlots, drawTopViews, drawTimelines, drawEvaluation].forEach((step) => {
    const t0 = performance.now();
    try { step(); } catch (e) { errors.push(step.name + ': ' + e.message); consoleError.call(console, e); }
    stepMs[step.name] = Math.round(performance.now() - t0);
  });
  const drawnMs = performance.now();  // since the page began to load
  if (window.location.hash === '#selftest') try { selfTest(); } catch (e) {
    errors.push('selfTest: ' + e.message);
    document.body.setAttribute('data-selftest', JSON.stringify({ webgl: view.ok, errors, canvases: [] }));
  }
})();
