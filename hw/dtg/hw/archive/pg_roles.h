// The lab's roles on a PostgreSQL archive (issue 30, item 4): the program connects as the user
// it is given and can do no more than that user's role allows, enforced by the server's GRANTs.
//   dtg_viewer     reads everything (SELECT): a reviewer, a customer's history, the web view
//   dtg_operator   a viewer that runs sessions: creates sessions and their positions, turn-ons,
//                  measurements, samples, events, results, stand passports; draft certificates'
//                  numbers and the lab file's versions
//   dtg_signatory  a viewer that approves certificates (approvals) and issues their numbers
//   dtg_admin      a viewer that manages the equipment (stands, gyros, the equipment register:
//                  the only role that may add to it) and the users (CREATEROLE:
//                  `SET ROLE dtg_admin; CREATE ROLE alice LOGIN IN ROLE dtg_operator`)
// Nobody of these may UPDATE or DELETE what is append-only (the triggers refuse even the owner),
// nor write the audit trail's time or database user (the server fills them). The tables belong
// to the role that created the archive (`dtgcal archive init`): keep it for administration only.
#pragma once

#include <string>

namespace dtg::hw {

class SqlDb;

// The roles (created when missing; they are the cluster's) and their grants on the archive's
// tables in the connection's database and schema. Idempotent. Needs CREATEROLE and the tables'
// ownership (the user who created the archive, or a superuser).
void GrantArchiveRoles(SqlDb& db);

// The SQL GrantArchiveRoles runs, for a lab that applies it with psql (docs/hardware.md).
std::string ArchiveRolesSql();

}  // namespace dtg::hw
