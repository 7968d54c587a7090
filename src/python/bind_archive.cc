// dtgcal.Archive: read access to a session archive (dtg/hw/archive/archive.h), opened read-only
// as `dtgcal sessions`, `history` and `export` do: sessions (through the sessions workflow,
// dtg/app/session_list.h, as `dtgcal sessions` lists them), their planned positions and
// measurements, each measurement's raw samples as numpy arrays, stored results and events, the
// stand passports it keeps (dtg/app/passport_list.h, as `dtgcal passport list`), and the export of
// a session to measurements columns (dtg/app/session_export.h), and the equipment register with
// its due dates (bind_equipment.cc, as `dtgcal equipment list`). dtgcal.sessions and
// dtgcal.passports are the two listings as functions of the archive's path.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bindings.h"
#include "convert.h"
#include "dtg/app/passport_list.h"
#include "dtg/app/session_export.h"
#include "dtg/app/session_list.h"
#include "dtg/error.h"
#include "dtg/hw/archive/archive.h"
#include "keywords.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

py::object JsonText(const std::string& text) {
  if (text.empty()) return py::none();
  return ToPython(nlohmann::ordered_json::parse(text));
}

py::dict SessionDict(const hw::SessionRecord& s) {
  py::dict d;
  d["name"] = s.name;
  d["plan"] = s.plan_name;
  d["state"] = s.state;
  d["orphaned"] = s.orphaned;
  d["created_utc"] = s.created_utc;
  d["operator"] = s.operator_name;
  d["software_version"] = s.software_version;
  d["backend"] = s.backend;
  d["stand"] = s.stand_serial;
  d["gyro"] = s.gyro_serial;
  d["planned_duration_s"] = s.planned_duration_s;
  d["actual_duration_s"] = s.actual_duration_s;
  d["site"] = JsonText(s.site_json);
  d["plan_yaml"] = s.plan_yaml;
  return d;
}

py::dict EventDict(const hw::EventRecord& e) {
  py::dict d;
  d["time_utc"] = e.time_utc;
  d["kind"] = e.kind;
  d["message"] = e.message;
  return d;
}

// One line of `dtgcal sessions`: the session, its complete and planned positions, its results.
py::dict ListingDict(const app::SessionListing& l) {
  py::dict d = SessionDict(l.session);
  d["complete_positions"] = l.complete_positions;
  d["planned_positions"] = l.planned_positions;
  d["results"] = l.results;
  d["latest_result_utc"] =
      l.latest ? py::object(py::str(l.latest->created_utc)) : py::object(py::none());
  d["latest_method"] = l.latest ? py::object(py::str(l.latest->method)) : py::object(py::none());
  d["latest_inconsistent"] = l.latest_inconsistent;
  py::list events;
  for (const hw::EventRecord& e : l.events) events.append(EventDict(e));
  d["events"] = events;
  return d;
}

py::list ListSessions(const std::string& archive, bool events) {
  app::SessionListRequest r;
  r.archive = archive;
  r.events = events;
  std::vector<app::SessionListing> listing;
  {
    py::gil_scoped_release release;
    listing = app::ListSessions(r);
  }
  py::list out;
  for (const app::SessionListing& l : listing) out.append(ListingDict(l));
  return out;
}

// Columns of `dtgcal passport list`: one entry per stored version.
py::list ListPassports(const std::string& archive, const std::string& stand) {
  app::PassportListRequest r;
  r.archive = archive;
  r.stand = stand;
  std::vector<app::PassportListing> listing;
  {
    py::gil_scoped_release release;
    listing = app::ListPassports(r);
  }
  py::list out;
  for (const app::PassportListing& l : listing) {
    py::dict d;
    d["stand"] = l.record.stand_serial;
    d["version"] = l.record.version;
    d["created_utc"] = l.record.created_utc;
    d["model"] = l.record.model;
    d["rows"] = l.rows;
    d["chi2"] = l.chi2;
    d["dof"] = l.dof;
    d["p_value"] = l.p_value;
    d["sources"] = l.sources;
    d["passport"] = JsonText(l.record.json);
    out.append(d);
  }
  return out;
}

class ArchiveReader {
 public:
  explicit ArchiveReader(const py::object& path)
      : path_(OptionalPath(path, "path")),
        archive_(std::make_unique<hw::Archive>(path_, hw::OpenMode::kReadOnly)) {}

  // The sessions workflow on this archive, as `dtgcal sessions [--events]` lists it.
  py::list Sessions(bool events) { return ListSessions(path_, events); }

  py::list Passports(const std::string& stand) { return ListPassports(path_, stand); }

  // The equipment workflow on this archive, as `dtgcal equipment list --json` lists it.
  py::dict Equipment(const py::kwargs& kwargs) { return EquipmentDict(path_, kwargs); }

  py::dict Session(const std::string& name) { return SessionDict(Find(name)); }

  py::list Positions(const std::string& session) {
    py::list out;
    for (const hw::PositionRecord& p : archive_->Positions(Find(session).id))
      out.append(Position(p));
    return out;
  }

  // Every measurement of every position, in execution order, with its state (complete,
  // aborted, superseded, measuring).
  py::list Measurements(const std::string& session) {
    py::list out;
    for (const hw::PositionRecord& p : archive_->Positions(Find(session).id))
      for (const hw::MeasurementRecord& r : archive_->Measurements(p.id)) {
        py::dict d;
        d["id"] = r.id;
        d["start"] = r.turn_on;
        d["position"] = p.label;
        d["state"] = r.state;
        d["samples"] = r.samples;
        out.append(d);
      }
    return out;
  }

