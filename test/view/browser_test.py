#!/usr/bin/env python3
"""Browser tests of vertebra-view pages in real headless chromium (Debian package).

  browser_test.py default  BIN_DIR SRC_DIR   the default plan (articulated bound, 1 kHz joints)
  browser_test.py terrains BIN_DIR SRC_DIR   every config/problems/terrain_*.yaml and a rigid plan

What the page reports through <body data-*> is checked against the plan's own
files (plan.json, joints.csv, dense.csv, the robot's URDF); screenshots are
decoded and compared pixel by pixel. Exit 0 when every check passes.
"""
import concurrent.futures
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))


class Checks:
    def __init__(self):
        self.count = 0
        self.failures = []

    def check(self, ok, what):
        self.count += 1
        if not ok:
            self.failures.append(what)
            print('FAIL: ' + what, file=sys.stderr)
        return ok

    def finish(self):
        print('%d checks, %d failures' % (self.count, len(self.failures)))
        return 1 if self.failures else 0


def run(argv, ok_codes=(0,)):
    t0 = time.time()
    p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=600)
    if p.returncode not in ok_codes:
        raise RuntimeError('%s: exit %d\n%s%s' % (' '.join(argv), p.returncode, p.stdout, p.stderr))
    return p, time.time() - t0


def urdf_links_with_visual(src, robot):
    role = os.path.join(src, 'config', 'robots', robot + '.yaml')
    urdf = None
    with open(role) as f:
        for line in f:
            if line.startswith('urdf:'):
                urdf = line.split(':', 1)[1].split('#')[0].strip()
    root = ET.parse(os.path.join(src, 'config', 'robots', urdf)).getroot()
    return sum(1 for link in root.findall('link') if link.find('visual') is not None)


def urdf_position_limited_joints(src, robot):
    """Names of the URDF's joints with a position range (not continuous, lower < upper)."""
    role = os.path.join(src, 'config', 'robots', robot + '.yaml')
    with open(role) as f:
        urdf = [l.split(':', 1)[1].split('#')[0].strip() for l in f if l.startswith('urdf:')][0]
    out = set()
    for j in ET.parse(os.path.join(src, 'config', 'robots', urdf)).getroot().findall('joint'):
        lim = j.find('limit')
        if j.get('type') in ('revolute', 'prismatic') and lim is not None and \
                float(lim.get('lower', 0)) < float(lim.get('upper', 0)):
            out.add(j.get('name'))
    return out


def csv_header(path):
    with open(path) as f:
        return next(csv.reader(f))


