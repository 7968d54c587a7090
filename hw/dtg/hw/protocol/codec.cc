#include "dtg/hw/protocol/codec.h"

#include <cstdio>
#include <cstring>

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
