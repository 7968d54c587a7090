#!/usr/bin/env python3
"""The certificate a lab can sign (issue 26, items 1, 4, 5, 7), as its reader gets it: a
certificate from the simulator and one from the emulator, each with the shipped lab file and the
shipped GVK-6 specification, and one without a lab file.

- The HTML rendered by headless Chromium (--dump-dom): every ISO/IEC 17025 7.8 field present and
  not empty (by its element id), the SIMULATED watermark, the "no lab file: not for issue" mark.
- The PDF (dtgcal's, printed by Chromium) with pdfinfo and pdftotext: every page says
  "Certificate NUMBER ... page i of N" with N the page count, and SIMULATED for a simulated
  session; the whole text holds every item of the 7.8 content, each value and U, the statement
  that the results relate only to the item, the blank signature block of a draft.
- The page count: the HTML printed again by this test's own Chromium gives the same N.
- Each page of the simulator's certificate is kept as build/certificate-sim-page-K.png (pdftoppm)
  for a person to look at.

Exits 77 (CTest SKIP_RETURN_CODE) only when Chromium, pdftotext, pdfinfo or pdftoppm is not
installed (scripts/setup.sh installs them)."""
import argparse
import html.parser
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

SKIP = 77

# The element ids of the 7.8 content on the page (certificate_html.cc), each with text.
REQUIRED_IDS = ["title", "certificate-number", "lab-name", "lab-address", "work-location",
                "customer", "item-description", "item-model", "item-serial", "item-owner-id",
                "date-received", "date-calibration", "date-issued", "procedure", "method",
                "operator", "conditions", "results", "drift", "uncertainty-statement", "budget",
                "traceability", "deviations", "statement-item", "authorisation", "signature-block"]