def check_page(b, c, name, results, src, html):
    """Checks common to every page; returns the attributes."""
    b.open(html, 'follow=0')
    a = b.attributes()
    c.check(not b.console_errors, '%s: console errors: %s' % (name, b.console_errors))
    c.check(a.get('errors') == '0', '%s: page recorded errors: %s' % (name, a.get('errorList')))
    with open(os.path.join(results, 'plan.json')) as f:
        plan = json.load(f)
    T = plan['layout']['duration']
    c.check(abs(float(a.get('duration', 'nan')) - T) < 1e-9, '%s: duration %s != plan %s' % (name, a.get('duration'), T))
    want_links = urdf_links_with_visual(src, plan['robot']['id'])
    c.check(a.get('links') == str(want_links), '%s: links drawn %s, URDF has %d links with a visual' % (
        name, a.get('links'), want_links))
    want_frames = math.ceil(T * 50 - 1e-9) + 1
    c.check(a.get('frames') == str(want_frames), '%s: frames %s, expected %d (50 Hz over %g s)' % (
        name, a.get('frames'), want_frames, T))
    names = json.loads(a.get('seriesNames', '{}'))
    torso = plan['robot']['torso_joint_names']
    c.check(names.get('torso') == torso, '%s: torso series %s, plan.json has %s' % (name, names.get('torso'), torso))
    for plot in ('base_position', 'base_euler'):
        c.check(len(names.get(plot, [])) == 3, '%s: %s has %s series' % (name, plot, names.get(plot)))
    for plot in ('normal_force', 'friction_margin', 'gait'):
        c.check(names.get(plot) == ['LF', 'RF', 'LH', 'RH'], '%s: %s series %s' % (name, plot, names.get(plot)))
    dense_path = os.path.join(results, 'dense.csv')
    if os.path.exists(dense_path):
        fams = [h for h in csv_header(dense_path) if h != 't']
        got = [s.split(' [')[0] for s in names.get('dense', [])]
        c.check(got == fams, '%s: dense series %s, dense.csv has %s' % (name, got, fams))
        c.check(a.get('dense') == 'available', '%s: data-dense %s' % (name, a.get('dense')))
    else:
        c.check(a.get('dense') == 'absent' and names.get('dense') == [], '%s: dense without dense.csv' % name)
        note = b.evaluate('document.getElementById("plot-dense").textContent')
        c.check('dense check not available' in note, '%s: dense panel says %r' % (name, note))
    lines = json.loads(a.get('limitLines', '{}'))
    bounded = urdf_position_limited_joints(src, plan['robot']['id'])
    for foot in ('LF', 'RF', 'LH', 'RH'):
        # Position limits (2 per joint that has them: not continuous joints), rate and
        # effort limits (+-, 2 per joint) from the URDF.
        for kind in ('q_', 'qd_', 'tau_'):
            joints = names.get(kind + foot, [])
            want = 2 * (sum(1 for j in joints if j in bounded) if kind == 'q_' else len(joints))
            c.check(lines.get(kind + foot) == want, '%s: %s%s limit lines %s, expected %d' % (
                name, kind, foot, lines.get(kind + foot), want))
    n_series = sum(len(v) for v in names.values())
    c.check(a.get('series') == str(n_series), '%s: data-series %s, names give %d' % (name, a.get('series'), n_series))
    n_plots = sum(1 for v in names.values() if v)
    c.check(a.get('plots') == str(n_plots), '%s: data-plots %s, %d plots with series' % (name, a.get('plots'), n_plots))
    c.check(float(a.get('loadMs', 'nan')) > 0, '%s: no load time' % name)
    status = b.evaluate('document.getElementById("report-table").textContent')
    with open(os.path.join(results, 'report.json')) as f:
        report = json.load(f)
    c.check(report['status'] in status, '%s: report table lacks status %s' % (name, report['status']))
    return a, plan, names


