#!/usr/bin/env python3
"""Drives Debian chromium headless for vertebra-view pages (Python 3 standard library only).

Talks the DevTools protocol over --remote-debugging-pipe (file descriptors 3 and 4,
NUL-terminated JSON messages), so no server, port or extra package is needed.

  vertebra-view-browser.py png VIEW.html OUT_DIR     plots and 3-D stills as PNG files
  vertebra-view-browser.py probe VIEW.html [--play [--rounds N]]
        load, report the page's data attributes and console errors as JSON; with --play, the
        playback frame rate and browser CPU time per frame, against a bare requestAnimationFrame
        page (the ceiling) in the same browser, alternating N times (default 3), medians

Also imported by the browser tests (test/view/), which use Browser and read_png.
Exit codes: 0 done; 1 chromium missing or the page failed (console errors, not ready).
"""
import base64
import fcntl
import select
import json
import os
import shutil
import struct
import sys
import tempfile
import time
import zlib

CHROMIUM_FLAGS = [
    '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--hide-scrollbars',
    '--mute-audio', '--disable-extensions',
]


class BrowserError(Exception):
    pass


def find_chromium():
    for name in (os.environ.get('VERTEBRA_CHROMIUM'), 'chromium', 'chromium-browser'):
        if name:
            path = shutil.which(name)
            if path:
                return path
    raise BrowserError('chromium not found (apt-get install chromium, or tools/install-deps.sh)')


