#include "dtg/web/roles.h"

namespace dtg::web {

std::string RoleName(Role role) {
  switch (role) {
    case Role::kViewer:
      return "viewer";
    case Role::kOperator:
      return "operator";
    case Role::kSignatory:
      return "signatory";
    case Role::kAdministrator:
      return "administrator";
  }
  return "viewer";
}

std::optional<Role> RoleOf(const std::string& name) {
  for (Role r : {Role::kViewer, Role::kOperator, Role::kSignatory, Role::kAdministrator})
    if (RoleName(r) == name) return r;
  return std::nullopt;
}

bool CanRead(Role) { return true; }
bool CanDraft(Role role) { return role != Role::kViewer; }
bool CanApprove(Role role) { return role == Role::kSignatory; }

}  // namespace dtg::web
