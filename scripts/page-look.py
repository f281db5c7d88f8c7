"""Looks at the built page (dist/) in headless Chromium through chromedriver, with no
dependency beyond Python's standard library (a minimal W3C WebDriver client):

    python3 scripts/page-look.py print OUT.pdf [--tolerance]
        prints the page as the browser's print does (A4, 1 cm margins, the print stylesheet)
        once the verdict's speeds are in; --tolerance first runs a 100-sample tolerance run.
        Look at it with `pdftoppm -png -r 60 OUT.pdf page` (poppler-utils) and an image viewer.
    WHERE=ID STEPS=N ALL=1 CANVAS=off python3 scripts/page-look.py bench
        scrolls #ID into view (default the sweep chart; `verdict` for the verdict panel) and
        runs window.humpBench(N, false) (default 60 steps; with ALL=1, humpBench(N, true):
        every view simulated and drawn each frame); prints its JSON. With CANVAS=off every
        method of the 2D context but measureText and getImageData does nothing during the
        run: what a frame costs without any canvas drawing or raster (a floor, not the page).
    python3 scripts/page-look.py noise
        the machine's own spread: a fixed plain-JS loop of about 17 ms run once per animation
        frame, 120 times, in the same browser; prints its p50, p95 and max (ms).

DIST (default dist) is served on a free port; chromedriver (/usr/bin/chromedriver) runs in its
own process group, which is ended however the script ends."""
import base64, json, os, signal, subprocess, sys, time, urllib.request, socket, functools, http.server, threading

def free_port():
    s = socket.socket(); s.bind(("127.0.0.1", 0)); p = s.getsockname()[1]; s.close(); return p

def serve(root):
    port = free_port()
    h = functools.partial(http.server.SimpleHTTPRequestHandler, directory=root)
    class Q(h.func):
        def log_message(self, *a): pass
    srv = http.server.ThreadingHTTPServer(("127.0.0.1", port), functools.partial(Q, directory=root))
    threading.Thread(target=srv.serve_forever, daemon=True).start()
    return srv, port

def req(base, method, path, body=None, timeout=120):
    data = json.dumps(body).encode() if body is not None else None
    r = urllib.request.Request(base + path, data=data, method=method, headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(r, timeout=timeout) as f:
        return json.loads(f.read())["value"]

def main():
    mode = sys.argv[1]
    srv, port = serve(os.environ.get("DIST", "dist"))
    dport = free_port()
    drv = subprocess.Popen(["/usr/bin/chromedriver", f"--port={dport}"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        base = f"http://127.0.0.1:{dport}"
        for _ in range(50):
            try:
                urllib.request.urlopen(base + "/status", timeout=1); break
            except Exception:
                time.sleep(0.2)
        caps = {"capabilities": {"alwaysMatch": {"browserName": "chrome", "goog:chromeOptions": {
            "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1280,1000", "--disable-dev-shm-usage"]}}}}
        sid = req(base, "POST", "/session", caps)["sessionId"]
        s = f"/session/{sid}"
        def js(script, args=None):
            return req(base, "POST", s + "/execute/sync", {"script": script, "args": args or []})
        def jsa(script, args=None, timeout=300):
            req(base, "POST", s + "/timeouts", {"script": timeout * 1000})
            return req(base, "POST", s + "/execute/async", {"script": script, "args": args or []}, timeout=timeout + 10)
        def wait(script, t=60):
            end = time.time() + t
            while time.time() < end:
                v = js(script)
                if v: return v
                time.sleep(0.25)
            raise SystemExit(f"timed out: {script}")
        req(base, "POST", s + "/url", {"url": f"http://127.0.0.1:{port}/"})
        wait("return document.body.dataset.ready === 'true' ? 1 : null")
        # The verdict's tables fill when the panel is near the viewport.
        js("document.getElementById('verdict').scrollIntoView();")
        wait("return document.getElementById('verdict-rules-body') && document.querySelectorAll('#verdict-rules-body tr').length > 0 ? 1 : null")
        if mode == "print":
            js("document.getElementById('verdict').scrollIntoView();")
            wait("const t = document.getElementById('verdict-comfort-car').textContent; return t !== '…' ? t : null;")
            if "--tolerance" in sys.argv:
                js("const e = document.getElementById('verdict-tol-samples'); e.value = '100'; e.dispatchEvent(new Event('change', {bubbles: true})); document.getElementById('verdict-tol-run').click();")
                print(wait("const b = document.getElementById('verdict-tol-result'); return b.hidden ? null : document.getElementById('verdict-tol-status').textContent;", 120))
            js("window.dispatchEvent(new Event('beforeprint'));")
            time.sleep(1)
            pdf = req(base, "POST", s + "/print", {"background": True, "page": {"width": 21.0, "height": 29.7}, "margin": {"top": 1, "bottom": 1, "left": 1, "right": 1}})
            open(sys.argv[2], "wb").write(base64.b64decode(pdf))
            print("wrote", sys.argv[2])
        elif mode == "bench":
            steps = int(os.environ.get("STEPS", "60"))
            where = os.environ.get("WHERE", "sweep")
            js("document.getElementById(arguments[0]).scrollIntoView();", [{"sweep": "sweep-chart"}.get(where, where)])
            time.sleep(2)
            if os.environ.get("CANVAS") == "off":
                js("""const P = CanvasRenderingContext2D.prototype;
                      for (const name of Object.getOwnPropertyNames(P)) {
                        const d = Object.getOwnPropertyDescriptor(P, name);
                        if (typeof d.value !== 'function' || ['constructor', 'measureText', 'getImageData'].includes(name)) continue;
                        P[name] = function () {};
                      }""")
            near = js("const r = document.getElementById('verdict').getBoundingClientRect(); return [Math.round(r.top), Math.round(r.bottom), innerHeight];")
            r = jsa("const done = arguments[arguments.length - 1]; window.humpBench(%d, %s).then(r => done(JSON.stringify(r)), e => done('error ' + e));" % (steps, "true" if os.environ.get("ALL") == "1" else "false"))
            print(json.dumps({"where": where, "verdict_rect": near, "result": json.loads(r) if not r.startswith("error") else r}))
        elif mode == "noise":
            r = jsa("""const done = arguments[arguments.length - 1];
                       const out = [];
                       const work = () => { let x = 0; for (let i = 0; i < 6e6; i++) x += Math.sqrt(i); return x; };
                       const f = () => {
                         const t0 = performance.now(); work(); out.push(performance.now() - t0);
                         if (out.length < 120) requestAnimationFrame(f);
                         else { out.sort((a, b) => a - b); done([out[60], out[114], out[119]]); }
                       };
                       requestAnimationFrame(f);""")
            print(json.dumps({"fixed_loop_ms": {"p50": r[0], "p95": r[1], "max": r[2]}}))
        req(base, "DELETE", s)
    finally:
        os.killpg(drv.pid, signal.SIGTERM)
        srv.shutdown()

main()
