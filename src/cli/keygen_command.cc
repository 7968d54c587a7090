// dtgcal keygen --signatory NAME --out KEYFILE [--lab LAB.yaml --lab-out NEW.yaml]
// A signatory's Ed25519 key pair (dtg/report/keygen.h): KEYFILE (mode 0600) and the public key
// to add to the lab file's entry of the signatory.
#include <memory>

#include "cli_common.h"
#include "dtg/report/keygen.h"

namespace dtg::cli {

namespace {

int RunKeygen(const report::KeygenRequest& r) {
  const report::KeygenOutcome out = report::Keygen(r);
  TextOut() << "key file " << out.key_file << " (keep it secret: it signs certificates)\n"
            << "public key " << out.public_key << "\n";
  if (!out.lab_out.empty())
    TextOut() << "lab file " << out.lab_out << ": " << r.lab_file << " with " << r.signatory
              << "'s public_key (give it to approve and verify as --lab)\n";
  else
    TextOut() << "add it to the lab file's signatory (or give --lab and --lab-out):\n"
              << "  - {name: " << r.signatory << ", role: ROLE, public_key: " << out.public_key
              << "}\n";
  return 0;
}

}  // namespace

void RegisterKeygen(CLI::App& app, Action* action);
const CommandRegistration kRegistration("keygen", &RegisterKeygen);

void RegisterKeygen(CLI::App& app, Action* action) {
  auto r = std::make_shared<report::KeygenRequest>();
  CLI::App* sub = app.add_subcommand(
      "keygen",
      "Make a signatory's Ed25519 key pair for dtgcal approve: the key file (mode 0600, never "
      "overwritten) and the public key to list in the lab file.");
  sub->add_option("--signatory", r->signatory, "the signatory's name, as the lab file lists it")
      ->required();
  sub->add_option("--out", r->out, "the key file to write")->required();
  sub->add_option("--lab", r->lab_file,
                  "a lab file (dtg-lab/1) listing the signatory: copied to --lab-out with the "
                  "signatory's public_key added, nothing else changed");
  sub->add_option("--lab-out", r->lab_out, "where that copy goes (never overwritten)");
  sub->callback([r, action] { *action = [r] { return RunKeygen(*r); }; });
}

}  // namespace dtg::cli
