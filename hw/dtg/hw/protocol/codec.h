// Framing of the stand protocol (docs/protocol.md): ASCII command lines, one reply per command.
//
//   reply line   PAYLOAD*CCCC\n      CCCC: CRC-16/CCITT-FALSE of PAYLOAD, 4 upper-case hex digits
//   block reply  #NLLL...DATA*CCCC\n IEEE 488.2 definite-length block (N digits of length L),
//                                    CRC over DATA
//   error reply  ERR CODE,"message"  (as a reply line; CODE is an SCPI error number)
//   sample data  records of 32 bytes, little-endian: u64 seq, f64 t_s, f64 Jx_mA, f64 Jy_mA
//
// The CRC is not SCPI; it is there because a serial line garbles bytes and a client must never
// act on a corrupted position code or sample.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dtg/hw/gyro_electronics.h"

namespace dtg::hw::protocol {

std::uint16_t Crc16(const void* data, std::size_t bytes);

// PAYLOAD*CCCC\n
std::string FrameLine(const std::string& payload);
// #N<len><data>*CCCC\n
std::string FrameBlock(const std::string& data);

// Checks and strips the CRC of one received line (without the '\n'); false when it does not match.
bool UnframeLine(const std::string& line, std::string* payload);

// The reply side of the wire (link.cc). Length of the complete frame (line or block, its '\n'
// included) at the start of `buf`: 0 when incomplete, -1 when the bytes cannot be a frame.
long ReplyFrameLength(const std::string& buf);
// Checks and strips one complete frame as measured by ReplyFrameLength: a line's or a block's
// CRC; `is_block` tells which. False when the CRC does not match.
bool UnframeReply(const std::string& frame, std::string* payload, bool* is_block);

// The comma-separated fields of a line reply ("0,4" -> {"0", "4"}), as the host reads them.
std::vector<std::string> ReplyFields(const std::string& payload);

std::string EncodeSamples(const std::vector<CurrentSample>& samples);
// Returns false when the size is not a multiple of the record size.
bool DecodeSamples(const std::string& data, std::vector<CurrentSample>* samples);

constexpr std::size_t kSampleRecordBytes = 32;

// The payload a TCP device sends a second client while another one is connected, then closes
// (docs/protocol.md, transport). The host treats it as a link that is not there yet, and keeps
// reconnecting for its link timeout: the first client may be a host that just died.
constexpr const char* kBusyPayload =
    "ERR -200,\"Execution error; device busy: another client is connected\"";

}  // namespace dtg::hw::protocol