def test_default(bin_dir, src):
    import importlib.util
    spec = importlib.util.spec_from_file_location(
        'vvb', os.path.join(src, 'tools', 'view', 'vertebra-view-browser.py'))
    vvb = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(vvb)
    c = Checks()
    work = tempfile.mkdtemp(prefix='view_default.')
    res = os.path.join(work, 'results')
    _, solve_s = run([os.path.join(bin_dir, 'vertebra-solve'), '--out', res], ok_codes=(0, 3, 4))
    # Exit 3: beyond some joint limit (files written all the same).
    run([os.path.join(bin_dir, 'vertebra-ik'), '--plan', os.path.join(res, 'plan.json'), '--rate', '1000',
         '--out', os.path.join(res, 'joints.csv'), '--quiet'], ok_codes=(0, 3))
    p, gen_s = run([os.path.join(bin_dir, 'vertebra-view'), res])
    print('solve %.1f s, view generation %.2f s: %s' % (solve_s, gen_s, p.stdout.splitlines()[0]))
    html = os.path.join(res, 'view.html')
    with vvb.Browser(width=1400, height=1000) as b:
        a, plan, names = check_page(b, c, 'default', res, src, html)
        T = plan['layout']['duration']
        with open(os.path.join(res, 'joints.summary.json')) as f:
            torso = set(json.load(f)['torso_joints'])
        legs = [h[4:] for h in csv_header(os.path.join(res, 'joints.csv')) if h.startswith('tau_') and h[4:] not in torso]
        got = sum((names.get('q_' + f, []) for f in ('LF', 'RF', 'LH', 'RH')), [])
        c.check(got == legs, 'leg joint series %s, joints.csv has %s' % (got, legs))
        for kind in ('qd_', 'tau_'):
            got2 = sum((names.get(kind + f, []) for f in ('LF', 'RF', 'LH', 'RH')), [])
            c.check(got2 == legs, '%s series %s' % (kind, got2))

        # Render cost (software WebGL pays per draw call and per triangle): the robot is one
        # skinned mesh, the arrows another, flat ground a few merged rectangles.
        c.check(0 < int(a.get('drawCalls', '0')) <= 8, 'draw calls per frame: %s (robot, terrain, arrows, '
                'footholds, CoM path and marker: at most 8)' % a.get('drawCalls'))
        c.check(0 < int(a.get('terrainTriangles', '0')) <= 200, 'flat terrain drawn with %s triangles' %
                a.get('terrainTriangles'))

        # Screenshots of the 3-D view at t = 0 and t = 1.5 s (camera fixed: follow off).
        b.set_time(0.0)
        s0 = b.screenshot(os.path.join(work, 't0.png'), '#scene', 0.5)
        colours, coverage = vvb.png_stats(s0)
        c.check(colours > 50 and coverage > 0.2, 'screenshot at t=0 looks blank (%d colours, %.2f differ)' % (
            colours, coverage))
        b.set_time(1.5)
        s1 = b.screenshot(os.path.join(work, 't15.png'), '#scene', 0.5)
        diff = vvb.png_difference(s0, s1)
        c.check(diff > 0.005, 'screenshots at t=0 and 1.5 s differ in only %.4f of pixels' % diff)
        b.set_time(0.0)
        again = b.screenshot(None, '#scene', 0.5)
        c.check(vvb.png_difference(s0, again) < 0.002, 'the view at t=0 is not reproducible')
        c.check(b.attributes().get('time') == '0.0000', 'data-time after setTime(0)')

        # The slider moves the plot cursors.
        def slide(v):
            b.evaluate('(function(){var s=document.getElementById("slider");s.value=%r;'
                       's.dispatchEvent(new Event("input"));})()' % str(v))
            b.evaluate('window.vertebraView.rendered()')
            at = b.attributes()
            return float(at.get('time', 'nan')), float(at.get('cursorX', 'nan'))
        t_a, x_a = slide(0.2 * T)
        t_b, x_b = slide(0.8 * T)
        c.check(abs(t_a - 0.2 * T) < 2e-3 and abs(t_b - 0.8 * T) < 2e-3, 'slider times %g %g' % (t_a, t_b))
        c.check(x_b - x_a > 100, 'plot cursor moved %.1f px for 60%% of the plan' % (x_b - x_a))
        cursors = b.evaluate('Array.from(document.querySelectorAll(".cursor")).map(function(e){'
                             'return e.getBoundingClientRect().left;})')
        c.check(len(cursors) == int(a['plots']), '%d cursors for %s plots' % (len(cursors), a['plots']))
        # A time link in the report moves the slider.
        link_t = b.evaluate('(function(){var l=document.querySelector("a.time");if(!l)return null;'
                            'l.click();return parseFloat(l.getAttribute("data-t"));})()')
        b.evaluate('window.vertebraView.rendered()')
        if c.check(link_t is not None, 'the report has no time link'):
            c.check(abs(float(b.attributes()['time']) - link_t) < 1e-3, 'time link did not set the time')
        # #t= in the URL sets the time; playback reports a frame rate.
        b.open(html, 't=1.5&follow=0')
        c.check(b.attributes().get('time') == '1.5000', 'hash #t=1.5 gave t=%s' % b.attributes().get('time'))
        b.evaluate('window.vertebraView.setTime(0); window.vertebraView.play()')
        time.sleep(1.6)
        at = b.attributes()
        c.check(float(at.get('fps', '0')) > 0 and float(at.get('time')) > 0.5,
                'playback: fps %s, t %s' % (at.get('fps'), at.get('time')))
        print('page: load %s ms, playback %s frames/s (%s ms work per frame) in headless chromium' % (
            a.get('loadMs'), at.get('fps'), at.get('frameWorkMs')))
        c.check(not b.console_errors, 'console errors after playback: %s' % b.console_errors)

        # The dense-check plot: a dense.csv and a report.json "dense" block in the
        # solver's format (one column per family, tolerance per family).
        dres = os.path.join(work, 'dense')
        shutil.copytree(res, dres)
        os.remove(os.path.join(dres, 'view.html'))
        with open(os.path.join(res, 'trajectory.csv')) as f:
            rows = list(csv.reader(f))
        ts = [float(r[rows[0].index('t')]) for r in rows[1:]]
        with open(os.path.join(dres, 'dense.csv'), 'w') as f:
            f.write('t,dynamics,friction\n')
            for t in ts:
                f.write('%r,%r,%r\n' % (t, 1e-4 * (1 + math.sin(t)), 0.02 * abs(math.sin(3 * t))))
        with open(os.path.join(dres, 'report.json')) as f:
            report = json.load(f)
        report['dense'] = {'dynamics': {'tolerance': 1e-4, 'max': 2e-4, 'rms': 1e-4, 'unit': 'm/s^2 | rad/s^2'},
                           'friction': {'tolerance': 0.01, 'max': 0.05, 'rms': 0.01, 'unit': 'N'}}
        with open(os.path.join(dres, 'report.json'), 'w') as f:
            json.dump(report, f)
        run([os.path.join(bin_dir, 'vertebra-view'), dres, '--quiet'])
        a2, _, names2 = check_page(b, c, 'dense', dres, src, os.path.join(dres, 'view.html'))
        c.check(names2['dense'] == ['dynamics [m/s^2 | rad/s^2]', 'friction [N]'], 'dense series %s' % names2['dense'])
        lines = json.loads(a2.get('limitLines', '{}'))
        c.check(lines.get('dense') == 2, 'dense tolerance lines: %s' % lines.get('dense'))
        table = b.evaluate('document.getElementById("report-table").textContent')
        c.check('worst family densely' in table and 'friction 0.05 N' in table,
                'report lacks the dense worst family (friction, 5x its tolerance): %r' % table)
    if not c.failures:
        shutil.rmtree(work, ignore_errors=True)
    else:
        print('kept ' + work)
    return c.finish()


