/* vertebra-view, module 1 of 6 (core): the shared namespace window.VV, the
 * page data, the time state, error recording and small DOM helpers.
 *
 * The page's modules are inlined by vertebra-view in this order, each in its
 * own <script>: viewer-core.js, viewer-meshes.js, viewer-scene.js,
 * viewer-plots.js, viewer-report.js, viewer-playback.js. Each reads what the
 * earlier ones put on VV and adds its own part.
 *
 * Conventions: world frame I, z up, metres, seconds, newtons; link poses are
 * [x, y, z, qx, qy, qz, qw] per frame, frames uniformly spaced over [0, T].
 * The page reports what it drew through data attributes on <body>, read by
 * the browser tests: data-ready, data-links, data-frames, data-plots,
 * data-series, data-series-names, data-limit-lines, data-load-ms, data-plots-ready,
 * data-plots-ready-ms, data-fps, data-frame-work-ms, data-render-scale,
 * data-time, data-cursor-x, data-dense, data-meshes, data-mesh-triangles,
 * data-mesh-fallbacks, data-draw-calls, data-terrain-triangles,
 * data-robot-triangles, data-errors, data-error-list.
 */
(function () {
  'use strict';

  var VV = window.VV = {};
  var body = VV.body = document.body;
  var errors = [];

  function recordError(message) {
    errors.push(String(message));
    body.dataset.errors = String(errors.length);
    body.dataset.errorList = JSON.stringify(errors.slice(0, 20));
  }
  VV.recordError = recordError;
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

  VV.phases = { start: performance.now() };
  VV.data = JSON.parse(document.getElementById('vertebra-data').textContent);
  VV.phases.parsed = performance.now();
  VV.T = VV.data.meta.duration;  // plan duration [s]
  VV.FOOT_NAMES = ['LF', 'RF', 'LH', 'RH'];
  VV.FOOT_COLORS = ['#e6194b', '#3cb44b', '#4363d8', '#f58231'];
  VV.SERIES_COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b',
    '#17becf', '#e377c2'];

  // t: plan time [s]; dirty: the 3-D view and the time readouts need a redraw;
  // cursorsDirty: the plot cursors need placing (layout changed or t moved).
  VV.state = { t: 0, playing: false, speed: 1, follow: true, dirty: true, cursorsDirty: false };

  VV.setTime = function (t) {
    VV.state.t = Math.max(0, Math.min(VV.T, isFinite(t) ? t : 0));
    VV.state.dirty = true;
    VV.state.cursorsDirty = true;
  };

  // A number with `digits` significant digits (4 by default), exponent form
  // outside [1e-3, 1e5).
  VV.fmt = function (v, digits) {
    if (typeof v !== 'number' || !isFinite(v)) {
      return String(v);
    }
    var d = digits === undefined ? 4 : digits;
    var a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e5)) {
      return v.toExponential(d - 1);
    }
    return String(Number(v.toPrecision(d)));
  };

  VV.el = function (tag, attrs, text) {
    var e = document.createElement(tag);
    Object.keys(attrs || {}).forEach(function (k) {
      e.setAttribute(k, attrs[k]);
    });
    if (text !== undefined) {
      e.textContent = text;
    }
    return e;
  };

  // A link that moves the time slider to t [s] (handled in viewer-playback.js).
  VV.timeLink = function (t) {
    return VV.el('a', { 'class': 'time', 'data-t': String(t), href: '#t=' + t }, VV.fmt(t, 4) + ' s');
  };

  VV.parseHash = function () {
    var out = {};
    window.location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
      var p = kv.split('=');
      if (p[0]) {
        out[p[0]] = decodeURIComponent(p[1] || '');
      }
    });
    return out;
  };
}());
