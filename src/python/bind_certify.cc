// dtgcal.certify: `dtgcal certify` through the same job (dtg/jobs/certify_job.h: run or resume a
// session on the simulator or a real stand, export, solve, store, and with out_dir the
// certificate), its request's fields as keywords. The run's hooks are Python's: `progress` (a
// callable given each progress step as a dict), `prompt` (a callable asked to confirm what the
// operator must do at the stand, e.g. turn the base by hand; None: nobody answers, so such a run
// stops resumable) and Ctrl-C, which stops the run between steps (resumable) and raises
// KeyboardInterrupt after the gyro is left safe.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "dtg/calibration_json.h"
#include "dtg/jobs/certify_job.h"
#include "inputs.h"
#include "keywords.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

// The keywords of the run (dtg/app/session_run.h), each filling one request field.
void AddRunKeywords(Keywords* k, app::RunOptions* r, py::object* lat_deg) {
  k->Path("plan", &r->plan_file)
      .Text("backend", &r->backend)
      .Path("archive", &r->archive)
      .Text("session", &r->session)
      .Text("resume", &r->resume)
      .Path("gyro", &r->gyro_file)
      .Text("gyro_serial", &r->gyro_serial)
      .Path("stand_passport", &r->passport_file)
      .Custom("time_scale",
              [r](const py::handle& v) {  // a number or "max", as on the command line
                r->time_scale = py::isinstance<py::str>(v) ? v.cast<std::string>()
                                                           : py::str(v).cast<std::string>();
              })
      .Text("faults", &r->faults)
      .Text("sim_model", &r->sim_model)
      .Text("operator", &r->operator_name)
      .Custom("seed",
              [r](const py::handle& v) {
                std::uint64_t seed = 0;
                py::dict d;
                d["seed"] = v;
                Keywords().Unsigned("seed", &seed).Apply(py::kwargs(d));
                r->seed = seed;
              })
      .Number("reply_timeout_s", &r->reply_timeout_s)
      .Number("link_timeout_s", &r->link_timeout_s)
      .Number("lock_repeatability_arcsec", &r->lock_repeatability_arcsec)
      .Path("buffer_dir", &r->buffer_dir)
      .Custom("lat_deg",
              [lat_deg](const py::handle& v) { *lat_deg = py::reinterpret_borrow<py::object>(v); })
      .Number("height_m", &r->site.height_m)
      .Path("site", &r->site.site_file);
}

// The certificate's details (dtg/report/certificate.h).
void AddDetailKeywords(Keywords* k, report::CertificateDetails* d) {
  k->Text("customer", &d->customer)
      .Text("customer_address", &d->customer_address)
      .Text("item_model", &d->item_model)
      .Text("owner_id", &d->owner_id)
      .Text("received", &d->received)
      .OptionalNumber("temperature_c", &d->temperature_c)
      .Texts("conditions", &d->conditions)
      .Texts("deviations", &d->deviations);
}

Keywords CertifyKeywords(jobs::CertifyJobRequest* j, py::object* lat_deg, py::object* progress,
                         py::object* prompt) {
  app::CertifyRequest& c = j->certify;
  Keywords k;
  AddRunKeywords(&k, &c.run, lat_deg);
  k.Path("csv", &c.csv_file)
      .Path("json", &c.json_file)
      .Path("passport", &c.passport_file)
      .Flag("ideal_stand", &c.ideal_stand)
      .Text("method", &c.method)
      .Path("spec_file", &c.spec_file)
      .Path("out_dir", &j->out_dir)
      .Flag("pdf", &j->pdf)
      .Path("lab_file", &j->lab_file);
  AddFitKeywords(&k, &c.fit);
  AddDetailKeywords(&k, &j->details);
  k.Custom("progress", [progress](const py::handle& v) {
     *progress = py::reinterpret_borrow<py::object>(v);
   }).Custom("prompt", [prompt](const py::handle& v) {
    *prompt = py::reinterpret_borrow<py::object>(v);
  });
  return k;
}

// The operator as a Python callable: instruction -> truthy when done.
class PythonPrompt : public hw::OperatorPrompt {
 public:
  PythonPrompt(py::object call, std::optional<py::error_already_set>* error)
      : call_(std::move(call)), error_(error) {}
  bool Confirm(const std::string& instruction) override {
    py::gil_scoped_acquire gil;
    try {
      return py::bool_(call_(instruction)).cast<bool>();
    } catch (py::error_already_set& e) {
      *error_ = std::move(e);  // re-raised once the run has left the gyro safe
      return false;            // nobody confirmed: the run stops, resumable
    }
  }

 private:
  py::object call_;
  std::optional<py::error_already_set>* error_;
};

py::dict ProgressDict(const hw::SequencerProgress& p) {
  py::dict d;
  d["position"] = p.position;
  d["positions"] = p.positions;
  d["label"] = p.label;
  d["phase"] = p.phase;
  d["elapsed_s"] = p.elapsed_s;
  d["remaining_s"] = p.remaining_s;
  d["fraction"] = p.fraction;
  return d;
}

