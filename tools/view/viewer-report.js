/* vertebra-view, module 5 of 6 (report): the report at a glance (status,
 * solve time, iterations, worst families at the points and densely), the
 * joint-space flags of joints.summary.json with their times as links that
 * move the slider, the 3-D legend (including which links fell back from a
 * mesh, and why) and the footer.
 */
(function (VV) {
  'use strict';

  var data = VV.data;
  var T = VV.T;
  var fmt = VV.fmt;
  var el = VV.el;
  var timeLink = VV.timeLink;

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

    buildLegend();
    document.getElementById('footer').textContent = 'Results: ' + m.results_dir +
      '. Plot series keep exact samples (min and max per time bucket when thinned). ' +
      'Generated by vertebra-view.';
  }());

  // The 3-D legend: what each link is drawn from, the arrow scale, colours.
  function buildLegend() {
    var lg = data.visuals.legend;
    var ms = VV.meshes.stats;
    var legend = document.getElementById('legend');
    var parts = ['Robot: ' + data.visuals.linksDrawn + ' links (' + lg.box + ' boxes, ' + lg.cylinder +
      ' cylinders, ' + lg.sphere + ' spheres from the URDF visuals'];
    if (ms.built > 0) {
      parts.push(ms.built + ' meshes from ' + VV.meshes.files + ' files (' + ms.triangles + ' triangles)');
    }
    var fallbacks = (data.visuals.fallbacks || []).map(function (f) {
      return f.link + ' (' + f.file + ': ' + f.reason + ', drawn as ' + f.as + ')';
    }).concat(ms.failed.map(function (f) {
      return f + ', drawn as its fallback';
    }));
    if (fallbacks.length) {
      parts.push('meshes not drawn: ' + fallbacks.join(', '));
    }
    legend.appendChild(document.createTextNode(parts.join('; ') +
      '). Arrows: contact force on the robot, 0.1 m per ' +
      fmt(VV.scene3d.nPerDm) + ' N. Discs: footholds. Purple: CoM path. Terrain: ' + data.terrain.name +
      (data.terrain.note ? ' (' + data.terrain.note + ')' : '') + '.'));
    VV.FOOT_NAMES.forEach(function (f, i) {
      var sw = el('span', { 'class': 'swatch' });
      sw.style.background = VV.FOOT_COLORS[i];
      legend.appendChild(sw);
      legend.appendChild(document.createTextNode(f));
    });
    VV.body.dataset.meshes = String(ms.built);
    VV.body.dataset.meshTriangles = String(ms.triangles);
    VV.body.dataset.meshFallbacks = JSON.stringify(fallbacks);
  }

  // Any time link moves the slider.
  document.body.addEventListener('click', function (e) {
    var a = e.target.closest ? e.target.closest('a.time') : null;
    if (a) {
      e.preventDefault();
      VV.setTime(parseFloat(a.getAttribute('data-t')));
    }
  });
}(window.VV));
