/* vertebra-view, module 6 of 6 (playback): the controls (play/pause, time
 * slider, speed, follow), the requestAnimationFrame loop, the frame-rate
 * measurement, the URL hash (#t=1.5&play=1&speed=0.5&follow=0), the
 * window.vertebraView API used by the tests and the PNG renderer, and the
 * page's final data attributes.
 *
 * Per frame of playback: the 3-D view is posed and drawn; the slider, the
 * time readouts and the plot cursors (visible charts only) are updated every
 * `VV.tuning.domEvery`-th frame, as each DOM change costs a repaint and a
 * composite of the page. Paused, everything follows each change at once.
 */
(function (VV) {
  'use strict';

  var state = VV.state;
  var body = VV.body;
  var T = VV.T;
  var scene3d = VV.scene3d;
  var plots = VV.plots;

  // domEvery: DOM updates once per this many frames of playback.
  // minScale: lowest render scale (of 1.5 device px per CSS px at most) that
  // the resolution adaptation may choose when frames come late.
  VV.tuning = { domEvery: 3, minScale: 0.6 };

  var slider = document.getElementById('slider');
  var readout = document.getElementById('time-readout');
  var playBtn = document.getElementById('play');
  var overlay = document.getElementById('scene-overlay');
  slider.max = String(T);
  slider.step = String(Math.max(T / 10000, 0.0005));

  // Lower resolution while frames come late during playback, full when paused.
  // A frame is late when more than 25 ms (1.5 periods at 60 Hz) passed since
  // the previous one. Two late frames within 1 s lower the render scale by
  // 15 %; a step back up is tried after 4 s without a late frame, but not to
  // a scale that gave late frames in the last 20 s, so the scale settles where
  // every frame is on time instead of oscillating (each change reallocates
  // the drawing buffer, which itself costs a frame).
  var renderScale = 1;
  var lastScaleChange = 0;  // [ms] performance.now() of the last change
  var lateTimes = [];       // [ms] late frames in the last second
  var lastLate = -1e9;      // [ms]
  var failedScale = 2;      // lowest scale that gave late frames ...
  var failedAt = -1e9;      // ... and when [ms]

  function setRenderScale(scale) {
    if (scale !== renderScale) {
      renderScale = scale;
      scene3d.renderer.setPixelRatio(scene3d.baseRatio * scale);
      body.dataset.renderScale = scale.toFixed(2);
      state.dirty = true;
    }
  }

  function adaptResolution(now, interval) {
    if (interval > 25) {
      lateTimes.push(now);
      lastLate = now;
    }
    while (lateTimes.length && now - lateTimes[0] > 1000) {
      lateTimes.shift();
    }
    if (now - lastScaleChange < 250) {
      return;
    }
    if (lateTimes.length >= 2 && renderScale > VV.tuning.minScale) {
      failedScale = Math.min(failedScale, renderScale);
      failedAt = now;
      setRenderScale(Math.max(VV.tuning.minScale, renderScale * 0.85));
      lastScaleChange = now;
      lateTimes = [];
    } else if (renderScale < 1 && now - lastLate > 4000 && now - lastScaleChange > 4000) {
      var next = Math.min(1, renderScale / 0.85);
      if (now - failedAt > 20000) {
        failedScale = 2;
      }
      if (next < failedScale - 1e-6) {
        setRenderScale(next);
        lastScaleChange = now;
      }
    }
  }

  var playScale = 1;  // render scale of the last playback, resumed on play

  function setPlaying(p) {
    if (p && !state.playing) {
      setRenderScale(playScale);
    }
    state.playing = p;
    if (!p) {
      playScale = renderScale;
      setRenderScale(1);
      state.cursorsDirty = true;
      domDue = true;
    }
    playBtn.textContent = p ? '❚❚' : '▶';
    if (p && state.t >= T) {
      state.t = 0;
    }
  }

  slider.addEventListener('input', function () {
    VV.setTime(parseFloat(slider.value));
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
  var frameNo = 0;
  var domDue = true;

  // Slider, readouts and data-time: what the user and the tests read.
  function updateDom() {
    slider.value = String(state.t);
    readout.textContent = 't = ' + state.t.toFixed(3) + ' s';
    overlay.textContent = 't = ' + state.t.toFixed(2) + ' s';
    body.dataset.time = state.t.toFixed(4);
    domDue = false;
  }

  function render() {
    var w0 = performance.now();
    scene3d.render(state.t);
    state.dirty = false;
    var domFrame = !state.playing || frameNo % VV.tuning.domEvery === 0;
    if (domFrame) {
      plots.updateCursors(state.t, !state.playing);
      updateDom();
    } else {
      domDue = true;
    }
    workMs += performance.now() - w0;
  }

  function tick(now) {
    frameNo++;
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
    } else if (state.cursorsDirty && (!state.playing || frameNo % VV.tuning.domEvery === 0)) {
      plots.updateCursors(state.t, !state.playing);
    }
    if (domDue && !state.playing) {
      updateDom();
    }
    window.requestAnimationFrame(tick);
  }

  var hash = VV.parseHash();
  if (hash.speed) {
    state.speed = parseFloat(hash.speed) || 1;
    document.getElementById('speed').value = String(state.speed);
  }
  if (hash.follow === '0') {
    state.follow = false;
    document.getElementById('follow').checked = false;
  }
  VV.setTime(hash.t ? parseFloat(hash.t) : 0);
  window.addEventListener('hashchange', function () {
    var h = VV.parseHash();
    if (h.t) {
      VV.setTime(parseFloat(h.t));
    }
  });

  window.vertebraView = {
    setTime: VV.setTime,
    play: function () {
      setPlaying(true);
    },
    pause: function () {
      setPlaying(false);
    },
    state: state,
    arrows: scene3d.arrows,
    tuning: VV.tuning,
    drawCalls: scene3d.drawCalls,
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
  var phases = VV.phases;
  body.dataset.links = String(VV.data.visuals.linksDrawn);
  body.dataset.shapes = String(VV.data.visuals.shapes.length);
  body.dataset.frames = String(VV.data.frames.t.length);
  body.dataset.plots = String(plots.count);
  body.dataset.series = String(plots.nSeries);
  body.dataset.seriesNames = JSON.stringify(plots.seriesNames);
  body.dataset.limitLines = JSON.stringify(plots.limitLines);
  body.dataset.dense = VV.data.dense ? 'available' : 'absent';
  body.dataset.duration = String(T);
  body.dataset.drawCalls = String(scene3d.drawCalls());
  body.dataset.terrainTriangles = String(VV.terrainTriangles);
  body.dataset.robotTriangles = String(VV.robotTriangles || 0);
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
  window.setTimeout(plots.buildAll, 0);
}(window.VV));
