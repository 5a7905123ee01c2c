/* vertebra-view, module 4 of 6 (plots): the Chart.js plots (built after the
 * page is shown, a few per frame) and their time cursors. Adds VV.plots.
 *
 * A cursor is a thin absolutely positioned <div> over its chart, moved by a
 * CSS transform: the charts themselves are never redrawn for a new time.
 * Only cursors of charts in or near the viewport are moved (an
 * IntersectionObserver keeps the list); the others catch up when they
 * scroll into view.
 */
/* global Chart */
(function (VV) {
  'use strict';

  var data = VV.data;
  var state = VV.state;
  var T = VV.T;
  var el = VV.el;

  var charts = [];
  var pending = [];
  var seriesNames = {};
  var limitLines = {};
  var nSeries = 0;
  var plotsEl = document.getElementById('plots');
  var groupTitles = { base: 'Base', torso: 'Torso', forces: 'Contacts', legs: 'Legs (joint space)',
    dense: 'Dense check' };
  var lastGroup = null;

  // Charts whose box is within 200 px of the viewport (all, without the observer).
  var observer = null;
  if (window.IntersectionObserver) {
    observer = new window.IntersectionObserver(function (entries) {
      entries.forEach(function (e) {
        var c = e.target.$chart;
        if (c) {
          c.$visible = e.isIntersecting;
          c.$cursorT = null;  // place it at once
          state.cursorsDirty = true;
        }
      });
    }, { rootMargin: '200px 0px' });
  }

  function cursorPlugin() {
    return {
      id: 'vertebraCursor',
      afterLayout: function (chart) {
        chart.$cursorDirty = true;
        chart.$cursorT = null;
        state.cursorsDirty = true;
      }
    };
  }

  function makeChart(plot, cv, cursor, chartBox) {
    var isGait = plot.id === 'gait';
    var many = plot.series.length > VV.SERIES_COLORS.length;
    var datasets = plot.series.map(function (s, i) {
      // Feet in their colours; more series than colours: evenly spaced hues, alternately dark.
      var color = isGait || plot.group === 'forces' ? VV.FOOT_COLORS[i]
        : many ? 'hsl(' + Math.round(360 * i / plot.series.length) + ', 70%, ' + (i % 2 ? 35 : 50) + '%)'
          : VV.SERIES_COLORS[i % VV.SERIES_COLORS.length];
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
        return VV.FOOT_NAMES[v] || '';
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
          legend: { display: !isGait, position: many ? 'right' : 'top', labels: { boxWidth: 12,
            filter: function (item, cd) {
              return !cd.datasets[item.datasetIndex].isLimit;
            } } },
          tooltip: { enabled: true }
        },
        onClick: function (evt, elements, c) {
          VV.setTime(c.scales.x.getValueForPixel(evt.x));
        }
      }
    });
    chart.$cursor = cursor;
    chart.$visible = !observer;
    chart.$cursorT = null;
    chartBox.$chart = chart;
    if (observer) {
      observer.observe(chartBox);
    }
    charts.push(chart);
  }

  // Each group is its own grid: two plots a row, the legs three (one leg a row:
  // angles, rates, torques), the dense check across the page.
  var groupEl = null;
  data.plots.forEach(function (plot) {
    if (plot.group !== lastGroup) {
      plotsEl.appendChild(el('h2', { 'class': 'group-title' }, groupTitles[plot.group] || plot.group));
      groupEl = el('div', { 'class': 'plot-group group-' + plot.group });
      plotsEl.appendChild(groupEl);
      lastGroup = plot.group;
    }
    var box = el('div', { 'class': 'plot', id: 'plot-' + plot.id });
    box.appendChild(el('h3', {}, plot.title));
    if (plot.note && plot.series.length > 0) {
      box.appendChild(el('div', { 'class': 'note' }, plot.note));
    }
    groupEl.appendChild(box);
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
    // Built after the page is shown, in page order (the first ones are on
    // screen), so the 3-D view is up at once.
    pending.push(function () {
      makeChart(plot, cv, cursor, chartBox);
    });
  });

  // Moves the cursors of the visible charts to t [s] (and every chart's, with all).
  function updateCursors(t, all) {
    state.cursorsDirty = false;
    for (var i = 0; i < charts.length; i++) {
      var c = charts[i];
      var area = c.chartArea;
      if (!area || (!all && !c.$visible) || c.$cursorT === t) {
        continue;
      }
      var x = c.scales.x.getPixelForValue(t);
      c.$cursor.style.transform = 'translateX(' + x.toFixed(1) + 'px)';
      c.$cursorT = t;
      if (c.$cursorDirty) {
        c.$cursor.style.top = area.top + 'px';
        c.$cursor.style.height = (area.bottom - area.top) + 'px';
        c.$cursorDirty = false;
      }
      if (i === 0) {
        VV.body.dataset.cursorX = x.toFixed(1);
      }
    }
  }

  // Builds the pending charts in slices of about 40 ms between frames, so
  // the page stays responsive; sets data-plots-ready when all are built.
  function buildAll() {
    var t0 = performance.now();
    while (pending.length && performance.now() - t0 < 40) {
      pending.shift()();
    }
    state.cursorsDirty = true;
    VV.body.dataset.plotsBuilt = String(charts.length);
    if (pending.length) {
      window.setTimeout(buildAll, 0);
    } else {
      VV.body.dataset.plotsReadyMs = performance.now().toFixed(1);
      VV.body.dataset.plotsReady = '1';
    }
  }

  VV.plots = {
    charts: charts,
    count: pending.length,
    nSeries: nSeries,
    seriesNames: seriesNames,
    limitLines: limitLines,
    updateCursors: updateCursors,
    buildAll: buildAll
  };
  VV.phases.plots = performance.now();
}(window.VV));