# One robot per mesh format: anymal_c (COLLADA, package://), solo12 (STL, package://),
# mini_cheetah (OBJ, names relative to the URDF).
MESH_ROBOTS = ('anymal_c', 'solo12', 'mini_cheetah')


def urdf_visual_meshes(src, robot):
    """[(link, mesh filename)] for every <visual> whose geometry is a mesh."""
    role = os.path.join(src, 'config', 'robots', robot + '.yaml')
    with open(role) as f:
        urdf = [l.split(':', 1)[1].split('#')[0].strip() for l in f if l.startswith('urdf:')][0]
    root = ET.parse(os.path.join(src, 'config', 'robots', urdf)).getroot()
    out = []
    for link in root.findall('link'):
        for vis in link.findall('visual'):
            m = vis.find('geometry/mesh')
            if m is not None:
                out.append((link.get('name'), m.get('filename')))
    return out


# A box of size (sx, sy, sz) [m] centred at the origin: 8 corners, 12 triangles
# (counter-clockwise seen from outside).
BOX_FACES = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
             (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)]


def box_corners(sx, sy, sz):
    return [(x * sx / 2, y * sy / 2, z * sz / 2) for z in (-1, 1) for (x, y) in ((-1, -1), (1, -1), (1, 1), (-1, 1))]


def write_mesh(path, size, ascii_stl=False):
    """A box mesh file in the format of path's extension; returns its triangle count."""
    import struct
    os.makedirs(os.path.dirname(path), exist_ok=True)
    v = box_corners(*size)
    ext = os.path.splitext(path)[1].lower()
    if ext == '.stl' and ascii_stl:
        with open(path, 'w') as f:
            f.write('solid box\n')
            for a, b_, c_ in BOX_FACES:
                f.write(' facet normal 0 0 0\n  outer loop\n')
                for k in (a, b_, c_):
                    f.write('   vertex %r %r %r\n' % v[k])
                f.write('  endloop\n endfacet\n')
            f.write('endsolid box\n')
        return 12
    if ext == '.stl':
        with open(path, 'wb') as f:
            f.write(b'vertebra test box'.ljust(80, b' ') + struct.pack('<I', 12))
            for a, b_, c_ in BOX_FACES:
                f.write(struct.pack('<12fH', 0, 0, 0, *v[a], *v[b_], *v[c_], 0))
        return 12
    if ext == '.obj':
        # Quads: the loader splits each face into two triangles.
        with open(path, 'w') as f:
            f.write('o box\n' + ''.join('v %r %r %r\n' % p for p in v))
            for q in ((1, 4, 3, 2), (5, 6, 7, 8), (1, 2, 6, 5), (2, 3, 7, 6), (3, 4, 8, 7), (4, 1, 5, 8)):
                f.write('f %d %d %d %d\n' % q)
        return 12
    if ext == '.dae':
        floats = ' '.join('%r %r %r' % p for p in v)
        idx = ' '.join('%d %d %d' % t for t in BOX_FACES)
        with open(path, 'w') as f:
            f.write('<?xml version="1.0" encoding="utf-8"?>\n'
                    '<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">\n'
                    '<asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>\n'
                    '<library_effects><effect id="e"><profile_COMMON><technique sid="common"><lambert>'
                    '<diffuse><color sid="diffuse">0.8 0.35 0.2 1</color></diffuse></lambert></technique>'
                    '</profile_COMMON></effect></library_effects>\n'
                    '<library_materials><material id="m"><instance_effect url="#e"/></material></library_materials>\n'
                    '<library_geometries><geometry id="g"><mesh>\n'
                    '<source id="g-p"><float_array id="g-pa" count="24">%s</float_array><technique_common>'
                    '<accessor source="#g-pa" count="8" stride="3"><param name="X" type="float"/>'
                    '<param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>'
                    '</source>\n<vertices id="g-v"><input semantic="POSITION" source="#g-p"/></vertices>\n'
                    '<triangles material="mat" count="12"><input semantic="VERTEX" source="#g-v" offset="0"/>'
                    '<p>%s</p></triangles>\n</mesh></geometry></library_geometries>\n'
                    '<library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g">'
                    '<bind_material><technique_common><instance_material symbol="mat" target="#m"/>'
                    '</technique_common></bind_material></instance_geometry></node></visual_scene>'
                    '</library_visual_scenes>\n<scene><instance_visual_scene url="#s"/></scene>\n</COLLADA>\n'
                    % (floats, idx))
        return 12
    raise ValueError(path)