class Browser:
    """One headless chromium with one page, driven over the DevTools pipe."""

    def __init__(self, width=1400, height=1000, log_path=None):
        exe = find_chromium()
        self.profile = tempfile.mkdtemp(prefix='vertebra-chromium-')
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()
        # Move the child's ends above 10 so dup2 onto 3 and 4 cannot clobber them.
        child_r = fcntl.fcntl(to_browser_r, fcntl.F_DUPFD, 10)
        child_w = fcntl.fcntl(from_browser_w, fcntl.F_DUPFD, 10)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self.log_path = log_path or os.path.join(self.profile, 'chromium.log')
        actions = [
            (os.POSIX_SPAWN_DUP2, child_r, 3),
            (os.POSIX_SPAWN_DUP2, child_w, 4),
            (os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
            (os.POSIX_SPAWN_OPEN, 2, self.log_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644),
        ]
        argv = [exe] + CHROMIUM_FLAGS + [
            '--remote-debugging-pipe', '--user-data-dir=' + self.profile,
            '--window-size=%d,%d' % (width, height), 'about:blank']
        self.pid = os.posix_spawn(exe, argv, os.environ, file_actions=actions)
        os.close(child_r)
        os.close(child_w)
        self._buffer = b''
        self._next_id = 0
        self.events = []
        self.console_errors = []
        self.width, self.height = width, height
        self.session = None
        try:
            target = self.call('Target.createTarget', {'url': 'about:blank'})['targetId']
            self.session = self.call('Target.attachToTarget',
                                     {'targetId': target, 'flatten': True})['sessionId']
            for method in ('Page.enable', 'Runtime.enable', 'Log.enable'):
                self.call(method, session=True)
            self.call('Emulation.setDeviceMetricsOverride',
                      {'width': width, 'height': height, 'deviceScaleFactor': 1, 'mobile': False},
                      session=True)
        except Exception:
            self.close()
            raise

    # -- protocol
    def _read_message(self, deadline):
        while b'\0' not in self._buffer:
            if time.time() > deadline:
                raise BrowserError('chromium did not answer in time (log: %s)' % self.log_path)
            ready, _, _ = select.select([self._from_browser], [], [], 0.5)
            if ready:
                chunk = os.read(self._from_browser, 1 << 20)
                if not chunk:
                    raise BrowserError('chromium exited (log: %s)' % self.log_path)
                self._buffer += chunk
        msg, self._buffer = self._buffer.split(b'\0', 1)
        return json.loads(msg)

    def _note_event(self, msg):
        method = msg.get('method', '')
        params = msg.get('params', {})
        if method == 'Runtime.consoleAPICalled' and params.get('type') in ('error', 'assert'):
            text = ' '.join(str(a.get('value', a.get('description', ''))) for a in params.get('args', []))
            self.console_errors.append('console.' + params['type'] + ': ' + text)
        elif method == 'Runtime.exceptionThrown':
            d = params.get('exceptionDetails', {})
            text = d.get('exception', {}).get('description') or d.get('text', '')
            self.console_errors.append('exception: ' + text)
        elif method == 'Log.entryAdded' and params.get('entry', {}).get('level') == 'error':
            e = params['entry']
            self.console_errors.append('log: ' + e.get('text', '') + ' ' + e.get('url', ''))
        self.events.append(method)

    def call(self, method, params=None, session=False, timeout=60.0):
        self._next_id += 1
        msg = {'id': self._next_id, 'method': method, 'params': params or {}}
        if session:
            msg['sessionId'] = self.session
        os.write(self._to_browser, json.dumps(msg).encode() + b'\0')
        deadline = time.time() + timeout
        while True:
            reply = self._read_message(deadline)
            if reply.get('id') == self._next_id:
                if 'error' in reply:
                    raise BrowserError('%s: %s' % (method, reply['error'].get('message')))
                return reply.get('result', {})
            self._note_event(reply)

    def evaluate(self, expression, timeout=60.0):
        r = self.call('Runtime.evaluate', {'expression': expression, 'returnByValue': True,
                                           'awaitPromise': True}, session=True, timeout=timeout)
        if 'exceptionDetails' in r:
            raise BrowserError('evaluate %r: %s' % (expression, r['exceptionDetails'].get('text')))
        return r.get('result', {}).get('value')

    # -- page
    def open(self, path, hash_part='', timeout=60.0, plots=True):
        """Loads a file and waits for <body data-ready="1"> (and, with plots, for every plot
        built: data-plots-ready="1"); returns the wall time [s]."""
        url = 'file://' + os.path.abspath(path) + (('#' + hash_part) if hash_part else '')
        # Through about:blank, so a new hash on the same file still loads it afresh.
        self.call('Page.navigate', {'url': 'about:blank'}, session=True)
        self.console_errors = []
        t0 = time.time()
        self.call('Page.navigate', {'url': url}, session=True)
        deadline = t0 + timeout
        while time.time() < deadline:
            state = self.evaluate('document.body ? [document.readyState, document.body.dataset.ready, '
                                  'document.body.dataset.errors, document.body.dataset.plotsReady] : null')
            if state and state[1] == '1' and (not plots or state[3] == '1'):
                return time.time() - t0
            if state and state[0] == 'complete' and state[2] not in (None, '0'):
                break
            time.sleep(0.05)
        raise BrowserError('%s: page not ready (errors: %s; console: %s)' % (
            path, self.attributes().get('errorList'), self.console_errors))

    def attributes(self):
        return self.evaluate('Object.assign({}, document.body ? document.body.dataset : {})') or {}

    def rect(self, selector):
        return self.evaluate('(function(){var r=document.querySelector(%s).getBoundingClientRect();'
                             'return {x:r.left+window.scrollX,y:r.top+window.scrollY,'
                             'width:r.width,height:r.height};})()' % json.dumps(selector))

    def screenshot(self, path=None, selector=None, scale=1.0):
        """PNG bytes of the page (or of one element, at `scale`); also written to path if given."""
        params = {'format': 'png', 'captureBeyondViewport': True}
        if selector:
            r = self.rect(selector)
            params['clip'] = {'x': r['x'], 'y': r['y'], 'width': max(1, r['width']),
                              'height': max(1, r['height']), 'scale': scale}
        png = base64.b64decode(self.call('Page.captureScreenshot', params, session=True)['data'])
        if path:
            with open(path, 'wb') as f:
                f.write(png)
        return png

    def set_time(self, t):
        self.evaluate('window.vertebraView.setTime(%r); window.vertebraView.rendered()' % float(t))

    def close(self):
        try:
            if self.session is not None:
                self.call('Browser.close', timeout=5)
        except Exception:
            pass
        try:
            for _ in range(50):
                pid, _ = os.waitpid(self.pid, os.WNOHANG)
                if pid:
                    break
                time.sleep(0.1)
            else:
                os.kill(self.pid, 9)
                os.waitpid(self.pid, 0)
        except ChildProcessError:
            pass
        for fd in (self._to_browser, self._from_browser):
            try:
                os.close(fd)
            except OSError:
                pass
        shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def read_png(png):
    """Decodes an 8-bit RGB/RGBA non-interlaced PNG (what chromium writes) -> (w, h, channels, rows)."""
    if png[:8] != b'\x89PNG\r\n\x1a\n':
        raise ValueError('not a PNG')
    pos, idat, w, h, ctype = 8, b'', 0, 0, 0
    while pos < len(png):
        length, kind = struct.unpack('>I4s', png[pos:pos + 8])
        chunk = png[pos + 8:pos + 8 + length]
        if kind == b'IHDR':
            w, h, depth, ctype, _, _, interlace = struct.unpack('>IIBBBBB', chunk)
            if depth != 8 or ctype not in (2, 6) or interlace:
                raise ValueError('unsupported PNG (depth %d, colour type %d)' % (depth, ctype))
        elif kind == b'IDAT':
            idat += chunk
        pos += 12 + length
    ch = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = w * ch
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - ch] if i >= ch else 0
            b = prev[i]
            c = prev[i - ch] if i >= ch else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + ((a + b) >> 1)) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, ch, rows


