// dtgcal equipment add-gyro|add-stand|add-instrument ARCHIVE ...: a new version of an item of
// the equipment register; dtgcal equipment list ARCHIVE [--json]: the register with due dates
// (dtg/app/equipment.h). The CLI fills the requests and prints; the workflow checks them.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "dtg/app/equipment.h"
#include "hw_cli.h"

namespace dtg::cli {

namespace {

using nlohmann::ordered_json;

int RunChange(const app::EquipmentChangeRequest& r) {
  const int version = app::ChangeEquipment(r);
  std::printf("%s %s: version %d stored in %s\n", r.kind.c_str(), r.serial.c_str(), version,
              r.archive.c_str());
  return 0;
}

ordered_json Json(const app::EquipmentListing& l) {
  ordered_json j;
  j["today"] = l.today;
  j["gyros"] = ordered_json::array();
  for (const app::GyroDue& g : l.gyros)
    j["gyros"].push_back(
        {{"serial", g.gyro.serial},
         {"version", g.gyro.version},
         {"model", g.gyro.model},
         {"owner", g.gyro.owner},
         {"interval_months", g.gyro.interval_months},
         {"last_certificate",
          g.last_certificate.empty() ? ordered_json() : ordered_json(g.last_certificate)},
         {"due", g.due.empty() ? ordered_json() : ordered_json(g.due)},
         {"past_due", g.past_due},
         {"changed_utc", g.gyro.changed_utc},
         {"changed_by", g.gyro.changed_by}});
  j["stands"] = ordered_json::array();
  for (const app::StandEntry& s : l.stands) {
    ordered_json passports = ordered_json::array();
    for (const hw::PassportRecord& p : s.passports)
      passports.push_back({{"version", p.version},
                           {"created_utc", p.created_utc},
                           {"model", p.model},
                           {"sources", ordered_json::parse(p.sources_json, nullptr, false)}});
    j["stands"].push_back(
        {{"serial", s.stand.serial},
         {"registered", s.registered},
         {"version", s.registered ? ordered_json(s.stand.version) : ordered_json()},
         {"description", s.stand.description},
         {"passports", passports}});
  }
  j["instruments"] = ordered_json::array();
  for (const app::InstrumentDue& i : l.instruments)
    j["instruments"].push_back({{"id", i.instrument.serial},
                                {"version", i.instrument.version},
                                {"description", i.instrument.description},
                                {"certificate", i.instrument.certificate},
                                {"issuer", i.instrument.issuer},
                                {"due", i.instrument.due},
                                {"past_due", i.past_due},
                                {"changed_utc", i.instrument.changed_utc},
                                {"changed_by", i.instrument.changed_by}});
  return j;
}

int RunList(const app::EquipmentListRequest& r, bool json) {
  const app::EquipmentListing l = app::ListEquipment(r);
  if (json) {
    std::cout << Json(l).dump(2) << "\n";
    return 0;
  }
  std::printf("today %s\n", l.today.c_str());
  std::printf("gyros:\n");
  for (const app::GyroDue& g : l.gyros)
    std::printf("  %-16s v%-3d %-16s owner %-20s every %d months, last certificate %s, due %s%s\n",
                g.gyro.serial.c_str(), g.gyro.version, g.gyro.model.c_str(), g.gyro.owner.c_str(),
                g.gyro.interval_months,
                g.last_certificate.empty() ? "none" : g.last_certificate.c_str(),
                g.due.empty() ? "-" : g.due.c_str(), g.past_due ? "  PAST DUE" : "");
  std::printf("stands:\n");
  for (const app::StandEntry& s : l.stands) {
    std::printf("  %-16s %s%s\n", s.stand.serial.c_str(),
                s.registered ? ("v" + std::to_string(s.stand.version) + " ").c_str() : "",
                s.registered ? s.stand.description.c_str() : "(not in the register)");
    for (const hw::PassportRecord& p : s.passports)
      std::printf("    passport v%d %s (%s) from %s\n", p.version, p.created_utc.c_str(),
                  p.model.c_str(), p.sources_json.c_str());
  }
  std::printf("instruments:\n");
  for (const app::InstrumentDue& i : l.instruments)
    std::printf("  %-16s v%-3d %s, certificate %s by %s, due %s%s\n", i.instrument.serial.c_str(),
                i.instrument.version, i.instrument.description.c_str(),
                i.instrument.certificate.c_str(), i.instrument.issuer.c_str(),
                i.instrument.due.c_str(), i.past_due ? "  PAST DUE" : "");
  return 0;
}

CLI::App* AddChange(CLI::App* group, Action* action, const std::string& kind,
                    const std::string& help,
                    const std::function<void(CLI::App*, app::EquipmentChangeRequest*)>& fields) {
  auto r = std::make_shared<app::EquipmentChangeRequest>();
  r->kind = kind;
  CLI::App* sub = group->add_subcommand("add-" + kind, help);
  sub->add_option("archive", r->archive, "the archive (A.db or postgresql://...)")->required();
  fields(sub, r.get());
  sub->callback([r, action] { *action = [r] { return RunChange(*r); }; });
  return sub;
}

}  // namespace

void RegisterEquipment(CLI::App& app, Action* action);
const CommandRegistration kRegistration("equipment", &RegisterEquipment);

void RegisterEquipment(CLI::App& app, Action* action) {
  CLI::App* group = app.add_subcommand(
      "equipment",
      "The lab's equipment register in the archive: gyros (model, owner, calibration interval), "
      "stands, and the current-measurement chain's instruments (their own calibration "
      "certificate and due date). Each add stores a new version, recorded in the audit trail; on "
      "PostgreSQL only dtg_admin may add. certify warns, or refuses under the lab file's "
      "equipment_policy, while an instrument is past due; certificates cite the register.");
  group->require_subcommand(1);
  const std::string again = " Adding an item that is there stores its next version.";
  AddChange(group, action, "gyro", "Add a gyro (or its next version)." + again,
            [](CLI::App* s, app::EquipmentChangeRequest* r) {
              s->add_option("--serial", r->serial, "the gyro's serial number")->required();
              s->add_option("--model", r->model, "its model")->required();
              s->add_option("--owner", r->owner, "who owns it (the customer)")->required();
              s->add_option("--interval-months", r->interval_months,
                            "its recalibration interval: due = last certificate + N months")
                  ->required();
            });
  AddChange(
      group, action, "stand", "Add a stand (or its next version)." + again,
      [](CLI::App* s, app::EquipmentChangeRequest* r) {
        s->add_option("--serial", r->serial, "the stand's serial number")->required();
        s->add_option("--description", r->description, "what it is, where it stands")->required();
      });
  AddChange(
      group, action, "instrument",
      "Add an instrument of the current-measurement chain (or its next version, e.g. "
      "after its recalibration)." +
          again,
      [](CLI::App* s, app::EquipmentChangeRequest* r) {
        s->add_option("--id", r->serial, "the instrument's id (its serial number)")->required();
        s->add_option("--description", r->description, "what it is")->required();
        s->add_option("--certificate", r->certificate, "its calibration certificate's id")
            ->required();
        s->add_option("--issuer", r->issuer, "who issued that certificate")->required();
        s->add_option("--due", r->due, "its calibration is due, YYYY-MM-DD")->required();
      });
  auto list = std::make_shared<app::EquipmentListRequest>();
  auto json = std::make_shared<bool>(false);
  CLI::App* ls = group->add_subcommand(
      "list",
      "The register: each item's latest version, the gyros' and instruments' due dates and what "
      "is past due, the stands' passport versions and the sessions they came from.");
  ls->add_option("archive", list->archive, "the archive (A.db or postgresql://...)")->required();
  ls->add_option("--today", list->today,
                 "the date to judge due dates by, YYYY-MM-DD (default: $DTGCAL_TODAY, else today "
                 "in UTC)");
  ls->add_flag("--json", *json, "print the register as JSON");
  ls->callback([list, json, action] { *action = [list, json] { return RunList(*list, *json); }; });
}

}  // namespace dtg::cli
