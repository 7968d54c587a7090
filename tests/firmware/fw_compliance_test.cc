// The protocol-compliance table of docs/firmware.md against the firmware's core on the host's
// simulated board: each row's lines to a fresh device, the last reply against the row's; and the
// table names every command of docs/protocol.md. (The same table against the ELF on the
// simulated chip: tests/hil/hil_compliance_test.cc.)
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "compliance_table.h"
#include "host_device.h"

namespace dtg::firmware {
namespace {

const std::string kDocs = std::string(DTG_SOURCE_DIR) + "/docs/";

TEST(FirmwareCompliance, TheTableNamesEveryCommandOfTheProtocol) {
  const std::vector<test::ComplianceRow> rows = test::ReadComplianceTable(kDocs + "firmware.md");
  ASSERT_GE(rows.size(), 19u);
  std::set<std::string> named;
  for (const test::ComplianceRow& r : rows) named.insert(r.command);
  const std::vector<std::string> commands = test::ProtocolCommands(kDocs + "protocol.md");
  ASSERT_GE(commands.size(), 19u);
  for (const std::string& c : commands) EXPECT_TRUE(named.count(c)) << c << " is not in the table";
}

TEST(FirmwareCompliance, TheCoreRepliesAsTheTableSays) {
  for (const test::ComplianceRow& r : test::ReadComplianceTable(kDocs + "firmware.md")) {
    SCOPED_TRACE(r.command);
    ASSERT_FALSE(r.sends.empty());
    ASSERT_FALSE(r.reply.empty());
    test::HostDevice dev;
    std::vector<test::Reply> replies;
    for (const std::string& line : r.sends) replies = dev.Command(line);
    ASSERT_EQ(replies.size(), 1u);
    EXPECT_TRUE(replies[0].crc_ok);
    EXPECT_TRUE(test::ReplyMatches(replies[0].payload, replies[0].block, r.reply))
        << replies[0].payload.substr(0, 100) << " against " << r.reply;
  }
}

}  // namespace
}  // namespace dtg::firmware
