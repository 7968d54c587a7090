#!/usr/bin/env python3
"""Approval and immutability (issue 26, item 2), as a lab and its customer meet them: a
signatory's key made with `dtgcal keygen` and listed in the lab file, a draft from `report`, the
certificate approved with `dtgcal approve`, checked with `dtgcal verify`, then tampered with.

What is asserted is derived here, not read from dtgcal: the SHA-256 of every file (hashlib)
against the signed manifest; the Ed25519 signature checked by OpenSSL (`openssl pkeyutl
-verify`, the public key wrapped in its RFC 8410 SubjectPublicKeyInfo by this test); the archive's
approvals row read with sqlite3 and an UPDATE of it refused; one changed byte in a copy of each
file, in the manifest and in the signature, each INVALID (exit 3); an unsigned draft exit 3; a
copy without its certificate.sig found through the archive; a second approval refused and an
amendment that says what it substitutes (in the JSON and the DCC). No PDF (--no-pdf: the
rendering is certificate_render_test.py's), so it needs no Chromium."""
import argparse
import base64
import hashlib
import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile

SPKI_ED25519 = bytes.fromhex("302a300506032b6570032100")  # RFC 8410: the DER before the key


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dtgcal", required=True)
    ap.add_argument("--root", required=True)
    a = ap.parse_args()
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)
        print(("ok   " if ok else "FAIL ") + what)

    def run(*args):
        return subprocess.run([a.dtgcal, *args], capture_output=True, text=True)

    with tempfile.TemporaryDirectory() as t:
        p = lambda *n: os.path.join(t, *n)  # noqa: E731
        db = p("a.db")
        r = run("certify", "--backend", "sim", "--sim-model", "first-order", "--archive", db,
                "--session", "run1", "--seed", "3")
        check(r.returncode == 0, "a certified session")
        r = run("keygen", "--signatory", "A. N. Example", "--out", p("a.key"))
        check(r.returncode == 0 and os.stat(p("a.key")).st_mode & 0o777 == 0o600,
              "keygen writes a key file only its owner reads")
        public = [w for w in r.stdout.split() if w.startswith("ed25519:")][0]
        check(run("keygen", "--signatory", "X", "--out", p("a.key")).returncode == 2,
              "a key file is never overwritten")
        lab = open(os.path.join(a.root, "data/labs/example-lab.yaml")).read()
        lab = lab.replace("    role: Head of laboratory\n",
                          "    role: Head of laboratory\n    public_key: " + public + "\n", 1)
        open(p("lab.yaml"), "w").write(lab)

        r = run("report", db, "--session", "run1", "--out", p("draft"), "--no-pdf", "--lab",
                p("lab.yaml"))
        check(r.returncode == 0, "the draft")
        draft = json.load(open(p("draft", "certificate.json")))
        check(draft["status"] == "draft", "report issues a DRAFT")
        r = run("verify", p("draft", "certificate.html"), "--lab", p("lab.yaml"))
        check(r.returncode == 3 and "unsigned" in r.stdout, "a draft is unsigned: exit 3")

        # A key that is not the lab file's for the signatory is refused.
        run("keygen", "--signatory", "A. N. Example", "--out", p("other.key"))
        r = run("approve", db, "--session", "run1", "--signatory", "A. N. Example", "--key",
                p("other.key"), "--out", p("x"), "--no-pdf")
        check(r.returncode == 2 and "[approve.key-mismatch]" in r.stderr, "another key is refused")
        r = run("approve", db, "--session", "run1", "--signatory", "B. M. Sample", "--key",
                p("a.key"), "--out", p("x"), "--no-pdf")
        check(r.returncode == 2 and "[approve.no-public-key]" in r.stderr,
              "a signatory without a public key cannot approve")
        check(not os.path.exists(p("x")), "a refused approval writes nothing")

        r = run("approve", db, "--session", "run1", "--signatory", "A. N. Example", "--key",
                p("a.key"), "--out", p("ok"), "--no-pdf")
        check(r.returncode == 0, "approve" + (": " + r.stderr[-300:] if r.returncode else ""))
        c = json.load(open(p("ok", "certificate.json")))
        html = open(p("ok", "certificate.html")).read()
        check(c["status"] == "approved" and c["authorisation"]["signatory"] == "A. N. Example",
              "the approved certificate names its signatory")
        check(c["certificate_number"] == draft["certificate_number"], "the draft's number")
        check("(DRAFT)" not in html and "DRAFT: not approved" not in html,
              "the approved certificate is no longer a DRAFT")

        # The manifest, checked here: each file's SHA-256, and the signature by OpenSSL.
        sig = open(p("ok", "certificate.sig")).read()
        manifest, sig_line = sig[:sig.rindex("signature ")], sig[sig.rindex("signature "):]
        hashes = {ln.split()[1]: ln.split()[2] for ln in manifest.splitlines()
                  if ln.startswith("sha256 ")}
        names = ["certificate.html", "certificate.json", "certificate.dcc.xml"]
        check(sorted(hashes) == sorted(names), "the manifest lists the three files")
        check(all(hashlib.sha256(open(p("ok", n), "rb").read()).hexdigest() == hashes[n]
                  for n in names), "each file's SHA-256 is the manifest's (hashlib)")
        check(f"public-key {public}\n" in manifest, "signed with the lab file's key")
        open(p("manifest"), "wb").write(manifest.encode())
        open(p("sig.bin"), "wb").write(base64.b64decode(sig_line.split(":", 1)[1].strip()))
        open(p("pub.der"), "wb").write(SPKI_ED25519 + base64.b64decode(public.split(":", 1)[1]))
        if shutil.which("openssl"):
            o = subprocess.run(["openssl", "pkeyutl", "-verify", "-pubin", "-inkey", p("pub.der"),
                                "-keyform", "DER", "-rawin", "-in", p("manifest"), "-sigfile",
                                p("sig.bin")], capture_output=True, text=True)
            check(o.returncode == 0 and "Success" in o.stdout,
                  "OpenSSL verifies the Ed25519 signature " + o.stdout.strip() + o.stderr[-200:])
        else:
            print("note: no openssl: the signature's own check skipped")

        # The archive keeps the approval, append-only.
        con = sqlite3.connect(db)
        rows = con.execute("SELECT number, version, manifest, signature, length(html) "
                           "FROM approvals").fetchall()
        check(len(rows) == 1 and rows[0][0] == c["certificate_number"] and rows[0][2] == manifest
              and sig_line.strip() == "signature " + rows[0][3] and rows[0][4] == len(
                  open(p("ok", "certificate.html"), "rb").read()),
              "the archive keeps the files, the manifest and the signature")
        try:
            con.execute("UPDATE approvals SET signatory = 'Mallory'")
            con.commit()
            check(False, "the archive refuses to change an approval")
        except sqlite3.DatabaseError as e:
            check("append-only" in str(e), "the archive refuses to change an approval")
        con.close()

        # verify: every file and the signature file, exit 0.
        for n in names + ["certificate.sig"]:
            r = run("verify", p("ok", n), "--lab", p("lab.yaml"))
            check(r.returncode == 0 and r.stdout.startswith("VALID"), "verify " + n)
        # One changed byte in a copy of each file, beside the signature: exit 3.
        os.makedirs(p("copy"))
        for n in names + ["certificate.sig"]:
            for m in names + ["certificate.sig"]:
                shutil.copy(p("ok", m), p("copy", m))
            b = bytearray(open(p("copy", n), "rb").read())
            k = len(b) // 2 if n != "certificate.sig" else len(b) - 10  # in the signature
            b[k] ^= 0x01
            open(p("copy", n), "wb").write(bytes(b))
            r = run("verify", p("copy", n), "--lab", p("lab.yaml"))
            check(r.returncode == 3 and r.stdout.startswith("INVALID"),
                  "one byte changed in " + n + ": INVALID")
        # A byte of the manifest (its signatory's name) changed: the signature no longer holds.
        shutil.copy(p("ok", "certificate.html"), p("copy", "certificate.html"))
        open(p("copy", "certificate.sig"), "w").write(sig.replace("A. N. Example", "A. N. Exbmple"))
        r = run("verify", p("copy", "certificate.html"), "--lab", p("lab.yaml"))
        check(r.returncode == 3, "a changed manifest: INVALID")
        # Another lab file (its key another's): INVALID.
        open(p("lab2.yaml"), "w").write(lab.replace(public, run(
            "keygen", "--signatory", "Z", "--out", p("z.key")).stdout.split("public key ")[1]
            .split()[0]))
        r = run("verify", p("ok", "certificate.json"), "--lab", p("lab2.yaml"))
        check(r.returncode == 3 and "not the public key" in r.stdout,
              "a key the lab file does not list: INVALID")
        # A copy alone (no certificate.sig beside it): found through the archive.
        os.makedirs(p("alone"))
        shutil.copy(p("ok", "certificate.dcc.xml"), p("alone", "received.xml"))
        r = run("verify", p("alone", "received.xml"), "--archive", db)
        check(r.returncode == 0 and "approval of" in r.stdout,
              "a renamed copy without its signature, through the archive")

        # An approved certificate is approved once; an amendment substitutes it.
        r = run("approve", db, "--session", "run1", "--signatory", "A. N. Example", "--key",
                p("a.key"), "--out", p("again"), "--no-pdf")
        check(r.returncode == 2 and "[approve.approved]" in r.stderr, "approved only once")
        r = run("approve", db, "--session", "run1", "--signatory", "A. N. Example", "--key",
                p("a.key"), "--out", p("amend"), "--no-pdf", "--amendment-reason",
                "customer address corrected", "--customer-address", "2 Sample Avenue")
        check(r.returncode == 0, "an amendment" + (": " + r.stderr[-200:] if r.returncode else ""))
        am = json.load(open(p("amend", "certificate.json")))
        base = c["certificate_number"]
        check(am["certificate_number"] == base + "-A1" and am["version"] == 2 and
              am["amendment"]["replaces"] == base and base in am["amendment"]["text"],
              "the amendment is a new number that names what it substitutes")
        dcc = open(p("amend", "certificate.dcc.xml")).read()
        check("<dcc:replacedUniqueIdentifier>" + base + "</dcc:replacedUniqueIdentifier>" in dcc
              and "<dcc:typeOfChange>substituted</dcc:typeOfChange>" in dcc,
              "the DCC says what it substitutes")
        check("<dcc:mainSigner>true</dcc:mainSigner>" in dcc and
              "<dcc:cryptElectronicSignature>true</dcc:cryptElectronicSignature>" in dcc,
              "the DCC names the signatory as the main signer")
        r = run("verify", p("amend", "certificate.html"), "--archive", db)
        check(r.returncode == 0 and "(version 2)" in r.stdout, "the amendment verifies")

        # keygen --lab/--lab-out: the example lab file with one line added, as this test writes
        # it by hand (the line after the signatory's name, at its indentation), and the
        # signatory can approve with that copy; a refusal writes neither file.
        example = os.path.join(a.root, "data/labs/example-lab.yaml")
        r = run("keygen", "--signatory", "B. M. Sample", "--out", p("b.key"), "--lab", example,
                "--lab-out", p("lab-b.yaml"))
        b_public = [w for w in r.stdout.split() if w.startswith("ed25519:")][0]
        by_hand = open(example).read().replace(
            "  - name: B. M. Sample\n", "  - name: B. M. Sample\n    public_key: " + b_public + "\n")
        check(r.returncode == 0 and open(p("lab-b.yaml")).read() == by_hand,
              "keygen --lab-out: the lab file with the key's one line added, nothing else")
        r = run("certify", "--backend", "sim", "--sim-model", "first-order", "--archive",
                p("b.db"), "--session", "b1", "--seed", "4")
        r = run("approve", p("b.db"), "--session", "b1", "--lab", p("lab-b.yaml"), "--signatory",
                "B. M. Sample", "--key", p("b.key"), "--out", p("b-ok"), "--no-pdf")
        check(r.returncode == 0, "the signatory approves with the lab file keygen wrote")
        r = run("verify", p("b-ok", "certificate.json"), "--lab", p("lab-b.yaml"))
        check(r.returncode == 0 and r.stdout.startswith("VALID"), "and it verifies")
        r = run("keygen", "--signatory", "Nobody", "--out", p("n.key"), "--lab", example,
                "--lab-out", p("lab-n.yaml"))
        check(r.returncode == 2 and "[request.signatory]" in r.stderr and "B. M. Sample" in r.stderr
              and not os.path.exists(p("n.key")) and not os.path.exists(p("lab-n.yaml")),
              "a name the lab file does not list: exit 2, neither file written")
        r = run("keygen", "--signatory", "B. M. Sample", "--out", p("b2.key"), "--lab",
                p("lab-b.yaml"), "--lab-out", p("lab-b2.yaml"))
        check(r.returncode == 2 and "[lab.has-key]" in r.stderr and not os.path.exists(p("b2.key")),
              "a signatory with a key already: exit 2, no key file")
        r = run("keygen", "--signatory", "A. N. Example", "--out", p("a2.key"), "--lab", example,
                "--lab-out", p("lab-b.yaml"))
        check(r.returncode == 2 and "[keygen.exists]" in r.stderr and not os.path.exists(p("a2.key"))
              and open(p("lab-b.yaml")).read() == by_hand,
              "an existing --lab-out is not overwritten, and no key file is left")
        r = run("keygen", "--signatory", "A. N. Example", "--out", p("a3.key"), "--lab", example)
        check(r.returncode == 2 and "--lab-out" in r.stderr and not os.path.exists(p("a3.key")),
              "--lab without --lab-out is refused")
    print(f"{len(failures)} failed" if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
