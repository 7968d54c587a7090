// Who may do what in the web view (docs/web.md, "Roles"): the four roles of the lab's archive
// (issue 30: viewer reads, operator runs sessions, signatory approves certificates, administrator
// keeps the equipment and the users). The pages ask for a capability, never for a role by name,
// so that a role's rights are written once, here.
#pragma once

#include <optional>
#include <string>

namespace dtg::web {

enum class Role { kViewer, kOperator, kSignatory, kAdministrator };

std::string RoleName(Role role);  // viewer, operator, signatory, administrator
std::optional<Role> RoleOf(const std::string& name);

// Every role reads every page but the drafts.
bool CanRead(Role role);
// A draft certificate is built as `dtgcal report` builds it, which keeps the lab file and takes
// the certificate's number in the archive: a write, so not a viewer's.
bool CanDraft(Role role);
// Only a signatory approves (ISO/IEC 17025:2017 7.8.2.1 o: the person authorising the
// certificate); an administrator manages users and equipment but does not sign.
bool CanApprove(Role role);

}  // namespace dtg::web