class Dom(html.parser.HTMLParser):
    """The text under each element with an id, outside <style>."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.by_id, self.open, self.style = {}, [], False

    def handle_starttag(self, tag, attrs):
        self.style = tag == "style"
        a = dict(attrs)
        if tag in ("br", "meta", "img", "hr", "input"):
            return
        self.open.append((tag, a.get("id")))
        if a.get("id"):
            self.by_id.setdefault(a["id"], "")

    def handle_endtag(self, tag):
        if tag == "style":
            self.style = False
        for k in range(len(self.open) - 1, -1, -1):
            if self.open[k][0] == tag:
                del self.open[k:]
                break

    def handle_data(self, data):
        if self.style:
            return
        for _, i in self.open:
            if i:
                self.by_id[i] += data


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600, **kw)


def chromium_cmd(chromium, profile):
    return [chromium, "--headless", "--disable-gpu", "--no-sandbox", "--no-first-run",
            "--disable-dev-shm-usage", "--user-data-dir=" + profile]


def squash(text):
    return " ".join(text.split())


def pdf_pages(pdf):
    out = run(["pdfinfo", pdf]).stdout
    m = re.search(r"^Pages:\s+(\d+)", out, re.M)
    return int(m.group(1)) if m else 0


def page_text(pdf, k):
    return squash(run(["pdftotext", "-f", str(k), "-l", str(k), "-layout", pdf, "-"]).stdout)


class Check:
    def __init__(self):
        self.failures = []

    def that(self, ok, what):
        if not ok:
            self.failures.append(what)


def check_pages(check, name, pdf, number, simulated, mark=None):
    """Every page: the number, page i of N, SIMULATED when simulated, the mark when given."""
    n = pdf_pages(pdf)
    check.that(n >= 2, f"{name}: {n} pages")
    for k in range(1, n + 1):
        t = page_text(pdf, k)
        check.that(number in t, f"{name}: page {k} lacks the number {number}")
        check.that(f"page {k} of {n}" in t, f"{name}: page {k} lacks 'page {k} of {n}'")
        check.that(("SIMULATED" in t) == simulated,
                   f"{name}: page {k}: SIMULATED {'missing' if simulated else 'present'}")
        if mark:
            check.that(mark in t, f"{name}: page {k} lacks {mark!r}")
    return n


def check_dom(check, name, chromium, tmp, html_path, simulated):
    dom = run(chromium_cmd(chromium, os.path.join(tmp, "dom-" + name)) +
              ["--dump-dom", "file://" + html_path])
    d = Dom()
    d.feed(dom.stdout)
    for i in REQUIRED_IDS:
        check.that(i in d.by_id, f"{name}: DOM has no #{i}")
        if i in d.by_id and i != "signature-block":
            check.that(squash(d.by_id[i]) not in ("", "-"), f"{name}: #{i} is empty")
    check.that(("watermark" in d.by_id) == simulated,
               f"{name}: watermark {'missing' if simulated else 'present'}")
    if simulated:
        check.that(squash(d.by_id.get("watermark", "")) == "SIMULATED",
                   f"{name}: watermark text {d.by_id.get('watermark')!r}")
    return d


def check_text(check, name, pdf, cert, expect):
    """The 7.8 items as text anywhere in the PDF (blanks removed: a cell may wrap a line)."""
    # -raw: the content stream's order, so a table cell's lines stay together.
    text = "".join(run(["pdftotext", "-raw", pdf, "-"]).stdout.split())
    items = [cert["title"], cert["certificate_number"], cert["lab"]["name"],
             cert["lab"]["work_location"], cert["customer"]["name"], cert["item"]["serial"],
             cert["dates"]["calibration_from"], cert["dates"]["issued"], cert["procedure"]["id"],
             cert["procedure"]["title"], "ambient temperature", "Earth rotation rate",
             "local gravity", "stand orientation errors", "torquer current",
             "Deviations from the procedure", "relate only to the item calibrated",
             "coverage factor k = 2", "about 95 %", "DRAFT: not approved", "authorised by",
             "signature", "Uncertainty budget", "combined u"] + expect
    for address_line in cert["lab"]["address"].splitlines():
        items.append(address_line)
    for t in cert["traceability"]:
        items.append(t["value"])
    for c in cert["conditions"]:
        items.append(c["value"])
    for p in cert["parameters"] + cert["drift"]:
        items.append(p["value_text"])
        if p["U_text"] is not None:
            items += [p["U_text"], p["u_text"]]
    for w in items:
        check.that("".join(w.split()) in text, f"{name}: pdftotext lacks {w!r}")


def reprinted_pages(chromium, tmp, html_path):
    pdf = os.path.join(tmp, "reprint.pdf")
    run(chromium_cmd(chromium, os.path.join(tmp, "reprint")) +
        ["--no-pdf-header-footer", "--print-to-pdf=" + pdf, "file://" + html_path])
    return pdf_pages(pdf) if os.path.exists(pdf) else 0


def start_emulator(dtgcal, tmp):
    p = subprocess.Popen([dtgcal, "emulator", "--tcp", "127.0.0.1:0", "--sim-model", "first-order"],
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    line = p.stdout.readline().strip()
    if not line.startswith("listening on "):
        p.kill()
        raise RuntimeError("emulator: " + line)
    return p, line[len("listening on "):]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dtgcal", required=True)
    ap.add_argument("--build", required=True)
    ap.add_argument("--root", required=True)
    a = ap.parse_args()
    chromium = next((shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome")
                     if shutil.which(n)), None)
    if not chromium or not all(shutil.which(t) for t in ("pdftotext", "pdfinfo", "pdftoppm")):
        print("SKIP: chromium or poppler-utils (pdftotext, pdfinfo, pdftoppm) not installed")
        return SKIP
    lab = os.path.join(a.root, "data", "labs", "example-lab.yaml")
    spec = os.path.join(a.root, "data", "specs", "gvk6.yaml")
    details = ["--lab", lab, "--spec", spec, "--item-model", "GVK-6", "--owner-id", "INV-0815",
               "--received", "2026-12-01", "--temperature-c", "21.4", "--condition",
               "relative humidity=45 %"]
    check = Check()
    with tempfile.TemporaryDirectory() as tmp:
        db = os.path.join(tmp, "a.db")
        # The simulator, with the lab file.
        out = os.path.join(tmp, "sim")
        c = run([a.dtgcal, "certify", "--backend", "sim", "--sim-model", "first-order",
                 "--archive", db, "--session", "sim1", "--seed", "5", "--report", out] + details)
        if c.returncode != 0:
            print(c.stderr)
            return 1
        cert = json.load(open(os.path.join(out, "certificate.json")))
        pdf, page = os.path.join(out, "certificate.pdf"), os.path.join(out, "certificate.html")
        check_dom(check, "sim", chromium, tmp, page, True)
        n = check_pages(check, "sim", pdf, cert["certificate_number"], True)
        check_text(check, "sim", pdf, cert,
                   ["GVK-6", "INV-0815", "2026-12-01", "21.4 degC", "SIMULATED", "simulator"])
        check.that(reprinted_pages(chromium, tmp, page) == n,
                   "sim: the HTML printed again has another page count")
        print(f"sim: {n} pages, certificate {cert['certificate_number']}")
        for old in os.listdir(a.build):
            if old.startswith("certificate-sim-page-"):
                os.remove(os.path.join(a.build, old))
        run(["pdftoppm", "-png", "-r", "60", pdf, os.path.join(a.build, "certificate-sim-page")])

        # The emulator: a protocol backend, still simulated; the operator named.
        emulator, address = start_emulator(a.dtgcal, tmp)
        try:
            out = os.path.join(tmp, "emu")
            c = run([a.dtgcal, "certify", "--backend", "tcp:" + address, "--lat", "55.75",
                     "--operator", "I. Operator", "--archive", db, "--session", "emu1",
                     "--report", out] + details)
        finally:
            emulator.kill()
            emulator.wait()
        if c.returncode != 0:
            print(c.stderr)
            return 1
        cert = json.load(open(os.path.join(out, "certificate.json")))
        pdf, page = os.path.join(out, "certificate.pdf"), os.path.join(out, "certificate.html")
        d = check_dom(check, "emulator", chromium, tmp, page, True)
        check.that("emulator" in d.by_id.get("simulated", ""), "emulator: the banner names it")
        check.that(squash(d.by_id.get("operator", "")) == "I. Operator", "emulator: operator")
        n = check_pages(check, "emulator", pdf, cert["certificate_number"], True)
        check_text(check, "emulator", pdf, cert, ["I. Operator", "DTG-STAND-EMU"])
        check.that(cert["certificate_number"] == "EX-2026-0002",
                   f"emulator: number {cert['certificate_number']}, expected the archive's second")
        print(f"emulator: {n} pages, certificate {cert['certificate_number']}")

        # No lab file anywhere: another archive; every page says it is not for issue.
        db2 = os.path.join(tmp, "b.db")
        out = os.path.join(tmp, "nolab")
        c = run([a.dtgcal, "certify", "--backend", "sim", "--sim-model", "first-order",
                 "--archive", db2, "--session", "n1", "--report", out])
        if c.returncode != 0:
            print(c.stderr)
            return 1
        cert = json.load(open(os.path.join(out, "certificate.json")))
        d = check_dom(check, "no lab", chromium, tmp, os.path.join(out, "certificate.html"), True)
        check.that("No lab file: not for issue" in d.by_id.get("not-for-issue", ""),
                   "no lab: the banner")
        check.that("not stated" in d.by_id.get("lab-name", ""), "no lab: the lab field says so")
        check_pages(check, "no lab", os.path.join(out, "certificate.pdf"),
                    cert["certificate_number"], True, mark="no lab file: not for issue")
    for f in check.failures:
        print("FAIL:", f)
    return 1 if check.failures else 0


if __name__ == "__main__":
    sys.exit(main())
