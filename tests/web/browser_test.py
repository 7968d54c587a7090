#!/usr/bin/env python3
"""The web view in a real browser (issue 30, item 6): headless Chromium driven through the
DevTools protocol over --remote-debugging-pipe (file descriptors 3 and 4, NUL-terminated JSON:
Python's standard library only, no websocket module and no network), against `dtgcal serve` on
loopback. A signatory signs in through the sign-in form and approves a result by pressing the
page's button; what is asserted is read here, not from the server: the archives's approvals row
(sqlite3), the approved HTML verifying with `dtgcal verify`, a viewer's POST of the same form
refused (403) with nothing stored, and the live progress of a running session growing in the
page without a reload: its progress line and its positions table, each position's state, samples
and attempts between the archive's tables read just before and after. Every page is captured as a PNG (--shots DIR) for a person to look at."""
import argparse
import base64
import json
import os
import re
import select
import sqlite3
import subprocess
import sys
import tempfile
import time


class Browser:
    """Chromium with the DevTools protocol on a pipe; one page target, flat sessions."""

    def __init__(self, chromium, profile):
        to_r, self.to_w = os.pipe()      # we write commands, Chromium reads fd 3
        self.from_r, from_w = os.pipe()  # Chromium writes fd 4, we read
        def fds():
            os.dup2(to_r, 3)
            os.dup2(from_w, 4)
        self.proc = subprocess.Popen(
            [chromium, "--headless", "--disable-gpu", "--no-sandbox", "--no-first-run",
             "--disable-extensions", "--disable-dev-shm-usage", "--remote-debugging-pipe",
             "--no-proxy-server",
             "--user-data-dir=" + profile, "--window-size=1280,900", "about:blank"],
            # 3 and 4 kept too: subprocess closes every other descriptor after preexec_fn.
            preexec_fn=fds, pass_fds=(to_r, from_w, 3, 4), stdout=subprocess.DEVNULL,
            stderr=open(profile + ".log", "w"))
        os.close(to_r)
        os.close(from_w)
        self.next_id, self.buffer, self.events = 0, b"", []

    def _read(self, timeout):
        while b"\0" not in self.buffer:
            r, _, _ = select.select([self.from_r], [], [], timeout)
            if not r:
                raise TimeoutError("no answer from Chromium")
            chunk = os.read(self.from_r, 1 << 20)
            if not chunk:
                raise EOFError("Chromium closed the pipe")
            self.buffer += chunk
        msg, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(msg)

    def send(self, method, params=None, session=None, timeout=60):
        self.next_id += 1
        m = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            m["sessionId"] = session
        os.write(self.to_w, json.dumps(m).encode() + b"\0")
        deadline = time.time() + timeout
        while True:
            msg = self._read(max(0.1, deadline - time.time()))
            if msg.get("id") == self.next_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            self.events.append(msg)

    def wait_event(self, method, session, timeout=60):
        deadline = time.time() + timeout
        while True:
            for i, e in enumerate(self.events):
                if e.get("method") == method and e.get("sessionId") == session:
                    return self.events.pop(i)
            self.events.append(self._read(max(0.1, deadline - time.time())))

    def page(self, context=None):
        p = {"url": "about:blank"}
        if context:
            p["browserContextId"] = context
        target = self.send("Target.createTarget", p)["targetId"]
        s = self.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        self.send("Page.enable", session=s)
        self.send("Emulation.setDeviceMetricsOverride",
                  {"width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": False},
                  session=s)
        return s

    def eval(self, s, expression):
        r = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                           "awaitPromise": True}, session=s)
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expression}: {r['exceptionDetails']}")
        return r["result"].get("value")

    def goto(self, s, url):
        self.events = [e for e in self.events if e.get("sessionId") != s]
        self.send("Page.navigate", {"url": url}, session=s)
        self.wait_event("Page.loadEventFired", s)

    def submit(self, s, expression):
        """Runs `expression` (which submits a form) and waits for the page it loads."""
        self.events = [e for e in self.events if e.get("sessionId") != s]
        self.eval(s, expression)
        self.wait_event("Page.loadEventFired", s)

    def shot(self, s, path):
        data = self.send("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True},
                         session=s)["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))

    def close(self):
        try:
            self.send("Browser.close", timeout=10)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


# The session page's positions table as the browser shows it: [seq, state, samples, attempts].
ROWS = ("Array.from(document.querySelectorAll('#positions tr[data-seq]')).map(r => ["
        "+r.dataset.seq, r.querySelector('[data-pos=state]').textContent,"
        "+r.querySelector('[data-pos=samples]').textContent,"
        "+r.querySelector('[data-pos=attempts]').textContent])")
# A position's state as a rank that only grows while a session measures without faults.
RANK = {"planned": 0, "aborted": 1, "measuring": 2, "complete": 3}


def position_rows(db, session):
    """Per position from the tables: (seq, state rank, samples of the complete measurement else of
    the one under way, attempts), with plain SQL (not through dtgcal's readers)."""
    s = ("(SELECT sum(c.count) FROM sample_chunks c JOIN measurements m ON m.id = c.measurement_id "
         "WHERE m.position_id = p.id AND m.state = ")
    con = sqlite3.connect(db, timeout=10)
    rows = con.execute(
        "SELECT p.seq, CASE WHEN EXISTS (SELECT 1 FROM measurements m WHERE m.position_id = p.id "
        "AND m.state = 'complete') THEN 3 WHEN (SELECT m.state FROM measurements m WHERE "
        "m.position_id = p.id ORDER BY m.id DESC LIMIT 1) = 'measuring' THEN 2 WHEN EXISTS "
        "(SELECT 1 FROM measurements m WHERE m.position_id = p.id) THEN 1 ELSE 0 END, coalesce(" +
        s + "'complete'), " + s + "'measuring'), 0), (SELECT count(*) FROM measurements m WHERE "
        "m.position_id = p.id) FROM positions p WHERE p.session_id = (SELECT id FROM sessions "
        "WHERE name = ?) ORDER BY p.seq", (session,)).fetchall()
    con.close()
    return [tuple(r) for r in rows]


def between(before, mid, after):
    """Each position's values lie between the tables read before and after (they only grow)."""
    return (len(before) == len(mid) == len(after) > 0 and
            all(b[0] == m[0] == c[0] and all(b[k] <= m[k] <= c[k] for k in (1, 2, 3))
                for b, m, c in zip(before, mid, after)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dtgcal", required=True)
    ap.add_argument("--root", required=True)
    ap.add_argument("--chromium", default="chromium")
    ap.add_argument("--shots", required=True)
    a = ap.parse_args()
    os.makedirs(a.shots, exist_ok=True)
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)
        print(("ok   " if ok else "FAIL ") + what, flush=True)

    def run(*args, stdin=None):
        return subprocess.run([a.dtgcal, *args], capture_output=True, text=True, input=stdin)

    with tempfile.TemporaryDirectory() as t:
        p = lambda *n: os.path.join(t, *n)  # noqa: E731
        db = p("a.db")
        r = run("certify", "--backend", "sim", "--sim-model", "first-order", "--archive", db,
                "--session", "run1", "--seed", "3", "--gyro-serial", "G-17")
        check(r.returncode == 0, "a certified session" + (r.returncode and r.stderr[-300:] or ""))
        r = run("certify", "--backend", "sim", "--sim-model", "first-order", "--archive", db,
                "--session", "run2", "--seed", "4", "--gyro-serial", "G-17")
        check(r.returncode == 0,
              "a second certification" + (r.returncode and r.stderr[-300:] or ""))
        # Four base azimuths: enough for the stand's passport, stored as its version 1.
        r = run("certify", "--backend", "sim", "--sim-model", "first-order", "--archive", db,
                "--plan", os.path.join(a.root, "data/plans/four-azimuths.yaml"), "--session",
                "az4", "--gyro-serial", "G-17")
        check(r.returncode == 0, "a four-azimuth session" + (r.returncode and r.stderr[-300:] or ""))
        r = run("passport", "estimate", "--archive", db, "--session", "az4",
                "--level-prior-arcsec", "900", "--store")
        check(r.returncode == 0, "the stand's passport stored " + r.stderr[-300:])
        r = run("keygen", "--signatory", "A. N. Example", "--out", p("a.key"))
        public = [w for w in r.stdout.split() if w.startswith("ed25519:")][0]
        lab = open(os.path.join(a.root, "data/labs/example-lab.yaml")).read()
        lab = lab.replace("    role: Head of laboratory\n",
                          "    role: Head of laboratory\n    public_key: " + public + "\n", 1)
        open(p("lab.yaml"), "w").write(lab)
        r = run("report", db, "--session", "run2", "--out", p("draft"), "--no-pdf", "--lab",
                p("lab.yaml"))
        check(r.returncode == 0, "the lab kept with a draft " + r.stderr[-300:])
        r = run("serve", "--users", p("users.yaml"), "--add-user", "sina", "--role", "signatory",
                "--signatory", "A. N. Example", "--key", "a.key", stdin="s-pass\n")
        check(r.returncode == 0, "serve --add-user: a signatory " + r.stderr)
        r = run("serve", "--users", p("users.yaml"), "--add-user", "vera", "--role", "viewer",
                stdin="v-pass\n")
        check(r.returncode == 0, "serve --add-user: a viewer " + r.stderr)
        check("s-pass" not in open(p("users.yaml")).read(), "no password in the users file")

        serve = subprocess.Popen([a.dtgcal, "serve", "--archive", db, "--users", p("users.yaml"),
                                  "--listen", "127.0.0.1:0", "--interval-months", "12"],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = serve.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        check(m is not None, "serve says where it listens: " + line.strip())
        base = f"http://127.0.0.1:{m.group(1)}"
        # A session that runs while the pages are looked at (its progress must move).
        running = subprocess.Popen(
            [a.dtgcal, "run", "--backend", "sim", "--sim-model", "first-order", "--archive", db,
             "--session", "live", "--time-scale", "40", "--gyro-serial", "G-17"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        browser = Browser(a.chromium, p("profile"))
        try:
            s = browser.page()
            browser.goto(s, base + "/gyros")
            check("/signin" in browser.eval(s, "location.pathname"),
                  "a page asks for the sign-in first")
            browser.shot(s, os.path.join(a.shots, "01-signin.png"))
            browser.submit(s, "document.getElementById('user').value='sina';"
                              "document.getElementById('password').value='s-pass';"
                              "document.getElementById('signin').click()")
            check(browser.eval(s, "location.pathname") == "/gyros", "signed in: back to /gyros")
            check(browser.eval(s, "document.cookie") == "",
                  "the session cookie is HttpOnly (not visible to the page's script)")
            body = browser.eval(s, "document.body.innerText")
            check("G-17" in body and "no certificate yet" in body, "the gyros page")
            browser.shot(s, os.path.join(a.shots, "02-gyros.png"))

            time.sleep(2)
            browser.goto(s, base + "/sessions/live")
            browser.eval(s, "window.notReloaded = true")  # a reload would clear it
            q = "document.querySelector('[data-field=measured_samples]').textContent"
            # The page shows what its last poll (every second) read: the tables read 2.5 s before
            # it are a lower bound, those read just after it an upper one.
            t0 = position_rows(db, "live")
            time.sleep(2.5)
            first = int(browser.eval(s, q))
            first_rows = browser.eval(s, ROWS)
            t1 = position_rows(db, "live")
            time.sleep(2.5)
            later = int(browser.eval(s, q))
            later_rows = browser.eval(s, ROWS)
            t2 = position_rows(db, "live")
            still = browser.eval(s, "window.notReloaded === true")
            check(later > first and still, f"the running session's samples grow in the page "
                                           f"({first} -> {later}) without a reload")
            ranked = lambda rows: [(r[0], RANK[r[1]], r[2], r[3]) for r in rows]  # noqa: E731
            check(between(t0, ranked(first_rows), t1) and between(t1, ranked(later_rows), t2),
                  "the positions table (state, samples, attempts per position) lies between the "
                  "archive's tables read before and after it: " + json.dumps(later_rows))
            check(later_rows != first_rows and still,
                  "the positions table changes in the page without a reload")
            browser.shot(s, os.path.join(a.shots, "03-session-live.png"))
            browser.goto(s, base + "/sessions")
            browser.shot(s, os.path.join(a.shots, "04-sessions.png"))
            browser.goto(s, base + "/results")
            browser.shot(s, os.path.join(a.shots, "05-results.png"))

            con = sqlite3.connect(db)
            rid = con.execute("SELECT max(r.id) FROM results r JOIN sessions s ON "
                              "s.id = r.session_id WHERE s.name = 'run2'").fetchone()[0]
            con.close()
            browser.goto(s, f"{base}/results/{rid}")
            browser.shot(s, os.path.join(a.shots, "06-result.png"))
            check(browser.eval(s, "!!document.getElementById('approve')"),
                  "a signatory sees the approve button")
            browser.goto(s, f"{base}/results/{rid}/draft")
            check("DRAFT" in browser.eval(s, "document.body.innerText"), "the draft certificate")
            browser.shot(s, os.path.join(a.shots, "07-draft.png"))

            # The viewer, in a browser context of its own, posts the same form: refused.
            ctx = browser.send("Target.createBrowserContext")["browserContextId"]
            v = browser.page(ctx)
            browser.goto(v, base + "/signin")
            browser.submit(v, "document.getElementById('user').value='vera';"
                              "document.getElementById('password').value='v-pass';"
                              "document.getElementById('signin').click()")
            browser.goto(v, f"{base}/results/{rid}")
            check(not browser.eval(v, "!!document.getElementById('approve')"),
                  "a viewer sees no approve button")
            status = browser.eval(v, f"""(async () => {{
                const csrf = document.querySelector('input[name=csrf]').value;
                const r = await fetch('/results/{rid}/approve', {{method: 'POST',
                  headers: {{'Content-Type': 'application/x-www-form-urlencoded'}},
                  body: 'csrf=' + csrf}});
                return r.status; }})()""")
            check(status == 403, f"a viewer's POST of the approval: {status}")
            con = sqlite3.connect(db)
            check(con.execute("SELECT count(*) FROM approvals").fetchone()[0] == 0,
                  "nothing approved by the viewer")
            con.close()

            browser.goto(s, f"{base}/results/{rid}")
            browser.submit(s, "document.getElementById('approve').click()")
            path = browser.eval(s, "location.pathname")
            check(path.startswith("/certificates/"), "the approval leads to the certificate: " + path)
            text = browser.eval(s, "document.body.innerText")
            check("A. N. Example" in text and "DRAFT" not in text,
                  "the approved certificate names the signatory and is no DRAFT")
            browser.shot(s, os.path.join(a.shots, "08-certificate.png"))
            con = sqlite3.connect(db)
            rows = con.execute("SELECT number, signatory, result_id, html FROM approvals").fetchall()
            con.close()
            check(len(rows) == 1 and rows[0][1] == "A. N. Example" and rows[0][2] == rid
                  and path == "/certificates/" + rows[0][0],
                  "the archive holds the approval, by the signatory, of that result")
            if rows:
                html = rows[0][3]
                open(p("approved.html"), "wb").write(html if isinstance(html, bytes)
                                                     else html.encode())
                r = run("verify", p("approved.html"), "--archive", db)
                check(r.returncode == 0 and "VALID" in r.stdout.upper(),
                      "dtgcal verify: the approved HTML's signature " + r.stdout[-200:])
            browser.goto(s, f"{base}/results/{rid}")
            browser.shot(s, os.path.join(a.shots, "09-result-approved.png"))
            browser.goto(s, base + "/gyros")
            check(rows and rows[0][0] in browser.eval(s, "document.body.innerText"),
                  "the gyros page names the last certificate")
            browser.shot(s, os.path.join(a.shots, "10-gyros-approved.png"))
            # On paper: no navigation, no forms (the sign-out button).
            browser.send("Emulation.setEmulatedMedia", {"media": "print"}, session=s)
            check(browser.eval(s, "getComputedStyle(document.querySelector('header nav'))"
                                  ".display") == "none", "printed, the page has no navigation")
            browser.shot(s, os.path.join(a.shots, "10b-gyros-print.png"))
            browser.send("Emulation.setEmulatedMedia", {"media": ""}, session=s)
            browser.goto(s, base + "/gyros/G-17/history")
            time.sleep(1)
            ok = browser.eval(s, "(() => { const i = document.querySelector('img.figure');"
                                 " return i && i.complete && i.naturalWidth > 0; })()")
            check(ok, "the history figure loads")
            browser.shot(s, os.path.join(a.shots, "11-history.png"))
            browser.goto(s, base + "/passports")
            check("SIM-STAND-1" in browser.eval(s, "document.body.innerText"),
                  "the passports page lists the stand's version")
            browser.shot(s, os.path.join(a.shots, "12-passports.png"))
            browser.submit(s, "document.querySelector('main table a').click()")
            check(browser.eval(s, "location.pathname") == "/passports/SIM-STAND-1/1"
                  and "dtg-stand-passport/1" in browser.eval(s, "document.body.textContent")
                  and "alpha" in browser.eval(s, "document.body.innerText"),
                  "a passport version's page shows its JSON")
            browser.shot(s, os.path.join(a.shots, "12b-passport.png"))
            browser.goto(s, base + "/audit")
            check("certificate approved" in browser.eval(s, "document.body.innerText"),
                  "the audit trail lists the approval")
            browser.shot(s, os.path.join(a.shots, "13-audit.png"))
            browser.submit(s, "document.querySelector('header form button').click()")
            check(browser.eval(s, "location.pathname") == "/signin", "sign-out")
            browser.goto(s, base + "/audit")
            check(browser.eval(s, "location.pathname") == "/signin",
                  "signed out: the pages ask for the sign-in again")
        finally:
            browser.close()
            running.terminate()
            running.wait(timeout=60)
            serve.terminate()
            try:
                code = serve.wait(timeout=30)
            except subprocess.TimeoutExpired:
                serve.kill()
                code = -1
            check(code == 0, f"SIGTERM stops serve cleanly (exit {code})")
    print(f"screenshots in {a.shots}")
    if failures:
        print(f"{len(failures)} FAILED")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