def png_stats(png):
    """(distinct colours among sampled pixels, fraction of pixels unlike the corner pixel)."""
    w, h, ch, rows = read_png(png)
    corner = rows[0][0:3]
    colours, differ, total = set(), 0, 0
    for y in range(0, h, 3):
        r = rows[y]
        for x in range(0, w, 3):
            px = r[x * ch:x * ch + 3]
            colours.add(px)
            differ += px != corner
            total += 1
    return len(colours), differ / max(total, 1)


def png_difference(a, b):
    """Fraction of sampled pixels that differ between two PNGs of the same size."""
    wa, ha, cha, ra = read_png(a)
    wb, hb, chb, rb = read_png(b)
    if (wa, ha) != (wb, hb):
        return 1.0
    differ, total = 0, 0
    for y in range(0, ha, 2):
        for x in range(0, wa, 2):
            differ += ra[y][x * cha:x * cha + 3] != rb[y][x * chb:x * chb + 3]
            total += 1
    return differ / max(total, 1)


def switch_times(page_data, limit=16):
    """Contact switch times (sorted, unique), thinned evenly to at most `limit`."""
    ts = set()
    for foot in page_data['schedule']:
        for t0, t1 in foot['stances']:
            ts.add(round(t0, 4))
            ts.add(round(t1, 4))
    ts = sorted(ts) or [0.0]
    if len(ts) > limit:
        ts = [ts[round(i * (len(ts) - 1) / (limit - 1))] for i in range(limit)]
    return ts


