// The equipment register (dtg/app/equipment.h), as `dtgcal equipment` has it: add_gyro,
// add_stand and add_instrument store an item's next version (returning it), equipment() and
// Archive.equipment() list the register with due dates. Each fills the workflow's request through
// one keyword table (request fields: serial, model, owner, interval_months, description,
// certificate, issuer, due; today), so a keyword a kind has no use for is refused by the request
// (request.<field>), as the CLI's options are. Dates are datetime.date; times (changed_utc,
// created_utc) ISO 8601 UTC text, as elsewhere in the module.
#include <pybind11/pybind11.h>

#include <string>

#include "bindings.h"
#include "convert.h"
#include "dtg/app/equipment.h"
#include "keywords.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

// "YYYY-MM-DD" as datetime.date; None for an empty text.
py::object DateOf(const std::string& text) {
  if (text.empty()) return py::none();
  return py::module_::import("datetime").attr("date").attr("fromisoformat")(text);
}

py::object TextOrNone(const std::string& text) {
  return text.empty() ? py::object(py::none()) : py::object(py::str(text));
}

// The fields of a change request; `kind` is the function's.
Keywords ChangeKeywords(app::EquipmentChangeRequest* r) {
  Keywords k;
  k.Text("serial", &r->serial)
      .Text("model", &r->model)
      .Text("owner", &r->owner)
      .Integer("interval_months", &r->interval_months)
      .Text("description", &r->description)
      .Text("certificate", &r->certificate)
      .Text("issuer", &r->issuer)
      .Date("due", &r->due);
  return k;
}

int Change(const std::string& kind, const py::object& archive, const py::kwargs& kwargs) {
  app::EquipmentChangeRequest r;
  r.kind = kind;
  r.archive = OptionalPath(archive, "archive");
  ChangeKeywords(&r).Apply(kwargs);
  py::gil_scoped_release release;
  return app::ChangeEquipment(r);
}

py::dict GyroDict(const app::GyroDue& g) {
  py::dict d;
  d["serial"] = g.gyro.serial;
  d["version"] = g.gyro.version;
  d["model"] = g.gyro.model;
  d["owner"] = g.gyro.owner;
  d["interval_months"] = g.gyro.interval_months;
  d["last_certificate"] = TextOrNone(g.last_certificate);
  d["last_certificate_utc"] = TextOrNone(g.last_certificate_utc);
  d["due"] = DateOf(g.due);
  d["past_due"] = g.past_due;
  d["changed_utc"] = g.gyro.changed_utc;
  d["changed_by"] = g.gyro.changed_by;
  return d;
}

py::dict StandDict(const app::StandEntry& s) {
  py::dict d;
  d["serial"] = s.stand.serial;
  d["registered"] = s.registered;
  d["version"] = s.registered ? py::object(py::int_(s.stand.version)) : py::object(py::none());
  d["description"] = s.registered ? TextOrNone(s.stand.description) : py::object(py::none());
  py::list passports;
  for (const hw::PassportRecord& p : s.passports) {
    py::dict v;
    v["version"] = p.version;
    v["created_utc"] = p.created_utc;
    v["model"] = p.model;
    v["sources"] = ToPython(nlohmann::ordered_json::parse(p.sources_json));
    passports.append(v);
  }
  d["passports"] = passports;
  return d;
}

py::dict InstrumentDict(const app::InstrumentDue& i) {
  py::dict d;
  d["serial"] = i.instrument.serial;
  d["version"] = i.instrument.version;
  d["description"] = i.instrument.description;
  d["certificate"] = i.instrument.certificate;
  d["issuer"] = i.instrument.issuer;
  d["due"] = DateOf(i.instrument.due);
  d["past_due"] = i.past_due;
  d["changed_utc"] = i.instrument.changed_utc;
  d["changed_by"] = i.instrument.changed_by;
  return d;
}

Keywords ListKeywords(app::EquipmentListRequest* r) {
  Keywords k;
  k.Date("today", &r->today);
  return k;
}

}  // namespace

py::dict EquipmentDict(const std::string& archive, const py::kwargs& kwargs) {
  app::EquipmentListRequest r;
  r.archive = archive;
  ListKeywords(&r).Apply(kwargs);
  app::EquipmentListing l;
  {
    py::gil_scoped_release release;
    l = app::ListEquipment(r);
  }
  py::dict d;
  d["today"] = DateOf(l.today);
  py::list gyros, stands, instruments;
  for (const app::GyroDue& g : l.gyros) gyros.append(GyroDict(g));
  for (const app::StandEntry& s : l.stands) stands.append(StandDict(s));
  for (const app::InstrumentDue& i : l.instruments) instruments.append(InstrumentDict(i));
  d["gyros"] = gyros;
  d["stands"] = stands;
  d["instruments"] = instruments;
  return d;
}

std::string EquipmentListDoc() {
  app::EquipmentListRequest r;
  return "dtgcal equipment list: the register's latest versions as a dict: today (datetime.date), "
         "gyros (serial, version, model, owner, interval_months, last_certificate, "
         "last_certificate_utc, due, past_due, changed_utc, changed_by), stands (serial, "
         "registered, version, description, passports: version, created_utc, model, sources), "
         "instruments (serial, version, description, certificate, issuer, due, past_due, "
         "changed_utc, changed_by); due dates datetime.date, None when not known. Keywords: " +
         ListKeywords(&r).Names() +
         " (a datetime.date or 'YYYY-MM-DD'; default $DTGCAL_TODAY, else today in UTC).";
}

void BindEquipment(py::module_& m) {
  const auto add = [&m](const char* name, const char* kind, const std::string& fields) {
    const std::string doc = std::string("dtgcal equipment add-") + kind + ": stores the " + kind +
                            "'s next version in the archive's equipment register (created when "
                            "missing; on PostgreSQL only dtg_admin may) and returns it. "
                            "Keywords: " +
                            fields + ".";
    m.def(
        name,
        [kind = std::string(kind)](const py::object& archive, const py::kwargs& kwargs) {
          return Change(kind, archive, kwargs);
        },
        py::arg("archive"), doc.c_str());
  };
  add("add_gyro", "gyro", "serial, model, owner, interval_months (1 to 120)");
  add("add_stand", "stand", "serial, description");
  add("add_instrument", "instrument",
      "serial (the instrument's id), description, certificate, issuer, due (a datetime.date or "
      "'YYYY-MM-DD')");
  m.def(
      "equipment",
      [](const py::object& archive, const py::kwargs& kwargs) {
        return EquipmentDict(OptionalPath(archive, "archive"), kwargs);
      },
      py::arg("archive"), EquipmentListDoc().c_str());
}

}  // namespace dtg::python
