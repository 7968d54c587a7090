#!/usr/bin/env python3
"""The certificate's digital twin others can read (issue 26, item 6): certificate.dcc.xml, a PTB
Digital Calibration Certificate of schema 3.3.0, from a certificate of the simulator with the
shipped lab file and GVK-6 specification.

The schema (LGPL-3.0, PTB) is not shipped. This test always checks the document against the
rules read from schema 3.3.0 and D-SI 2.2 (the content model of every element the writer uses:
which children, in which order, how often; the simple types: patterns, enumerations, dates,
booleans; the root's namespace and schemaVersion), written here as tables, and checks that the
DCC carries the certificate's own numbers: every parameter's printed value and U (the
g-sensitive drifts per m s^-2 through the site's g, worked out here), k, the conformity of each
decision and overall, the number, the dates, the item. With DTG_DCC_XSD naming a local copy of
dcc.xsd (with its imports), it also runs `xmllint --schema` on the document.

Runs under an interpreter with lxml (python3-lxml; scripts/setup.sh installs it): when the
python3 on PATH has none, the test re-runs itself under /usr/bin/python3."""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

try:
    from lxml import etree
except ImportError:
    if sys.executable != "/usr/bin/python3" and os.path.exists("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    sys.exit("dcc_export_test: python3-lxml is not installed (scripts/setup.sh installs it)")

DCC = "https://ptb.de/dcc"
SI = "https://ptb.de/si"
INF = None  # maxOccurs="unbounded"

# Content models read from dcc.xsd 3.3.0 (and si: from D-SI 2.2): for each element the writer
# emits, its children as slots (names allowed in the slot, minOccurs, maxOccurs) in sequence
# order. A slot with several names is an xs:choice. "*all*" marks xs:all (any order, each once).
TEXT = [({"content"}, 1, INF)]
RICH = [({"name"}, 0, 1), ({"content", "file", "formula"}, 0, INF)]
STATEMENT = [({"name"}, 0, 1), ({"description"}, 0, 1), ({"countryCodeISO3166_1"}, 0, INF),
             ({"convention"}, 0, 1), ({"traceable"}, 0, 1), ({"norm"}, 0, INF),
             ({"reference"}, 0, INF), ({"link"}, 0, INF), ({"declaration"}, 0, 1),
             ({"valid", "validXMLList"}, 0, 1), ({"date"}, 0, 1), ({"period"}, 0, 1),
             ({"respAuthority"}, 0, 1), ({"conformity", "conformityXMLList"}, 0, 1),
             ({"data"}, 0, 1), ({"nonSIDefinition"}, 0, 1), ({"nonSIUnit"}, 0, 1),
             ({"location"}, 0, 1)]
CONTACT = [({"name"}, 1, 1), ({"eMail"}, 0, 1), ({"phone"}, 0, 1), ({"fax"}, 0, 1),
           ({"link"}, 0, 1), ({"location"}, 1, 1), ({"descriptionData"}, 0, 1)]
SOFTWARE_LIST = [({"software"}, 1, INF)]
MODELS = {
    (DCC, "digitalCalibrationCertificate"): [
        ({"administrativeData"}, 1, 1), ({"measurementResults"}, 1, 1), ({"comment"}, 0, 1),
        ({"document"}, 0, 1), ({"Signature"}, 0, INF)],
    (DCC, "administrativeData"): ("*all*", {"dccSoftware": 1, "refTypeDefinitions": 0,
                                            "coreData": 1, "items": 1,
                                            "calibrationLaboratory": 1, "respPersons": 1,
                                            "customer": 1, "statements": 0}),
    (DCC, "dccSoftware"): SOFTWARE_LIST,
    (DCC, "usedSoftware"): SOFTWARE_LIST,
    (DCC, "software"): [({"name"}, 1, 1), ({"release"}, 1, 1), ({"type"}, 0, 1),
                        ({"description"}, 0, 1)],
    (DCC, "coreData"): [
        ({"countryCodeISO3166_1"}, 1, 1), ({"usedLangCodeISO639_1"}, 1, INF),
        ({"mandatoryLangCodeISO639_1"}, 1, INF), ({"uniqueIdentifier"}, 1, 1),
        ({"identifications"}, 0, 1), ({"receiptDate"}, 0, 1), ({"beginPerformanceDate"}, 1, 1),
        ({"endPerformanceDate"}, 1, 1), ({"performanceLocation"}, 1, 1), ({"issueDate"}, 0, 1),
        ({"reportAmendedSubstituted"}, 0, 1), ({"previousReport"}, 0, 1)],
    (DCC, "reportAmendedSubstituted"): [({"typeOfChange"}, 1, 1),
                                        ({"replacedUniqueIdentifier"}, 1, 1)],
    (DCC, "identifications"): [({"identification"}, 1, INF)],
    (DCC, "identification"): [({"issuer"}, 1, 1), ({"value"}, 1, 1), ({"name"}, 0, 1)],
    (DCC, "items"): [({"name"}, 0, 1), ({"equipmentClass"}, 0, INF), ({"description"}, 0, 1),
                     ({"owner"}, 0, 1), ({"manufacturer"}, 0, 1), ({"identifications"}, 0, 1),
                     ({"item"}, 1, INF)],
    (DCC, "item"): [({"name"}, 1, 1), ({"equipmentClass"}, 0, INF), ({"description"}, 0, 1),
                    ({"owner"}, 0, 1), ({"installedSoftwares"}, 0, 1), ({"manufacturer"}, 0, 1),
                    ({"model"}, 0, 1), ({"identifications"}, 1, 1), ({"itemQuantities"}, 0, 1),
                    ({"subItems"}, 0, 1)],
    (DCC, "calibrationLaboratory"): [
        ({"calibrationLaboratoryCode"}, 0, 1), ({"contact"}, 1, 1),
        ({"cryptElectronicSeal"}, 0, 1), ({"cryptElectronicSignature"}, 0, 1),
        ({"cryptElectronicTimeStamp"}, 0, 1)],
    (DCC, "contact"): CONTACT,
    (DCC, "customer"): CONTACT,
    # contactNotStrictType: the contact with an optional location.
    (DCC, "person"): [(n, 0, 1) if n == {"location"} else (n, lo, hi) for n, lo, hi in CONTACT],
    (DCC, "location"): [({"city", "countryCode", "postCode", "postOfficeBox", "state", "street",
                          "streetNo", "further", "positionCoordinates"}, 1, INF)],
    (DCC, "respPersons"): [({"respPerson"}, 1, INF)],
    (DCC, "respPerson"): [({"person"}, 1, 1), ({"description"}, 0, 1), ({"role"}, 0, 1),
                          ({"mainSigner"}, 0, 1), ({"cryptElectronicSeal"}, 0, 1),
                          ({"cryptElectronicSignature"}, 0, 1),
                          ({"cryptElectronicTimeStamp"}, 0, 1)],
    (DCC, "statements"): [({"statement"}, 1, INF)],
    (DCC, "statement"): STATEMENT,
    (DCC, "metaData"): STATEMENT,
    (DCC, "measurementResults"): [
        ({"usedMethods"}, 0, 1), ({"usedSoftware"}, 0, 1), ({"measuringEquipments"}, 0, 1),
        ({"influenceConditions"}, 0, 1), ({"measurementMetaData"}, 0, 1),
        ({"measurementResult"}, 1, INF)],
    (DCC, "measurementResult"): [
        ({"name"}, 1, 1), ({"description"}, 0, 1), ({"usedMethods"}, 0, 1),
        ({"usedSoftware"}, 0, 1), ({"measuringEquipments"}, 0, 1),
        ({"influenceConditions"}, 0, 1), ({"results"}, 1, 1), ({"measurementMetaData"}, 0, 1)],
    (DCC, "usedMethods"): [({"usedMethod"}, 1, INF)],
    (DCC, "usedMethod"): [({"name"}, 1, 1), ({"description"}, 0, 1), ({"norm"}, 0, INF),
                          ({"reference"}, 0, INF), ({"link"}, 0, INF),
                          ({"usedMethodQuantities"}, 0, 1)],
    (DCC, "measuringEquipments"): [
        ({"name"}, 0, 1), ({"equipmentClass"}, 0, INF), ({"description"}, 0, 1),
        ({"owner"}, 0, 1), ({"identifications"}, 0, 1), ({"measuringEquipment"}, 1, INF)],
    (DCC, "measuringEquipment"): [
        ({"name"}, 1, 1), ({"equipmentClass"}, 0, INF), ({"description"}, 0, 1),
        ({"certificate"}, 0, 1), ({"manufacturer"}, 0, 1), ({"model"}, 0, 1),
        ({"identifications"}, 0, 1), ({"measuringEquipmentQuantities"}, 0, 1),
        ({"installedSoftware"}, 0, 1)],
    (DCC, "influenceConditions"): [({"influenceCondition"}, 1, INF)],
    (DCC, "influenceCondition"): [({"name"}, 1, 1), ({"description"}, 0, 1), ({"status"}, 0, 1),
                                  ({"certificate"}, 0, 1), ({"data"}, 1, 1)],
    (DCC, "results"): [({"result"}, 1, INF)],
    (DCC, "result"): [({"name"}, 1, 1), ({"description"}, 0, 1), ({"data"}, 1, 1)],
    (DCC, "data"): [({"text", "formula", "byteData", "xml", "quantity", "list"}, 1, INF)],
    (DCC, "quantity"): [
        ({"name"}, 0, 1), ({"description"}, 0, 1),
        ({"noQuantity", "charsXMLList", "real", "list", "hybrid", "complex", "constant",
          "realListXMLList", "complexListXMLList"}, 1, 1),
        ({"relativeUncertainty"}, 0, 1), ({"usedMethods"}, 0, 1), ({"usedSoftware"}, 0, 1),
        ({"measuringEquipments"}, 0, 1), ({"influenceConditions"}, 0, 1),
        ({"measurementMetaData"}, 0, 1)],
    (DCC, "measurementMetaData"): [({"metaData"}, 1, INF)],
    (SI, "real"): [({"label"}, 0, 1), ({"quantityTypeQUDT"}, 0, 1), ({"value"}, 1, 1),
                   ({"unit"}, 1, 1), ({"significantDigit"}, 0, 1), ({"dateTime"}, 0, 1),
                   ({"measurementUncertaintyUnivariate", "expandedUnc", "coverageInterval"}, 0, 1)],
    (SI, "measurementUncertaintyUnivariate"): [
        ({"standardMU", "expandedMU", "coverageIntervalMU"}, 1, 1)],
    (SI, "expandedMU"): [({"valueExpandedMU"}, 1, 1), ({"coverageFactor"}, 1, 1),
                         ({"coverageProbability"}, 1, 1), ({"distribution"}, 0, 1)],
}
# dcc:textType (its children: dcc:content) and dcc:richContentType, by element name.
for name in ("name",):
    MODELS[(DCC, name)] = TEXT
for name in ("description", "declaration", "further", "text"):
    MODELS[(DCC, name)] = RICH

NOT_EMPTY = r"[^\s]+(\s+[^\s]+)*"
DECIMAL = r"[-+]?((\d*\.\d+)|(\d+\.\d*)|(\d+\.?))([Ee][-+]?\d+)?"
# Simple types: element name -> the pattern its whole text must match.
SIMPLE = {
    (DCC, "countryCodeISO3166_1"): r"[A-Z]{2}",
    (DCC, "usedLangCodeISO639_1"): r"[a-z]{2}",
    (DCC, "mandatoryLangCodeISO639_1"): r"[a-z]{2}",
    (DCC, "uniqueIdentifier"): NOT_EMPTY, (DCC, "release"): NOT_EMPTY,
    (DCC, "value"): NOT_EMPTY, (DCC, "role"): NOT_EMPTY, (DCC, "model"): NOT_EMPTY,
    (DCC, "norm"): NOT_EMPTY, (DCC, "reference"): NOT_EMPTY,
    (DCC, "replacedUniqueIdentifier"): NOT_EMPTY,
    (DCC, "receiptDate"): r"\d{4}-\d{2}-\d{2}", (DCC, "beginPerformanceDate"): r"\d{4}-\d{2}-\d{2}",
    (DCC, "endPerformanceDate"): r"\d{4}-\d{2}-\d{2}", (DCC, "issueDate"): r"\d{4}-\d{2}-\d{2}",
    (DCC, "mainSigner"): r"true|false|1|0", (DCC, "cryptElectronicSignature"): r"true|false|1|0",
    (DCC, "traceable"): r"true|false|1|0", (DCC, "valid"): r"true|false|1|0",
    (DCC, "type"): r"application|bios|driver|editor|firmware|library|os|other",
    (DCC, "issuer"): r"manufacturer|calibrationLaboratory|customer|owner|other",
    (DCC, "performanceLocation"): r"laboratory|customer|laboratoryBranch|customerBranch|other",
    (DCC, "conformity"): r"pass|fail|conditionalPass|conditionalFail|noPass|noFail",
    (DCC, "typeOfChange"): r"amended|substituted",
    (SI, "value"): DECIMAL,
    (SI, "valueExpandedMU"): r"\+?((\d*\.\d+)|(\d+\.\d*)|(\d+\.?))([Ee][-+]?\d+)?",
    (SI, "coverageFactor"): r"\+?(([1-9]\d*\.\d*)|([1-9]\d*))",
    (SI, "coverageProbability"): r"\+?((0(\.\d*)?)|(1(\.0*)?))",
}


def split(tag):
    ns, _, local = tag[1:].partition("}")
    return ns, local


def check_element(el, path, problems):
    ns, local = split(el.tag)
    if ns not in (DCC, SI):
        problems.append(f"{path}: element of namespace {ns}")
        return
    here = f"{path}/{local}"
    children = [c for c in el if isinstance(c.tag, str)]
    names = [split(c.tag)[1] for c in children]
    model = MODELS.get((ns, local))
    if (ns, local) in SIMPLE:
        text = el.text or ""
        if children or not re.fullmatch(SIMPLE[(ns, local)], text):
            problems.append(f"{here}: '{text}' is not of its simple type")
    elif local == "content" and ns == DCC:
        lang = el.get("lang")
        if lang is not None and not re.fullmatch(r"[a-z]{2}", lang):
            problems.append(f"{here}: lang '{lang}'")
    elif isinstance(model, tuple):  # xs:all
        _, counts = model
        for n in names:
            if n not in counts:
                problems.append(f"{here}: {n} is not allowed")
        for n, least in counts.items():
            if names.count(n) > 1 or names.count(n) < least:
                problems.append(f"{here}: {n} occurs {names.count(n)} times")
    elif model is not None:
        k = 0
        for allowed, least, most in model:
            seen = 0
            while k < len(names) and names[k] in allowed and (most is None or seen < most):
                k, seen = k + 1, seen + 1
            if seen < least:
                problems.append(f"{here}: needs {sorted(allowed)} at child {k} (has {names})")
                return
        if k < len(names):
            problems.append(f"{here}: child '{names[k]}' out of order or not allowed ({names})")
    elif children:
        problems.append(f"{here}: no rule for an element with children")
    for c in children:
        check_element(c, here, problems)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dtgcal", required=True)
    ap.add_argument("--root", required=True)
    args = ap.parse_args()
    lab = os.path.join(args.root, "data/labs/example-lab.yaml")
    spec = os.path.join(args.root, "data/specs/gvk6.yaml")
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)
        print(("ok   " if ok else "FAIL ") + what)

    with tempfile.TemporaryDirectory() as tmp:
        db = os.path.join(tmp, "a.db")
        subprocess.run([args.dtgcal, "certify", "--backend", "sim", "--sim-model", "first-order",
                        "--archive", db, "--session", "run1", "--seed", "3"], check=True,
                       capture_output=True)
        out = os.path.join(tmp, "c")
        subprocess.run([args.dtgcal, "report", db, "--session", "run1", "--out", out, "--no-pdf",
                        "--lab", lab, "--spec", spec, "--temperature-c", "21.5", "--received",
                        "2026-01-15", "--owner-id", "INV 7", "--item-model", "GVK-6"],
                       check=True, capture_output=True)
        cert = json.load(open(os.path.join(out, "certificate.json")))
        path = os.path.join(out, "certificate.dcc.xml")
        doc = etree.parse(path)
        root = doc.getroot()
        check(root.tag == "{%s}digitalCalibrationCertificate" % DCC, "root element and namespace")
        check(root.get("schemaVersion") == "3.3.0", "schemaVersion 3.3.0")
        problems = []
        check_element(root, "", problems)
        for p in problems[:20]:
            print("     " + p)
        check(not problems, "every element as schema 3.3.0 orders, counts and types it")

        ns = {"dcc": DCC, "si": SI}
        one = lambda xp: doc.xpath(xp, namespaces=ns)  # noqa: E731
        check(one("string(//dcc:coreData/dcc:uniqueIdentifier)") == cert["certificate_number"],
              "uniqueIdentifier is the certificate number")
        check(one("string(//dcc:coreData/dcc:receiptDate)") == "2026-01-15", "receipt date")
        check(one("string(//dcc:coreData/dcc:beginPerformanceDate)") ==
              cert["dates"]["calibration_from"], "calibration date")
        check(one("string(//dcc:item/dcc:model)") == "GVK-6", "item model")
        check(one("string(//dcc:identification[dcc:issuer='owner']/dcc:value)") == "INV 7",
              "owner's identification")
        check(one("string(//dcc:identification[dcc:issuer='manufacturer']/dcc:value)") ==
              cert["item"]["serial"], "serial number")
        check(one("string(//dcc:calibrationLaboratory/dcc:contact/dcc:name/dcc:content)") ==
              cert["lab"]["name"], "laboratory")
        temperature = one("//dcc:influenceCondition[dcc:name/dcc:content='ambient temperature']"
                          "//si:real")
        check(len(temperature) == 1 and temperature[0].findtext("{%s}value" % SI) == "21.5" and
              temperature[0].findtext("{%s}unit" % SI) == "\\degreecelsius",
              "ambient temperature as a D-SI quantity in degrees Celsius")

        # Every parameter and drift with the certificate's printed value and U; the g-sensitive
        # ones per m s^-2 through the site's local g (g^2 for wh).
        g = cert["session"]["site"]["g_mps2"]
        divisor = {"deg/h/mA": 1.0, "deg/h": 1.0, "deg/h/g": g, "deg/h/g^2": g * g}
        unit = {"deg/h/mA": "\\degree\\hour\\tothe{-1}\\milli\\ampere\\tothe{-1}",
                "deg/h": "\\degree\\hour\\tothe{-1}",
                "deg/h/g": "\\degree\\hour\\tothe{-1}\\metre\\tothe{-1}\\second\\tothe{2}",
                "deg/h/g^2": "\\degree\\hour\\tothe{-1}\\metre\\tothe{-2}\\second\\tothe{4}"}
        conformity = {"PASS": "pass", "FAIL": "fail", "CONDITIONAL PASS": "conditionalPass",
                      "CONDITIONAL FAIL": "conditionalFail"}
        lines = cert["parameters"] + cert["drift"]
        results = one("//dcc:results/dcc:result")
        check(len(results) == len(lines), f"one result per parameter and drift ({len(lines)})")
        good = 0
        for line, res in zip(lines, results):
            name = line["name"] + (f" (start {line['start']})" if "start" in line else "")
            real = res.find(".//{%s}real" % SI)
            d = divisor[line["unit"]]
            ok = res.findtext("{%s}name/{%s}content" % (DCC, DCC)) == name
            ok = ok and real.findtext("{%s}unit" % SI) == unit[line["unit"]]
            ok = ok and abs(float(real.findtext("{%s}value" % SI)) -
                            float(line["value_text"]) / d) <= 1e-9 * max(1.0, abs(float(
                                line["value_text"]) / d))
            if line["U_text"] is not None:
                mu = real.find("{%s}measurementUncertaintyUnivariate/{%s}expandedMU" % (SI, SI))
                ok = ok and mu is not None
                ok = ok and abs(float(mu.findtext("{%s}valueExpandedMU" % SI)) -
                                float(line["U_text"]) / d) <= 1e-9 * float(line["U_text"]) / d
                ok = ok and float(mu.findtext("{%s}coverageFactor" % SI)) == cert[
                    "coverage_factor"]
            if "spec" in line:
                c = res.findtext(".//{%s}metaData/{%s}conformity" % (DCC, DCC))
                ok = ok and c == conformity.get(line["spec"]["decision"])
            good += ok
            if not ok:
                print("     " + etree.tostring(res).decode()[:400])
        check(good == len(lines), "every value, U, k, unit and conformity as the certificate's")
        overall = one("string(//dcc:statement[dcc:name/dcc:content='statement of conformity']"
                      "/dcc:conformity)")
        check(overall == conformity.get(cert["specification"]["decision"]),
              f"the overall conformity ({overall})")
        check("ILAC-G8" in one("string(//dcc:statement[dcc:name/dcc:content="
                               "'statement of conformity']/dcc:reference)"),
              "the decision rule named")
        check(one("string(//dcc:respPerson/dcc:role)") != "", "a responsible person")

        xsd = os.environ.get("DTG_DCC_XSD")
        if xsd and shutil.which("xmllint"):
            r = subprocess.run(["xmllint", "--noout", "--schema", xsd, path], capture_output=True,
                               text=True)
            check(r.returncode == 0, "xmllint --schema " + xsd + ": " + r.stderr.strip()[-300:])
        else:
            print("note: DTG_DCC_XSD not set (or no xmllint): the schema's own validation "
                  "skipped, the rules above checked")
    print(f"{len(failures)} failed" if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
