// A signatory's public key written into a copy of the lab file (`dtgcal keygen --lab LAB.yaml
// --lab-out NEW.yaml`), so that a lab lists a new key without editing YAML by hand. The text is
// changed by one inserted line only: every comment, order and spelling of the lab's file stays as
// the lab wrote it (the archive keeps that text, and a reviewer compares versions line by line).
#pragma once

#include <string>

namespace dtg::report {

// `text` (a dtg-lab/1 file read from `source`) with the line `public_key: KEY` added to the
// entry of `signatory` in `signatories`, at the indentation of the entry's `name:` key, on the
// line after it. The result is read back (ParseLabFile) and must list `public_key` for the
// signatory. Throws dtg::Error (bad input): the lab file's own errors (lab.*);
// `request.signatory` when the lab file lists no such signatory (the names it lists as allowed);
// `lab.has-key` when the signatory has a public_key already (a key is never replaced in place:
// certificates signed with it stay verifiable against the lab file version that lists it);
// `lab.style` when the entry is written in flow style (`{name: ..., role: ...}`) or its name spans
// lines, where one inserted line cannot add the key (the message says to write it by hand).
std::string LabTextWithKey(const std::string& text, const std::string& source,
                           const std::string& signatory, const std::string& public_key);

}  // namespace dtg::report
