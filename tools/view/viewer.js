/* vertebra-view: the page's own script. Reads the JSON in #vertebra-data
 * (written by tools/view/view_html.cpp), builds the 3-D scene (three.js),
 * the plots (Chart.js) and the report tables, and links them to one time t.
 *
 * Conventions: world frame I, z up, metres, seconds, newtons; link poses are
 * [x, y, z, qx, qy, qz, qw] per frame, frames uniformly spaced over [0, T].
 * The page reports what it drew through data attributes on <body>, read by
 * the browser tests: data-ready, data-links, data-frames, data-plots,
 * data-series, data-series-names, data-limit-lines, data-load-ms, data-plots-ready,
 * data-plots-ready-ms, data-fps, data-frame-work-ms, data-render-scale,
 * data-time, data-cursor-x, data-dense, data-errors, data-error-list.
 * URL hash parameters: #t=1.5 (start time), &play=1, &speed=0.5, &follow=0.
 */
/* global THREE, Chart */
(function () {
  'use strict';

  var body = document.body;
  var errors = [];

  function recordError(message) {
    errors.push(String(message));
    body.dataset.errors = String(errors.length);
    body.dataset.errorList = JSON.stringify(errors.slice(0, 20));
  }
  window.addEventListener('error', function (e) {
    recordError(e.message || 'error');
  });
  window.addEventListener('unhandledrejection', function (e) {
    recordError('unhandled rejection: ' + e.reason);
  });
  var consoleError = console.error.bind(console);
  console.error = function () {
    recordError(Array.prototype.join.call(arguments, ' '));
    consoleError.apply(null, arguments);
  };

  var phases = { start: performance.now() };
  var data = JSON.parse(document.getElementById('vertebra-data').textContent);
  phases.parsed = performance.now();
  var T = data.meta.duration;
  var FOOT_COLORS = ['#e6194b', '#3cb44b', '#4363d8', '#f58231'];
  var SERIES_COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b',
    '#17becf', '#e377c2'];

  var state = { t: 0, playing: false, speed: 1, follow: true, dirty: true, cursorsDirty: false };

  function fmt(v, digits) {
    if (typeof v !== 'number' || !isFinite(v)) {
      return String(v);
    }
    var d = digits === undefined ? 4 : digits;
    var a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e5)) {
      return v.toExponential(d - 1);
    }
    return String(Number(v.toPrecision(d)));
  }

  function el(tag, attrs, text) {
    var e = document.createElement(tag);
    Object.keys(attrs || {}).forEach(function (k) {
      e.setAttribute(k, attrs[k]);
    });
    if (text !== undefined) {
      e.textContent = text;
    }
    return e;
  }

  function timeLink(t) {
    var a = el('a', { 'class': 'time', 'data-t': String(t), href: '#t=' + t }, fmt(t, 4) + ' s');
    return a;
  }

  function parseHash() {
    var out = {};
    window.location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
      var p = kv.split('=');
      if (p[0]) {
        out[p[0]] = decodeURIComponent(p[1] || '');
      }
    });
    return out;
  }

  // ------------------------------------------------------------- 3-D scene
  var canvas = document.getElementById('scene-canvas');
  // No MSAA and at most 1.5 device pixels per CSS pixel: playback at 60 frames/s
  // must hold on software WebGL too.
  var renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: false });
  var baseRatio = Math.min(window.devicePixelRatio || 1, 1.5);
  renderer.setPixelRatio(baseRatio);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdfe7ef);
  var camera = new THREE.PerspectiveCamera(45, 1, 0.05, 200);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x556070, 0.75));
  var sun = new THREE.DirectionalLight(0xffffff, 0.65);
  sun.position.set(2, -3, 6);
  scene.add(sun);

  var frames = data.frames;
  var nFrames = frames.t.length;
  var shapes = data.visuals.shapes;
  var bodyGroups = frames.poses.map(function () {
    var g = new THREE.Group();
    scene.add(g);
    return g;
  });

  function colorOf(rgba) {
    return new THREE.Color(rgba[0], rgba[1], rgba[2]);
  }

  shapes.forEach(function (s) {
    var g = s.shape;
    var mat = new THREE.MeshLambertMaterial({ color: colorOf(s.color),
      transparent: s.kind === 'collision', opacity: s.kind === 'collision' ? 0.6 : 1 });
    var obj;
    if (g.type === 'box') {
      obj = new THREE.Mesh(new THREE.BoxBufferGeometry(g.size[0], g.size[1], g.size[2]), mat);
    } else if (g.type === 'sphere') {
      obj = new THREE.Mesh(new THREE.SphereBufferGeometry(g.radius, 16, 12), mat);
    } else if (g.type === 'cylinder') {
      var cyl = new THREE.CylinderBufferGeometry(g.radius, g.radius, g.length, 20);
      cyl.rotateX(Math.PI / 2);  // three.js cylinders run along y, URDF ones along z
      obj = new THREE.Mesh(cyl, mat);
    } else {
      var pts = [];
      g.ends.forEach(function (e) {
        pts.push(new THREE.Vector3(0, 0, 0), new THREE.Vector3(e[0], e[1], e[2]));
      });
      obj = new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(pts),
        new THREE.LineBasicMaterial({ color: 0x333333 }));
    }
    obj.position.set(s.pose[0], s.pose[1], s.pose[2]);
    obj.quaternion.set(s.pose[3], s.pose[4], s.pose[5], s.pose[6]);
    bodyGroups[s.body].add(obj);
  });

  // Terrain: the height grid as a surface, with grid lines every 0.25 m.
  (function buildTerrain() {
    var tr = data.terrain;
    var nx = tr.nx;
    var ny = tr.ny;
    var pos = new Float32Array(nx * ny * 3);
    var col = new Float32Array(nx * ny * 3);
    var hmin = Infinity;
    var hmax = -Infinity;
    tr.heights.forEach(function (h) {
      hmin = Math.min(hmin, h);
      hmax = Math.max(hmax, h);
    });
    var span = Math.max(hmax - hmin, 1e-6);
    for (var j = 0; j < ny; j++) {
      for (var i = 0; i < nx; i++) {
        var k = j * nx + i;
        var h = tr.heights[k];
        pos[3 * k] = tr.x0 + i * tr.cell;
        pos[3 * k + 1] = tr.y0 + j * tr.cell;
        pos[3 * k + 2] = h;
        var a = (h - hmin) / span;
        col[3 * k] = 0.62 + 0.25 * a;
        col[3 * k + 1] = 0.66 + 0.12 * a;
        col[3 * k + 2] = 0.58 - 0.1 * a;
      }
    }
    var idx = [];
    for (j = 0; j < ny - 1; j++) {
      for (i = 0; i < nx - 1; i++) {
        var v = j * nx + i;
        idx.push(v, v + 1, v + nx + 1, v, v + nx + 1, v + nx);
      }
    }
    var geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    geo.setAttribute('color', new THREE.BufferAttribute(col, 3));
    geo.setIndex(idx);
    geo.computeVertexNormals();
    scene.add(new THREE.Mesh(geo, new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors,
      side: THREE.DoubleSide })));
    var every = Math.max(1, Math.round(0.25 / tr.cell));
    var lines = [];
    function vtx(ii, jj) {
      var kk = jj * nx + ii;
      return new THREE.Vector3(pos[3 * kk], pos[3 * kk + 1], pos[3 * kk + 2] + 0.002);
    }
    for (j = 0; j < ny; j += every) {
      for (i = 0; i + 1 < nx; i++) {
        lines.push(vtx(i, j), vtx(i + 1, j));
      }
    }
    for (i = 0; i < nx; i += every) {
      for (j = 0; j + 1 < ny; j++) {
        lines.push(vtx(i, j), vtx(i, j + 1));
      }
    }
    scene.add(new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(lines),
      new THREE.LineBasicMaterial({ color: 0x7d8776, transparent: true, opacity: 0.55 })));
  }());

  // CoM path, footholds, contact-force arrows.
  (function buildPaths() {
    var pts = [];
    for (var k = 0; k < nFrames; k++) {
      pts.push(new THREE.Vector3(frames.com[3 * k], frames.com[3 * k + 1], frames.com[3 * k + 2]));
    }
    scene.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
      new THREE.LineBasicMaterial({ color: 0x7b2cbf })));
    data.footholds.forEach(function (f) {
      var foot = ['LF', 'RF', 'LH', 'RH'].indexOf(f.foot);
      var disc = new THREE.Mesh(new THREE.CircleBufferGeometry(0.03, 20),
        new THREE.MeshBasicMaterial({ color: FOOT_COLORS[foot], transparent: true, opacity: 0.8 }));
      disc.position.set(f.p[0], f.p[1], f.p[2] + 0.003);
      scene.add(disc);
    });
  }());
  var comMarker = new THREE.Mesh(new THREE.SphereBufferGeometry(0.025, 12, 8),
    new THREE.MeshBasicMaterial({ color: 0x7b2cbf }));
  scene.add(comMarker);

  var fmax = 1;
  for (var q = 0; q < frames.forces.length; q += 3) {
    fmax = Math.max(fmax, Math.hypot(frames.forces[q], frames.forces[q + 1], frames.forces[q + 2]));
  }
  // Arrow scale: the largest force is 0.4-1 m long, at a round number of N per 0.1 m.
  var nPerDm = Math.pow(10, Math.floor(Math.log10(fmax / 8)));
  [1, 2, 5, 10].some(function (m) {
    if (nPerDm * m >= fmax / 8) {
      nPerDm *= m;
      return true;
    }
    return false;
  });
  var forceScale = 0.1 / nPerDm;  // [m/N]
  var UP = new THREE.Vector3(0, 1, 0);
  var shaftGeo = new THREE.CylinderBufferGeometry(0.009, 0.009, 1, 10);
  shaftGeo.translate(0, 0.5, 0);
  var headGeo = new THREE.ConeBufferGeometry(0.025, 1, 14);
  headGeo.translate(0, 0.5, 0);
  // An arrow along +y of its group: shaft then head, both scaled to length.
  function makeArrow(color) {
    var g = new THREE.Group();
    // Drawn over everything: a force on the robot points up the leg that would hide it.
    var mat = new THREE.MeshBasicMaterial({ color: color, depthTest: false, transparent: true,
      opacity: 0.9 });
    g.renderOrder = 10;
    g.shaft = new THREE.Mesh(shaftGeo, mat);
    g.head = new THREE.Mesh(headGeo, mat);
    g.shaft.renderOrder = 10;
    g.head.renderOrder = 10;
    g.add(g.shaft, g.head);
    g.setLength = function (len) {
      var head = Math.min(0.06, 0.35 * len);
      g.shaft.scale.set(1, len - head, 1);
      g.head.scale.set(1, head, 1);
      g.head.position.y = len - head;
    };
    scene.add(g);
    return g;
  }
  var arrows = FOOT_COLORS.map(makeArrow);

  var tmpA = new THREE.Quaternion();
  var tmpB = new THREE.Quaternion();
  var tmpV = new THREE.Vector3();
  var basePos = new THREE.Vector3();
  var lastBase = null;

  function lerpArray(arr, stride, i0, a, off, out) {
    var b = i0 * stride + off;
    var c = Math.min(i0 + 1, nFrames - 1) * stride + off;
    out.set(arr[b] + a * (arr[c] - arr[b]), arr[b + 1] + a * (arr[c + 1] - arr[b + 1]),
      arr[b + 2] + a * (arr[c + 2] - arr[b + 2]));
    return out;
  }

  function updateScene(t) {
    var u = Math.max(0, Math.min(1, t / T)) * (nFrames - 1);
    var i0 = Math.min(Math.floor(u), nFrames - 2);
    var a = u - i0;
    bodyGroups.forEach(function (g, b) {
      var p = frames.poses[b];
      lerpArray(p, 7, i0, a, 0, g.position);
      var o0 = i0 * 7 + 3;
      var o1 = (i0 + 1) * 7 + 3;
      tmpA.set(p[o0], p[o0 + 1], p[o0 + 2], p[o0 + 3]);
      tmpB.set(p[o1], p[o1 + 1], p[o1 + 2], p[o1 + 3]);
      THREE.Quaternion.slerp(tmpA, tmpB, g.quaternion, a);
    });
    lerpArray(frames.com, 3, i0, a, 0, comMarker.position);
    var near = a < 0.5 ? i0 : i0 + 1;
    for (var f = 0; f < 4; f++) {
      var inContact = frames.contact[near * 4 + f] === 1;
      lerpArray(frames.forces, 12, i0, a, 3 * f, tmpV);
      var len = tmpV.length();
      arrows[f].visible = inContact && len > 1e-6;
      if (arrows[f].visible) {
        // Arrow starts at the foot and shows the force on the robot.
        lerpArray(frames.feet, 12, i0, a, 3 * f, arrows[f].position);
        arrows[f].quaternion.setFromUnitVectors(UP, tmpV.divideScalar(len));
        arrows[f].setLength(Math.max(len * forceScale, 0.03));
      }
    }
    lerpArray(frames.poses[0], 7, i0, a, 0, basePos);
    if (state.follow) {
      if (lastBase) {
        tmpV.subVectors(basePos, lastBase);
        camera.position.add(tmpV);
        controls.target.add(tmpV);
      }
    }
    lastBase = lastBase || new THREE.Vector3();
    lastBase.copy(basePos);
  }

  // Camera: from the front-left side, looking at the base at t = 0.
  var p0 = frames.poses[0];
  camera.position.set(p0[0] + 0.9, p0[1] - 2.0, p0[2] + 0.6);
  var controls = new THREE.OrbitControls(camera, canvas);
  controls.target.set(p0[0], p0[1], p0[2] - 0.15);
  controls.enableDamping = false;
  controls.update();
  controls.addEventListener('change', function () {
    state.dirty = true;
  });

  function resizeScene() {
    var w = canvas.clientWidth;
    var h = canvas.clientHeight;
    if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) ||
        canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(h, 1);
      camera.updateProjectionMatrix();
      state.dirty = true;
    }
  }

  phases.scene = performance.now();

  // ----------------------------------------------------------------- plots
  var charts = [];
  var pendingCharts = [];
  var seriesNames = {};
  var limitLines = {};
  var nSeries = 0;
  var plotsEl = document.getElementById('plots');
  var groupTitles = { base: 'Base', torso: 'Torso', forces: 'Contacts', legs: 'Legs (joint space)',
    dense: 'Dense check' };
  var lastGroup = null;

  function cursorPlugin() {
    return {
      id: 'vertebraCursor',
      afterLayout: function (chart) {
        chart.$cursorDirty = true;
        state.cursorsDirty = true;
      }
    };
  }

  data.plots.forEach(function (plot) {
    if (plot.group !== lastGroup) {
      plotsEl.appendChild(el('h2', { 'class': 'group-title' }, groupTitles[plot.group] || plot.group));
      lastGroup = plot.group;
    }
    var box = el('div', { 'class': 'plot', id: 'plot-' + plot.id });
    box.appendChild(el('h3', {}, plot.title));
    if (plot.note && plot.series.length > 0) {
      box.appendChild(el('div', { 'class': 'note' }, plot.note));
    }
    plotsEl.appendChild(box);
    seriesNames[plot.id] = plot.series.map(function (s) {
      return s.name;
    });
    limitLines[plot.id] = plot.series.length ? plot.limits.length : 0;
    if (plot.series.length === 0) {
      box.appendChild(el('div', { 'class': 'chart-box empty' }, plot.note || 'no data'));
      return;
    }
    var chartBox = el('div', { 'class': 'chart-box' });
    var cv = el('canvas');
    chartBox.appendChild(cv);
    var cursor = el('div', { 'class': 'cursor' });
    chartBox.appendChild(cursor);
    box.appendChild(chartBox);
    nSeries += plot.series.length;
    // Charts are built after the page is shown, one per frame in page order
    // (the first ones are on screen), so the 3-D view is up at once.
    pendingCharts.push(function () {
      var isGait = plot.id === 'gait';
      var datasets = plot.series.map(function (s, i) {
        var color = isGait ? FOOT_COLORS[i] : (plot.group === 'forces' ? FOOT_COLORS[i]
          : SERIES_COLORS[i % SERIES_COLORS.length]);
        var pts = s.x.map(function (x, k) {
          return { x: x, y: s.y[k] };
        });
        return { label: s.name, data: pts, borderColor: color, backgroundColor: color,
          borderWidth: isGait ? 9 : 1.5, pointRadius: 0, spanGaps: false, stepped: !!s.stepped };
      });
      plot.limits.forEach(function (lim) {
        var color = lim.series >= 0 ? datasets[lim.series].borderColor : '#555';
        datasets.push({ label: (lim.series >= 0 ? plot.series[lim.series].name + ' ' : '') + lim.label,
          data: [{ x: 0, y: lim.value }, { x: T, y: lim.value }], borderColor: color,
          borderDash: [6, 4], borderWidth: 1, pointRadius: 0, isLimit: true });
      });
      var yScale = { title: { display: true, text: plot.yLabel } };
      if (isGait) {
        yScale.min = -0.5;
        yScale.max = 3.5;
        yScale.reverse = true;
        yScale.ticks = { stepSize: 1, callback: function (v) {
          return ['LF', 'RF', 'LH', 'RH'][v] || '';
        } };
      }
      var chart = new Chart(cv, {
        type: 'line',
        data: { datasets: datasets },
        plugins: [cursorPlugin()],
        options: {
          animation: false,
          parsing: false,
          normalized: true,
          responsive: true,
          maintainAspectRatio: false,
          interaction: { mode: 'nearest', intersect: false, axis: 'x' },
          scales: {
            x: { type: 'linear', min: 0, max: T, title: { display: true, text: 'time [s]' } },
            y: yScale
          },
          plugins: {
            legend: { display: !isGait, labels: { boxWidth: 12, filter: function (item, cd) {
              return !cd.datasets[item.datasetIndex].isLimit;
            } } },
            tooltip: { enabled: true }
          },
          onClick: function (evt, elements, c) {
            var x = c.scales.x.getValueForPixel(evt.x);
            setTime(x);
          }
        }
      });
      chart.$cursor = cursor;
      charts.push(chart);
    });
  });

  function updateCursors(t) {
    state.cursorsDirty = false;
    charts.forEach(function (c, i) {
      var area = c.chartArea;
      if (!area) {
        return;
      }
      var x = c.scales.x.getPixelForValue(t);
      c.$cursor.style.transform = 'translateX(' + x.toFixed(1) + 'px)';
      if (c.$cursorDirty) {
        c.$cursor.style.top = area.top + 'px';
        c.$cursor.style.height = (area.bottom - area.top) + 'px';
        c.$cursorDirty = false;
      }
      if (i === 0) {
        body.dataset.cursorX = x.toFixed(1);
      }
    });
  }

  phases.plots = performance.now();

  // ---------------------------------------------------------------- report
  function row(table, label, content) {
    var tr = el('tr');
    tr.appendChild(el('td', {}, label));
    var td = el('td');
    (Array.isArray(content) ? content : [content]).forEach(function (c) {
      td.appendChild(typeof c === 'string' ? document.createTextNode(c) : c);
    });
    tr.appendChild(td);
    table.appendChild(tr);
  }

  function worstFamily(obj, key) {
    var best = null;
    Object.keys(obj || {}).forEach(function (fam) {
      var e = obj[fam];
      if (!e || typeof e[key] !== 'number') {
        return;
      }
      var tol = typeof e.tolerance === 'number' && e.tolerance > 0 ? e.tolerance : 1;
      var score = e[key] / tol;
      if (!best || score > best.score) {
        best = { fam: fam, e: e, score: score };
      }
    });
    return best;
  }

  (function buildReport() {
    var r = data.report;
    var m = data.meta;
    var pr = m.problem || {};
    var terrainName = (pr.terrain && pr.terrain.name) || data.terrain.name;
    document.getElementById('title').textContent = 'Vertebra plan: ' + m.robot + ' · ' +
      (pr.gait || '?') + ' · ' + terrainName;
    var badge = document.getElementById('status-badge');
    badge.textContent = r.status;
    badge.className = 'badge ' + (r.status === 'success' ? 'ok' : 'bad');
    document.getElementById('subtitle').textContent = (pr.distance !== undefined ? pr.distance +
      ' m in ' : '') + fmt(T) + ' s · ' + (m.rigid ? 'rigid torso' : 'articulated torso (' +
      m.torso_joints.join(', ') + ')');
    var tb = document.getElementById('report-table');
    row(tb, 'status', r.status + (r.message ? ': ' + r.message : ''));
    row(tb, 'robot', m.robot + ' (' + fmt(m.mass) + ' kg)');
    row(tb, 'gait / terrain', (pr.gait || '?') + ' / ' + terrainName + ' (μ = ' +
      fmt(data.terrain.mu, 3) + ')');
    if (typeof r.solve_time_s === 'number') {
      row(tb, 'solve time', fmt(r.solve_time_s, 3) + ' s');
    }
    if (r.iterations) {
      row(tb, 'iterations', r.iterations.outer + ' outer, ' + r.iterations.inner + ' inner');
    }
    if (r.sizes) {
      row(tb, 'size', r.sizes.variables + ' variables, ' + r.sizes.residuals + ' residuals');
    }
    var w = worstFamily(r.violations, 'max');
    if (w) {
      var wt = [w.fam + ' ' + fmt(w.e.max, 3) + ' ' + (w.e.unit || '') + ' (tolerance ' +
        fmt(r.tolerance, 2) + ') at '];
      wt.push(typeof w.e.worst_time_s === 'number' ? timeLink(w.e.worst_time_s) : '?');
      row(tb, 'worst family at points', wt);
    }
    var dw = worstFamily(r.dense, 'max');
    if (dw) {
      row(tb, 'worst family densely', dw.fam + ' ' + fmt(dw.e.max, 3) + ' ' + (dw.e.unit || '') +
        (typeof dw.e.tolerance === 'number' ? ' (tolerance ' + fmt(dw.e.tolerance, 2) + ')' : '') +
        (typeof dw.e.rms === 'number' ? ', rms ' + fmt(dw.e.rms, 3) : ''));
    } else if (r.dense_check) {
      var dc = r.dense_check;
      var parts = [];
      if (dc.dynamics) {
        parts.push('dynamics ' + fmt(dc.dynamics.linear_max, 3) + ' m/s² | ' +
          fmt(dc.dynamics.angular_max, 3) + ' rad/s²');
      }
      if (typeof dc.terrain_penetration_max === 'number') {
        parts.push('penetration ' + fmt(dc.terrain_penetration_max, 3) + ' m');
      }
      if (typeof dc.friction_excess_max === 'number') {
        parts.push('friction excess ' + fmt(dc.friction_excess_max, 3) + ' N');
      }
      row(tb, 'dense re-check', parts.join('; ') + ' (at ' + dc.rate_hz + ' Hz)');
    }
    row(tb, 'dense check plot', data.dense ? 'from dense.csv' : 'dense check not available');
    row(tb, 'joints', m.joints_source);

    var ft = document.getElementById('flags-table');
    var js = data.jointsSummary || {};
    if (m.joints_summary_note) {
      row(ft, 'note', m.joints_summary_note);
    }
    function limitRow(name, lim) {
      if (!lim) {
        return;
      }
      var c = [String(lim.violations) + ' joint-samples'];
      if (lim.worst) {
        c.push('; worst ' + lim.worst.joint + ' by ' + fmt(lim.worst.excess, 3) + ' at ',
          timeLink(lim.worst.t));
      }
      row(ft, name, c);
    }
    limitRow('position limits', js.position_limits);
    limitRow('velocity limits', js.velocity_limits);
    if (js.torque && js.torque.worst) {
      row(ft, 'torque', ['worst ' + js.torque.worst.joint + ' ' + fmt(js.torque.worst.tau, 4) + ' N·m = ' +
        fmt(100 * js.torque.worst_ratio, 3) + ' % of effort at ', timeLink(js.torque.worst.t),
        '; ' + js.torque.violations + ' over']);
    }
    if (js.max_joint_velocity && js.max_joint_velocity.overall) {
      var mv = js.max_joint_velocity.overall;
      row(ft, 'fastest joint', [mv.joint + ' ' + fmt(mv.value, 4) + ' rad/s at ', timeLink(mv.t)]);
    }
    function timesRow(name, count, times) {
      if (count === undefined) {
        return;
      }
      var c = [String(count) + ' samples'];
      (times || []).slice(0, 8).forEach(function (t, i) {
        c.push(i === 0 ? ': ' : ', ', timeLink(t));
      });
      row(ft, name, c);
    }
    if (js.ik) {
      timesRow('IK unreachable', js.ik.unreachable_samples, js.ik.unreachable_times);
      timesRow('IK at a joint limit', js.ik.limit_clamped_samples, js.ik.limit_clamped_times);
      if (typeof js.ik.max_distance === 'number') {
        row(ft, 'IK residual', [fmt(js.ik.max_distance, 3) + ' m at ', timeLink(js.ik.max_distance_t)]);
      }
    }
    if (js.singular) {
      timesRow('near-singular', js.singular.samples, js.singular.times);
    }
    if (!ft.firstChild) {
      row(ft, 'flags', 'none available');
    }

    var lg = data.visuals.legend;
    var legend = document.getElementById('legend');
    var parts2 = ['Robot: ' + data.visuals.linksDrawn + ' links (' + lg.box + ' boxes, ' + lg.cylinder +
      ' cylinders, ' + lg.sphere + ' spheres from the URDF visuals'];
    if (lg.mesh_as_collision + lg.mesh_as_bone > 0) {
      parts2.push('meshes, whose files are not shipped: ' + lg.mesh_as_collision +
        ' drawn as their collision shape, ' + lg.mesh_as_bone + ' as bone lines');
    }
    legend.appendChild(document.createTextNode(parts2.join('; ') +
      '). Arrows: contact force on the robot, 0.1 m per ' +
      fmt(nPerDm) + ' N. Discs: footholds. Purple: CoM path. Terrain: ' + data.terrain.name +
      (data.terrain.note ? ' (' + data.terrain.note + ')' : '') + '.'));
    ['LF', 'RF', 'LH', 'RH'].forEach(function (f, i) {
      var sw = el('span', { 'class': 'swatch' });
      sw.style.background = FOOT_COLORS[i];
      legend.appendChild(sw);
      legend.appendChild(document.createTextNode(f));
    });
    document.getElementById('footer').textContent = 'Results: ' + m.results_dir +
      '. Plot series keep exact samples (min and max per time bucket when thinned). ' +
      'Generated by vertebra-view.';
  }());

  document.body.addEventListener('click', function (e) {
    var a = e.target.closest ? e.target.closest('a.time') : null;
    if (a) {
      e.preventDefault();
      setTime(parseFloat(a.getAttribute('data-t')));
    }
  });

  // --------------------------------------------------------------- playback
  var slider = document.getElementById('slider');
  var readout = document.getElementById('time-readout');
  var playBtn = document.getElementById('play');
  var overlay = document.getElementById('scene-overlay');
  slider.max = String(T);
  slider.step = String(Math.max(T / 10000, 0.0005));

  function setTime(t) {
    state.t = Math.max(0, Math.min(T, isFinite(t) ? t : 0));
    state.dirty = true;
  }

  // Playback keeps 60 frames/s by rendering the 3-D view at a lower resolution
  // while frames come late (software WebGL); full resolution when paused.
  var renderScale = 1;
  var avgInterval = 1000 / 60;
  var lastScaleChange = 0;

  function setRenderScale(scale) {
    if (scale !== renderScale) {
      renderScale = scale;
      renderer.setPixelRatio(baseRatio * scale);
      body.dataset.renderScale = scale.toFixed(2);
      state.dirty = true;
    }
  }

  function adaptResolution(now, interval) {
    avgInterval = 0.85 * avgInterval + 0.15 * interval;
    if (now - lastScaleChange < 300) {
      return;
    }
    if (avgInterval > 18.5 && renderScale > 0.3) {
      setRenderScale(Math.max(0.3, renderScale * 0.8));
      lastScaleChange = now;
    } else if (avgInterval < 17.3 && renderScale < 1) {
      setRenderScale(Math.min(1, renderScale * 1.1));
      lastScaleChange = now;
    }
  }

  function setPlaying(p) {
    state.playing = p;
    if (!p) {
      setRenderScale(1);
    }
    playBtn.textContent = p ? '❚❚' : '▶';
    if (p && state.t >= T) {
      state.t = 0;
    }
  }

  slider.addEventListener('input', function () {
    setTime(parseFloat(slider.value));
  });
  playBtn.addEventListener('click', function () {
    setPlaying(!state.playing);
  });
  document.getElementById('speed').addEventListener('change', function (e) {
    state.speed = parseFloat(e.target.value);
  });
  document.getElementById('follow').addEventListener('change', function (e) {
    state.follow = e.target.checked;
  });
  window.addEventListener('keydown', function (e) {
    if (e.code === 'Space' && e.target.tagName !== 'INPUT' && e.target.tagName !== 'SELECT') {
      e.preventDefault();
      setPlaying(!state.playing);
    }
  });

  var lastNow = null;
  var fpsCount = 0;
  var fpsStart = null;
  var workMs = 0;

  function render() {
    var w0 = performance.now();
    resizeScene();
    updateScene(state.t);
    renderer.render(scene, camera);
    updateCursors(state.t);
    slider.value = String(state.t);
    readout.textContent = 't = ' + state.t.toFixed(3) + ' s';
    overlay.textContent = 't = ' + state.t.toFixed(2) + ' s';
    body.dataset.time = state.t.toFixed(4);
    state.dirty = false;
    workMs += performance.now() - w0;
  }

  function tick(now) {
    if (state.playing) {
      if (lastNow !== null) {
        adaptResolution(now, now - lastNow);
        var t = state.t + state.speed * (now - lastNow) / 1000;
        if (t >= T) {
          t = T;
          setPlaying(false);
        }
        state.t = t;
        state.dirty = true;
      }
      // Frame rate over the last second of playback, from requestAnimationFrame.
      if (fpsStart === null) {
        fpsStart = now;
        fpsCount = 0;
        workMs = 0;
      }
      fpsCount++;
      if (now - fpsStart >= 1000) {
        body.dataset.fps = (1000 * (fpsCount - 1) / (now - fpsStart)).toFixed(1);
        body.dataset.frameWorkMs = (workMs / fpsCount).toFixed(2);
        fpsStart = now;
        fpsCount = 0;
        workMs = 0;
      }
    } else {
      fpsStart = null;
    }
    lastNow = now;
    if (state.dirty) {
      render();
    } else if (state.cursorsDirty) {
      updateCursors(state.t);
    }
    window.requestAnimationFrame(tick);
  }

  var hash = parseHash();
  if (hash.speed) {
    state.speed = parseFloat(hash.speed) || 1;
    document.getElementById('speed').value = String(state.speed);
  }
  if (hash.follow === '0') {
    state.follow = false;
    document.getElementById('follow').checked = false;
  }
  setTime(hash.t ? parseFloat(hash.t) : 0);
  window.addEventListener('hashchange', function () {
    var h = parseHash();
    if (h.t) {
      setTime(parseFloat(h.t));
    }
  });

  window.vertebraView = {
    setTime: setTime,
    play: function () {
      setPlaying(true);
    },
    pause: function () {
      setPlaying(false);
    },
    state: state,
    arrows: arrows,
    // Resolves after the next rendered frame (for screenshots).
    rendered: function () {
      return new Promise(function (resolve) {
        window.requestAnimationFrame(function () {
          window.requestAnimationFrame(resolve);
        });
      });
    }
  };

  render();
  body.dataset.links = String(data.visuals.linksDrawn);
  body.dataset.shapes = String(shapes.length);
  body.dataset.frames = String(nFrames);
  body.dataset.plots = String(pendingCharts.length);
  body.dataset.series = String(nSeries);
  body.dataset.seriesNames = JSON.stringify(seriesNames);
  body.dataset.limitLines = JSON.stringify(limitLines);
  body.dataset.dense = data.dense ? 'available' : 'absent';
  body.dataset.duration = String(T);
  phases.ready = performance.now();
  Object.keys(phases).forEach(function (k) {
    phases[k] = Math.round(phases[k]);
  });
  body.dataset.phasesMs = JSON.stringify(phases);
  body.dataset.loadMs = phases.ready.toFixed(1);
  body.dataset.ready = '1';
  body.dataset.renderScale = '1.00';
  if (hash.play === '1') {
    setPlaying(true);
  }
  window.requestAnimationFrame(tick);

  // In slices of about 40 ms between frames, so the page stays responsive.
  function buildCharts() {
    var t0 = performance.now();
    while (pendingCharts.length && performance.now() - t0 < 40) {
      pendingCharts.shift()();
    }
    state.cursorsDirty = true;
    body.dataset.plotsBuilt = String(charts.length);
    if (pendingCharts.length) {
      window.setTimeout(buildCharts, 0);
    } else {
      body.dataset.plotsReadyMs = performance.now().toFixed(1);
      body.dataset.plotsReady = '1';
    }
  }
  window.setTimeout(buildCharts, 0);
}());
