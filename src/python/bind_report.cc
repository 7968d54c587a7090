// dtgcal.report and dtgcal.history: `dtgcal report` and `dtgcal history` through the same
// workflows of dtg_report (dtg/report/report_writer.h's ReportRequest, dtg/report/history.h's
// HistoryRequest), their fields as keywords: the certificate of a stored session written into a
// directory, returned with its dtg-certificate/1 document; a gyro's results with the trend test,
// returned as its dtg-gyro-history/1 document.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fstream>
#include <iterator>
#include <string>

#include "bindings.h"
#include "convert.h"
#include "dtg/report/history.h"
#include "dtg/report/report_writer.h"
#include "keywords.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

Keywords ReportKeywords(report::ReportRequest* r) {
  report::CertificateRequest& c = r->certificate;
  report::CertificateDetails& d = c.details;
  Keywords k;
  k.Text("session", &c.session)
      .Text("gyro", &c.gyro)
      .Path("out_dir", &r->out_dir)
      .Path("spec_file", &c.spec_file)
      .Flag("pdf", &r->pdf)
      .Path("lab_file", &c.lab_file)
      .Text("customer", &d.customer)
      .Text("customer_address", &d.customer_address)
      .Text("item_model", &d.item_model)
      .Text("owner_id", &d.owner_id)
      .Text("received", &d.received)
      .OptionalNumber("temperature_c", &d.temperature_c)
      .Texts("conditions", &d.conditions)
      .Texts("deviations", &d.deviations);
  return k;
}

py::object Report(const py::object& archive, const py::kwargs& kwargs) {
  report::ReportRequest r;
  ReportKeywords(&r).Apply(kwargs);
  r.certificate.archive = OptionalPath(archive, "archive");
  report::ReportFiles files;
  nlohmann::ordered_json certificate;
  {
    py::gil_scoped_release release;  // the export, the fit's figures and Chromium: C++ only
    files = report::WriteReport(r);
    std::ifstream in(files.json, std::ios::binary);  // the file just written, in its key order
    certificate =
        nlohmann::ordered_json::parse(std::string(std::istreambuf_iterator<char>(in), {}));
  }
  py::dict d;
  d["certificate_number"] = files.certificate_number;
  d["html"] = files.html;
  d["json"] = files.json;
  d["pdf"] = files.pdf.empty() ? py::object(py::none()) : py::object(py::str(files.pdf));
  d["valid_calibration"] = files.valid_calibration;
  d["decision"] =
      files.decision.empty() ? py::object(py::none()) : py::object(py::str(files.decision));
  d["certificate"] = ToPython(certificate);
  return std::move(d);
}

Keywords HistoryKeywords(report::HistoryRequest* r) {
  Keywords k;
  k.Text("gyro", &r->gyro).Path("json", &r->json).Path("plot", &r->plot);
  return k;
}

py::object History(const py::object& archive, const py::object& gyro, const py::kwargs& kwargs) {
  report::HistoryRequest r;
  HistoryKeywords(&r).Apply(kwargs);
  r.archive = OptionalPath(archive, "archive");
  py::dict positional;
  positional["gyro"] = gyro;
  HistoryKeywords(&r).Apply(py::kwargs(positional));
  nlohmann::ordered_json doc;
  {
    py::gil_scoped_release release;
    doc = report::History(r).json;
  }
  return ToPython(doc);
}

}  // namespace

void BindReport(py::module_& m) {
  report::ReportRequest r;
  const std::string report_doc =
      "dtgcal report: the calibration certificate of a stored session (its latest result) "
      "written into out_dir as certificate.html, certificate.json (dtg-certificate/1) and "
      "certificate.pdf (headless Chromium; pdf=False: without it). session: a name or 'latest' "
      "(of gyro when given); gyro alone: the session of that gyro's latest result. Returns "
      "{'certificate_number', 'html', 'json', 'pdf', 'valid_calibration', 'decision' (with "
      "spec_file), 'certificate': the dtg-certificate/1 document}. Keywords, as `dtgcal report "
      "--help` with - written _ (--out is out_dir, --spec spec_file, --lab lab_file, --no-pdf "
      "pdf=False): " +
      ReportKeywords(&r).Names() + ".";
  m.def("report", &Report, py::arg("archive"), report_doc.c_str());
  report::HistoryRequest h;
  const std::string history_doc =
      "dtgcal history: every calibration result of one gyro in the archive, oldest first, with "
      "the trend test and the turn-on repeatability. Returns the dtg-gyro-history/1 document "
      "(written to json when given; the figure to plot, SVG). Keywords: " +
      HistoryKeywords(&h).Names() + ".";
  m.def("history", &History, py::arg("archive"), py::arg("gyro") = py::none(), history_doc.c_str());
}

}  // namespace dtg::python
