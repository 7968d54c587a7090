// The protocol-compliance table of docs/firmware.md against the firmware's ELF on the simulated
// chip: each row's lines to a freshly booted chip, the last reply against the row's.
#include <gtest/gtest.h>

#include "firmware/compliance_table.h"
#include "hil_support.h"

namespace dtg::hw::hil {
namespace {

TEST(HilCompliance, TheChipRepliesAsTheTableSays) {
  const auto rows =
      firmware::test::ReadComplianceTable(std::string(DTG_SOURCE_DIR) + "/docs/firmware.md");
  ASSERT_GE(rows.size(), 19u);
  for (const firmware::test::ComplianceRow& r : rows) {
    SCOPED_TRACE(r.command);
    FirmwareDevice device(test::CleanGyroOptions());
    test::Reply reply;
    for (const std::string& line : r.sends) reply = test::Ask(device, line);
    EXPECT_TRUE(reply.crc_ok);
    EXPECT_TRUE(firmware::test::ReplyMatches(reply.payload, reply.block, r.reply))
        << reply.payload.substr(0, 100) << " against " << r.reply;
  }
}

}  // namespace
}  // namespace dtg::hw::hil