const char* OutcomeName(app::RunOutcome o) {
  switch (o) {
    case app::RunOutcome::kAlreadyComplete:
      return "already-complete";
    case app::RunOutcome::kInterrupted:
      return "interrupted";
    default:
      return "complete";
  }
}

py::object ReportFilesDict(const report::ReportFiles& f) {
  py::dict d;
  d["html"] = f.html;
  d["json"] = f.json;
  d["pdf"] = f.pdf.empty() ? py::object(py::none()) : py::object(py::str(f.pdf));
  d["certificate_number"] = f.certificate_number;
  d["valid_calibration"] = f.valid_calibration;
  d["decision"] = f.decision.empty() ? py::object(py::none()) : py::object(py::str(f.decision));
  return std::move(d);
}

py::object Certify(const py::kwargs& kwargs) {
  jobs::CertifyJobRequest job;
  py::object lat_deg = py::none(), progress = py::none(), prompt = py::none();
  CertifyKeywords(&job, &lat_deg, &progress, &prompt).Apply(kwargs);
  if (!lat_deg.is_none()) {  // a number or DMS text, as solve takes it
    std::optional<Site> unused;
    SetSite(lat_deg, job.certify.run.site.height_m, py::none(), &job.certify.run.site, &unused);
  }
  std::optional<py::error_already_set> error;  // raised by a callback, re-raised after the run
  std::atomic<bool> stop{false};
  bool interrupted_by_user = false;
  PythonPrompt python_prompt(prompt, &error);
  jobs::CertifyJobHooks hooks;
  if (!prompt.is_none()) hooks.certify.run.prompt = &python_prompt;
  hooks.certify.run.begin_sequence = [&stop]() -> const std::atomic<bool>* { return &stop; };
  // Between steps: the Python callback, and Ctrl-C (its handler runs only with the GIL).
  hooks.certify.run.progress = [&](const hw::SequencerProgress& p) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Clear();
      interrupted_by_user = true;
      stop = true;
    }
    if (progress.is_none() || error) return;
    try {
      progress(ProgressDict(p));
    } catch (py::error_already_set& e) {
      error = std::move(e);
      stop = true;
    }
  };
  // The equipment register's warnings (an instrument past due): Python's warnings once the GIL is
  // back, so that `warnings.simplefilter("error")` makes them errors.
  std::vector<std::string> warnings;
  hooks.certify.run.warning = [&warnings](const std::string& w) { warnings.push_back(w); };
  jobs::CertifyJobOutcome out;
  {
    py::gil_scoped_release release;  // the run, the fit and the certificate run in C++ only
    out = jobs::Certify(job, hooks);
  }
  if (error) throw std::move(*error);
  for (const std::string& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
  if (interrupted_by_user) {  // the session is resumable: say its name
    const std::string text = "session " + out.certify.run.session_name +
                             " interrupted; resumable with resume='" +
                             out.certify.run.session_name + "'";
    PyErr_SetString(PyExc_KeyboardInterrupt, text.c_str());
    throw py::error_already_set();
  }
  py::dict d;
  const app::CertifyResult& c = out.certify;
  d["outcome"] = OutcomeName(c.run.outcome);
  d["session"] = c.session_name.empty() ? c.run.session_name : c.session_name;
  d["archive"] = job.certify.run.archive;
  const bool stored = c.run.outcome != app::RunOutcome::kInterrupted;
  d["result_id"] = stored ? py::object(py::int_(c.result_id)) : py::object(py::none());
  d["result"] = stored ? ToPython(ToJson(c.result)) : py::object(py::none());
  d["report"] = out.report ? ReportFilesDict(*out.report) : py::object(py::none());
  return std::move(d);
}

}  // namespace

void BindCertify(py::module_& m) {
  jobs::CertifyJobRequest j;
  py::object a, b, c;
  const std::string doc =
      "dtgcal certify: run (or resume) a session on the stand (backend 'sim', 'serial:DEV' or "
      "'tcp:HOST:PORT'), export it, solve it (the seed's analytic method unless method=), store "
      "the result in the archive and, with out_dir, write its certificate. Returns {'outcome': "
      "'complete' | 'already-complete' | 'interrupted', 'session', 'archive', 'result_id', "
      "'result' (dtg-calibration/1), 'report' (the certificate's files, number, decision)}. "
      "progress: a callable given each step as a dict; prompt: a callable asked to confirm what "
      "the operator must do at the stand (returns True when done). Ctrl-C stops the run "
      "resumable and raises KeyboardInterrupt. Keywords, as `dtgcal certify --help` with - "
      "written _ (--report is out_dir, --spec spec_file, --lab lab_file, --no-pdf pdf=False): " +
      CertifyKeywords(&j, &a, &b, &c).Names() + ".";
  m.def("certify", &Certify, doc.c_str());
}

}  // namespace dtg::python
