#include "dtg/hw/protocol/codec.h"

#include <cstdio>
#include <cstring>
#include <sstream>

namespace dtg::hw::protocol {

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor; check value
// 0x29B1 for "123456789". Bitwise: small enough for any microcontroller.
std::uint16_t Crc16(const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint16_t crc = 0xFFFF;
  for (std::size_t i = 0; i < bytes; ++i) {
    crc ^= static_cast<std::uint16_t>(p[i] << 8);
    for (int b = 0; b < 8; ++b)
      crc = (crc & 0x8000) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021)
                           : static_cast<std::uint16_t>(crc << 1);
  }
  return crc;
}

namespace {
std::string CrcSuffix(const std::string& data) {
  char text[8];
  std::snprintf(text, sizeof text, "*%04X\n", Crc16(data.data(), data.size()));
  return text;
}
}  // namespace

std::string FrameLine(const std::string& payload) { return payload + CrcSuffix(payload); }

std::string FrameBlock(const std::string& data) {
  const std::string len = std::to_string(data.size());
  return "#" + std::to_string(len.size()) + len + data + CrcSuffix(data);
}

bool UnframeLine(const std::string& line, std::string* payload) {
  std::string l = line;
  if (!l.empty() && l.back() == '\r') l.pop_back();
  if (l.size() < 5 || l[l.size() - 5] != '*') return false;
  const std::string body = l.substr(0, l.size() - 5);
  char expected[8];
  std::snprintf(expected, sizeof expected, "%04X", Crc16(body.data(), body.size()));
  if (l.compare(l.size() - 4, 4, expected) != 0) return false;
  *payload = body;
  return true;
}

long ReplyFrameLength(const std::string& buf) {
  if (buf.empty()) return 0;
  if (buf[0] != '#') {
    const std::size_t eol = buf.find('\n');
    return eol == std::string::npos ? 0 : static_cast<long>(eol + 1);
  }
  if (buf.size() < 2) return 0;
  if (buf[1] < '1' || buf[1] > '9') return -1;
  const std::size_t digits = static_cast<std::size_t>(buf[1] - '0');
  if (buf.size() < 2 + digits) return 0;
  std::size_t len = 0;
  for (std::size_t i = 0; i < digits; ++i) {
    const char c = buf[2 + i];
    if (c < '0' || c > '9') return -1;
    len = len * 10 + static_cast<std::size_t>(c - '0');
  }
  if (len > 64u * 1024 * 1024) return -1;
  const std::size_t total = 2 + digits + len + 6;  // *CCCC\n
  return buf.size() < total ? 0 : static_cast<long>(total);
}

bool UnframeReply(const std::string& frame, std::string* payload, bool* is_block) {
  const std::string line = frame.substr(0, frame.size() - 1);
  *is_block = line[0] == '#';
  if (!*is_block) return UnframeLine(line, payload);
  const std::size_t digits = static_cast<std::size_t>(line[1] - '0');
  const std::size_t start = 2 + digits;
  const std::string data = line.substr(start, line.size() - start - 5);
  char crc[8];
  std::snprintf(crc, sizeof crc, "*%04X", Crc16(data.data(), data.size()));
  if (line.compare(line.size() - 5, 5, crc) != 0) return false;
  *payload = data;
  return true;
}

std::vector<std::string> ReplyFields(const std::string& payload) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(payload);
  while (std::getline(in, part, ',')) out.push_back(part);
  return out;
}

std::string EncodeSamples(const std::vector<CurrentSample>& samples) {
  std::string data(samples.size() * kSampleRecordBytes, '\0');
  for (std::size_t i = 0; i < samples.size(); ++i) {
    char* r = &data[i * kSampleRecordBytes];
    const std::uint64_t seq = samples[i].seq;
    std::memcpy(r, &seq, 8);
    std::memcpy(r + 8, &samples[i].t_s, 8);
    std::memcpy(r + 16, &samples[i].Jx_mA, 8);
    std::memcpy(r + 24, &samples[i].Jy_mA, 8);
  }
  return data;
}

bool DecodeSamples(const std::string& data, std::vector<CurrentSample>* samples) {
  if (data.size() % kSampleRecordBytes != 0) return false;
  samples->clear();
  for (std::size_t i = 0; i < data.size() / kSampleRecordBytes; ++i) {
    const char* r = &data[i * kSampleRecordBytes];
    CurrentSample s;
    std::memcpy(&s.seq, r, 8);
    std::memcpy(&s.t_s, r + 8, 8);
    std::memcpy(&s.Jx_mA, r + 16, 8);
    std::memcpy(&s.Jy_mA, r + 24, 8);
    samples->push_back(s);
  }
  return true;
}

}  // namespace dtg::hw::protocol