def command_png(html, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    written = []
    with Browser(width=1400, height=1000) as b:
        b.open(html, 'follow=1')
        if b.console_errors:
            raise BrowserError('console errors: %s' % b.console_errors)
        data = b.evaluate('JSON.parse(document.getElementById("vertebra-data").textContent)')
        ids = b.evaluate('Array.from(document.querySelectorAll(".plot")).map(function(e){return e.id;})')
        b.set_time(0.0)
        for pid in ids:
            path = os.path.join(out_dir, pid.replace('plot-', 'plot_') + '.png')
            b.screenshot(path, '#' + pid)
            written.append(path)
        for k, t in enumerate(switch_times(data)):
            b.set_time(t)
            path = os.path.join(out_dir, 'still_%02d_t%.3f.png' % (k, t))
            b.screenshot(path, '#scene-panel')
            written.append(path)
        b.set_time(0.0)
        path = os.path.join(out_dir, 'page.png')
        b.screenshot(path)
        written.append(path)
    for p in written:
        print(p)
    return 0


BARE_RAF_PAGE = """<!DOCTYPE html><html><body data-ready="1" data-plots-ready="1"><script>
function spin() { window.requestAnimationFrame(spin); }
window.requestAnimationFrame(spin);
</script></body></html>"""


def process_tree_cpu_ms(root):
    """CPU time [ms] used so far by process `root` and all its descendants (Linux /proc)."""
    parent, cpu = {}, {}
    tick = os.sysconf('SC_CLK_TCK')
    for name in os.listdir('/proc'):
        if not name.isdigit():
            continue
        try:
            with open('/proc/%s/stat' % name) as f:
                fields = f.read().rsplit(')', 1)[1].split()
        except OSError:
            continue
        parent[int(name)] = int(fields[1])
        cpu[int(name)] = (int(fields[11]) + int(fields[12])) * 1000.0 / tick
    total, todo = cpu.get(root, 0.0), [root]
    while todo:
        p = todo.pop()
        for child, par in parent.items():
            if par == p:
                total += cpu.get(child, 0.0)
                todo.append(child)
    return total


def measure_frames(b, seconds):
    """(frames per second from requestAnimationFrame, browser CPU time per frame [ms]) over `seconds`."""
    c0 = process_tree_cpu_ms(b.pid)
    fps, frames = b.evaluate(
        'new Promise(function (done) { var n = 0, t0 = null; function f(now) { if (t0 === null) t0 = now; n++;'
        ' if (now - t0 < %d) window.requestAnimationFrame(f); else done([1000 * (n - 1) / (now - t0), n - 1]); }'
        ' window.requestAnimationFrame(f); })' % int(seconds * 1000), timeout=seconds + 60)
    c1 = process_tree_cpu_ms(b.pid)
    return round(fps, 1), round((c1 - c0) / max(frames, 1), 2)


def median(values):
    v = sorted(values)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def command_probe(html, play, rounds=3, seconds=3.0):
    """Loads the page; with play, measures playback against a bare requestAnimationFrame page
    (the ceiling: what the same browser, display and machine give a page that draws nothing),
    alternating the two `rounds` times, `seconds` each, and reports medians and their ratio."""
    with Browser() as b:
        wall = b.open(html)
        result = {'wall_load_s': round(wall, 3)}
        result['attributes'] = b.attributes()
        errors = list(b.console_errors)
        if play:
            bare = os.path.join(b.profile, 'bare-raf.html')
            with open(bare, 'w') as f:
                f.write(BARE_RAF_PAGE)
            page, ceiling = [], []
            for _ in range(rounds):
                b.open(bare, plots=False)
                ceiling.append(measure_frames(b, seconds))
                b.open(html)
                errors += b.console_errors
                # Quarter speed from t = 0, so playback outlasts the measurement.
                b.evaluate('window.vertebraView.state.speed = 0.25; window.vertebraView.setTime(0); '
                           'window.vertebraView.play(); 0')
                time.sleep(0.5)
                page.append(measure_frames(b, seconds))
                errors += b.console_errors
            result['attributes'] = b.attributes()
            fps = median([p[0] for p in page])
            top = median([c[0] for c in ceiling])
            result['playback'] = {
                'fps_median': fps, 'fps_runs': [p[0] for p in page],
                'cpu_ms_per_frame_median': median([p[1] for p in page]),
                'ceiling_fps_median': top, 'ceiling_fps_runs': [c[0] for c in ceiling],
                'ceiling_cpu_ms_per_frame_median': median([c[1] for c in ceiling]),
                'fps_over_ceiling': round(fps / top, 3) if top else None,
                'seconds_per_run': seconds, 'draw_calls': result['attributes'].get('drawCalls'),
                'render_scale_at_end': result['attributes'].get('renderScale')}
        result['console_errors'] = errors
        print(json.dumps(result, indent=1))
        return 1 if errors or result['attributes'].get('errors') not in (None, '0') else 0


def main(argv):
    if len(argv) >= 3 and argv[0] == 'png':
        return command_png(argv[1], argv[2])
    if len(argv) >= 2 and argv[0] == 'probe':
        opts = argv[2:]
        rounds = int(opts[opts.index('--rounds') + 1]) if '--rounds' in opts else 3
        return command_probe(argv[1], '--play' in opts, rounds=rounds)
    sys.stderr.write(__doc__)
    return 2


if __name__ == '__main__':
    try:
        sys.exit(main(sys.argv[1:]))
    except BrowserError as e:
        sys.stderr.write('vertebra-view-browser: %s\n' % e)
        sys.exit(1)
