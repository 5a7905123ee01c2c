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
    for foot in ('LF', 'RF', 'LH', 'RH'):
        # Position limits (2 per joint), rate and effort limits (+-, 2 per joint) from the URDF.
        for kind in ('q_', 'qd_', 'tau_'):
            c.check(lines.get(kind + foot) == 2 * len(names.get(kind + foot, [])), '%s: %s%s limit lines %s' % (
                name, kind, foot, lines.get(kind + foot)))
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
    # A robot whose URDF has meshes (not shipped): collision shapes and bone lines instead.
    cases.append(('anymal_c_meshes', ['--robot', 'anymal_c', '--gait', 'trot', '--duration', '1.0',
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