  py::dict Samples(std::int64_t measurement_id) {
    const std::vector<hw::CurrentSample> samples = archive_->Samples(measurement_id);
    const auto n = static_cast<py::ssize_t>(samples.size());
    py::array_t<double> t(n), jx(n), jy(n);
    for (py::ssize_t i = 0; i < n; ++i) {
      t.mutable_at(i) = samples[i].t_s;
      jx.mutable_at(i) = samples[i].Jx_mA;
      jy.mutable_at(i) = samples[i].Jy_mA;
    }
    py::dict d;
    d["t_s"] = t;
    d["Jx_mA"] = jx;
    d["Jy_mA"] = jy;
    return d;
  }

  py::list Results(const std::string& session) {
    py::list out;
    for (const hw::ResultRecord& r : archive_->Results(Find(session).id)) {
      py::dict d;
      d["id"] = r.id;
      d["created_utc"] = r.created_utc;
      d["method"] = r.method;
      d["result"] = JsonText(r.json);
      out.append(d);
    }
    return out;
  }

  py::list Events(const std::string& session) {
    py::list out;
    for (const hw::EventRecord& e : archive_->Events(Find(session).id)) out.append(EventDict(e));
    return out;
  }

  // The export workflow (dtg/app/session_export.h): the session's means as measurements columns
  // (batches for sigma_J; the lock repeatability recorded with the session unless given), and
  // the files asked for (csv, samples). None when only samples is written.
  py::object Export(const std::string& session, const py::kwargs& kwargs) {
    app::SessionExportRequest request;
    ExportKeywords(&request).Apply(kwargs);
    request.archive = path_;
    request.session = session;
    app::SessionExportOutcome out;
    {
      py::gil_scoped_release release;  // the export runs in C++ only
      out = app::Export(request);
    }
    if (!out.exported) return py::none();
    return CsvColumns(FormatMeasurementsCsv(out.exported->set));
  }

  // The keywords of Archive.export beside the session, each filling one request field.
  static Keywords ExportKeywords(app::SessionExportRequest* r) {
    Keywords k;
    k.Integer("batches", &r->batches)
        .OptionalNumber("lock_repeatability_arcsec", &r->lock_repeatability_arcsec)
        .Path("csv", &r->csv)
        .Path("samples", &r->samples);
    return k;
  }

 private:
  hw::SessionRecord Find(const std::string& name) {
    std::optional<hw::SessionRecord> s = archive_->FindSession(name);
    if (!s) ThrowBadInput("archive.no-session", path_ + ": no session '" + name + "'");
    return *s;
  }

  static py::dict Position(const hw::PositionRecord& p) {
    py::dict d;
    d["seq"] = p.seq;
    d["start"] = p.start_id;
    d["position"] = p.label;
    d["theta_deg"] = p.theta_deg;
    d["phi_deg"] = p.phi_deg;
    d["base_azimuth_deg"] = p.base_azimuth_deg;
    d["dwell_s"] = p.dwell_s;
    d["settle_s"] = p.settle_s;
    d["planned_samples"] = p.planned_samples;
    return d;
  }

  std::string path_;
  std::unique_ptr<hw::Archive> archive_;
};

std::string ExportDoc() {
  app::SessionExportRequest r;
  return "dtgcal export: the session's means as measurements columns (solve takes them), and the "
         "files asked for; None when only samples is written. Keywords, as `dtgcal export "
         "--help` with - written _: " +
         ArchiveReader::ExportKeywords(&r).Names() + ".";
}

}  // namespace

void BindArchive(py::module_& m) {
  py::class_<ArchiveReader>(m, "Archive",
                            "A session archive (SQLite), opened read-only: what dtgcal run and "
                            "certify stored.")
      .def(py::init<const py::object&>(), py::arg("path"))
      .def("sessions", &ArchiveReader::Sessions, py::arg("events") = false,
           "Every session as `dtgcal sessions` lists it: name, plan, state, gyro, ..., "
           "complete_positions, planned_positions, results (and events with events=True)")
      .def("passports", &ArchiveReader::Passports, py::arg("stand") = "",
           "The stand passports kept (passport estimate --store), as `dtgcal passport list`")
      .def("equipment", &ArchiveReader::Equipment, EquipmentListDoc().c_str())
      .def("session", &ArchiveReader::Session, py::arg("name"))
      .def("positions", &ArchiveReader::Positions, py::arg("session"),
           "The planned positions in execution order (angles deg, times s)")
      .def("measurements", &ArchiveReader::Measurements, py::arg("session"),
           "Every measurement attempt: id, start (turn-on), position, state, samples")
      .def("samples", &ArchiveReader::Samples, py::arg("measurement_id"),
           "One measurement's raw samples: numpy arrays t_s (device time), Jx_mA, Jy_mA")
      .def("results", &ArchiveReader::Results, py::arg("session"),
           "Stored calibration results: id, created_utc, method, result (dtg-calibration/1)")
      .def("events", &ArchiveReader::Events, py::arg("session"))
      .def("export", &ArchiveReader::Export, py::arg("session"), ExportDoc().c_str());
  m.def(
      "sessions",
      [](const py::object& archive, bool events) {
        return ListSessions(OptionalPath(archive, "archive"), events);
      },
      py::arg("archive"), py::arg("events") = false,
      "dtgcal sessions: every session of the archive (state, complete/planned positions, gyro, "
      "device time, results; events with events=True), as dicts");
  m.def(
      "passports",
      [](const py::object& archive, const std::string& stand) {
        return ListPassports(OptionalPath(archive, "archive"), stand);
      },
      py::arg("archive"), py::arg("stand") = "",
      "dtgcal passport list: every stand passport version the archive keeps (stand, version, "
      "created_utc, model, the estimation's rows, chi2, dof, p_value, its sources, and the "
      "dtg-stand-passport/1 document), of one stand with stand=");
}

}  // namespace dtg::python