def mesh_target(mesh_dir, filename):
    """Where --mesh-path mesh_dir makes the viewer find `filename` (package://PKG/REST -> PKG/REST)."""
    if filename.startswith('package://'):
        return os.path.join(mesh_dir, filename[len('package://'):])
    return os.path.join(mesh_dir, filename)


def check_meshes(b, c, vvb, bin_dir, src, res, robot, a_fallback, shot_fallback):
    """The page of a robot with URDF meshes: fallbacks named without files; with mesh files
    (boxes written here) found through --mesh-path, every mesh drawn and its triangles counted;
    one file removed, that link named as fallen back; past --mesh-max-mb, all fall back."""
    name = robot + '_meshes'
    visuals = urdf_visual_meshes(src, robot)
    links = sorted(set(l for l, _ in visuals))
    fb = json.loads(a_fallback.get('meshFallbacks', '[]'))
    c.check(a_fallback.get('meshes') == '0' and len(fb) == len(visuals),
            '%s without mesh files: %s meshes, %d fallbacks for %d mesh visuals' % (
                name, a_fallback.get('meshes'), len(fb), len(visuals)))
    legend = b.evaluate('document.getElementById("legend").textContent')
    c.check('file not found' in legend and links[0] in legend, '%s: legend does not name the fallbacks: %r' % (
        name, legend[:300]))
    mesh_dir = os.path.join(res, 'mesh_files')
    triangles, files = 0, {}
    for k, (link, fname) in enumerate(visuals):
        path = mesh_target(mesh_dir, fname)
        if path not in files:
            files[path] = write_mesh(path, (0.06 + 0.01 * (k % 5), 0.05, 0.04), ascii_stl=(k == 0))
        triangles += files[path]
    html = os.path.join(res, 'view_meshes.html')
    p, gen_s = run([os.path.join(bin_dir, 'vertebra-view'), res, '--mesh-path', mesh_dir, '--out', html])
    c.check('meshes: %d files inlined' % len(files) in p.stdout, '%s: vertebra-view output: %s' % (name, p.stdout))
    b.open(html, 'follow=0')
    a = b.attributes()
    c.check(not b.console_errors and a.get('errors') == '0', '%s with meshes: errors %s %s' % (
        name, b.console_errors, a.get('errorList')))
    c.check(a.get('meshes') == str(len(visuals)), '%s: %s meshes drawn, URDF has %d mesh visuals' % (
        name, a.get('meshes'), len(visuals)))
    c.check(a.get('meshTriangles') == str(triangles), '%s: %s mesh triangles, the files have %d' % (
        name, a.get('meshTriangles'), triangles))
    c.check(json.loads(a.get('meshFallbacks', '[]')) == [], '%s: fallbacks with every file present: %s' % (
        name, a.get('meshFallbacks')))
    shot = b.screenshot(None, '#scene', 0.5)
    c.check(vvb.png_difference(shot_fallback, shot) > 0.002, '%s: meshes look like the fallbacks' % name)
    # One file gone: only the links using it fall back, named in the legend.
    gone = sorted(files)[0]
    os.remove(gone)
    users = [l for l, f in visuals if mesh_target(mesh_dir, f) == gone]
    run([os.path.join(bin_dir, 'vertebra-view'), res, '--mesh-path', mesh_dir, '--out', html, '--quiet'])
    b.open(html, 'follow=0')
    a = b.attributes()
    fb = json.loads(a.get('meshFallbacks', '[]'))
    c.check(len(fb) == len(users) and all(any(u in f for f in fb) for u in users) and
            a.get('meshes') == str(len(visuals) - len(users)),
            '%s: %s removed, fallbacks %s (users %s)' % (name, gone, fb, users))
    # Past the size cap every mesh falls back, and says why.
    run([os.path.join(bin_dir, 'vertebra-view'), res, '--mesh-path', mesh_dir, '--out', html, '--quiet',
         '--mesh-max-mb', '0.0001'])
    b.open(html, 'follow=0')
    a = b.attributes()
    fb = json.loads(a.get('meshFallbacks', '[]'))
    c.check(a.get('meshes') == '0' and len(fb) == len(visuals) and
            sum('mesh cap' in f for f in fb) == len(visuals) - len(users),
            '%s: past the cap: %s meshes, fallbacks %s' % (name, a.get('meshes'), fb[:3]))
    print('%-22s meshes: %d files, %d triangles, generation %.2f s' % (name, len(files), triangles, gen_s))


def test_terrains(bin_dir, src):
    import importlib.util
    spec = importlib.util.spec_from_file_location(
        'vvb', os.path.join(src, 'tools', 'view', 'vertebra-view-browser.py'))
    vvb = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(vvb)
    c = Checks()
    work = tempfile.mkdtemp(prefix='view_terrains.')
    problems = os.path.join(src, 'config', 'problems')
    cases = []
    for f in sorted(os.listdir(problems)):
        if f.startswith('terrain_') and f.endswith('.yaml'):
            # Short horizons keep the test fast; the terrain is drawn whatever the distance.
            cases.append((f[:-5], ['--config', os.path.join(problems, f), '--duration', '1.2',
                                   '--distance', '0.5']))
    cases.append(('rigid_trot', ['--rigid', '--gait', 'trot', '--duration', '1.0', '--distance', '0.4']))
    cases.append(('articulated_trot', ['--gait', 'trot', '--duration', '1.0', '--distance', '0.4']))
    # Robots whose URDFs name mesh files (not shipped): first drawn from their fallbacks
    # (collision shape or bone line), then from mesh files written here (see check_meshes).
    for robot in MESH_ROBOTS:
        cases.append((robot + '_meshes', ['--robot', robot, '--gait', 'trot', '--duration', '1.0',
                                          '--distance', '0.3']))
    # Solve (and write view.html) two at a time, then check every page in one browser.
    def solve(case):
        name, flags = case
        run([os.path.join(bin_dir, 'vertebra-solve'), '--max-time', '60',
             '--out', os.path.join(work, name), '--view'] + flags, ok_codes=(0, 3, 4))
    t_solve = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        list(pool.map(solve, cases))
    print('%d solves with --view: %.1f s' % (len(cases), time.time() - t_solve))
    with vvb.Browser(width=1200, height=900) as b:
        for name, flags in cases:
            out = os.path.join(work, name)
            t0 = time.time()
            a, plan, names = check_page(b, c, name, out, src, os.path.join(out, 'view.html'))
            terrain = b.evaluate('JSON.parse(document.getElementById("vertebra-data").textContent).terrain.name')
            want = plan['problem']['terrain']['name']
            c.check(terrain == want, '%s: page terrain %s, plan %s' % (name, terrain, want))
            if name.startswith('rigid'):
                c.check(plan['robot']['rigid'] and names['torso'] == [], '%s: rigid torso plot' % name)
            s = b.screenshot(None, '#scene', 0.5)
            colours, coverage = vvb.png_stats(s)
            c.check(colours > 50, '%s: 3-D view looks blank (%d colours)' % (name, colours))
            print('%-22s page %4.1f s  links %s frames %s plots %s series %s' % (
                name, time.time() - t0, a['links'], a['frames'], a['plots'], a['series']))
            if name.endswith('_meshes'):
                check_meshes(b, c, vvb, bin_dir, src, out, plan['robot']['id'], a, s)
    if not c.failures:
        shutil.rmtree(work, ignore_errors=True)
    else:
        print('kept ' + work)
    return c.finish()


def main(argv):
    if len(argv) != 3 or argv[0] not in ('default', 'terrains'):
        sys.stderr.write(__doc__)
        return 2
    fn = test_default if argv[0] == 'default' else test_terrains
    return fn(os.path.abspath(argv[1]), os.path.abspath(argv[2]))


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
