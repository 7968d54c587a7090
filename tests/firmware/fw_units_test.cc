// The firmware core's building blocks on the host, each against something independent of it: the
// CRC against the protocol's check value and the host's codec, the binary64 patterns against the
// host's own IEEE arithmetic, the ring against a plain model of it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "dtg/hw/protocol/codec.h"

extern "C" {
#include "fw_crc.h"
#include "fw_f64.h"
#include "fw_ring.h"
}

namespace dtg::firmware {
namespace {

double FromBits(std::uint64_t bits) {
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

std::uint64_t Bits(double d) {
  std::uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  return bits;
}

TEST(FirmwareCrc, CheckValueOfTheProtocol) {
  EXPECT_EQ(fw_crc16("123456789", 9), 0x29B1);  // docs/protocol.md
  EXPECT_EQ(fw_crc16("", 0), 0xFFFF);
  EXPECT_EQ(fw_crc16("OK", 2), 0xF952);  // "OK*F952\n" (docs/protocol.md)
}

TEST(FirmwareCrc, AgreesWithTheHostsCodecOnRandomBytes) {
  std::mt19937 rng(7);
  for (int n = 0; n < 2000; ++n) {
    std::string data(rng() % 300, '\0');
    for (char& c : data) c = static_cast<char>(rng());
    std::uint16_t running = FW_CRC16_INIT;
    for (char c : data) running = fw_crc16_update(running, static_cast<std::uint8_t>(c));
    ASSERT_EQ(fw_crc16(data.data(), data.size()), hw::protocol::Crc16(data.data(), data.size()));
    ASSERT_EQ(running, hw::protocol::Crc16(data.data(), data.size()));
  }
}

TEST(FirmwareF64, IntegerTimesPowerOfTwoIsExact) {
  std::mt19937 rng(3);
  const std::vector<std::int32_t> edges = {0,    1,    -1,        2,         -1023,
                                           1023, 2047, INT32_MAX, INT32_MIN, INT32_MIN + 1};
  for (std::int32_t n : edges)
    for (int e : {-9, -8, 0, 5, -300, 300})
      EXPECT_EQ(fw_f64_from_int_pow2(n, static_cast<std::int16_t>(e)), Bits(std::ldexp(n, e)))
          << n << " * 2^" << e;
  for (int i = 0; i < 100000; ++i) {
    const auto n = static_cast<std::int32_t>(rng());
    const int e = static_cast<int>(rng() % 200) - 100;
    ASSERT_EQ(fw_f64_from_int_pow2(n, static_cast<std::int16_t>(e)), Bits(std::ldexp(n, e)));
  }
  // every 10-bit code as the board converts it: (2 code + 1 - 1024) 2^-9 mA
  for (int code = 0; code < 1024; ++code)
    EXPECT_EQ(FromBits(fw_f64_from_int_pow2(2 * code + 1 - 1024, -9)), (code + 0.5 - 512) / 256.0);
}

// IEEE 754 division of two doubles that hold the integers exactly is correctly rounded (nearest,
// ties to even): the reference for numerators up to 2^53.
TEST(FirmwareF64, RatioIsCorrectlyRounded) {
  std::mt19937_64 rng(11);
  for (std::uint32_t den : {1u, 2u, 3u, 7u, 10u, 100u, 200u, 1000u, 4096u, 10000u, 65535u}) {
    for (std::uint64_t num = 1; num < 5000; ++num)
      ASSERT_EQ(fw_f64_from_ratio(num, den),
                Bits(static_cast<double>(num) / static_cast<double>(den)))
          << num << "/" << den;
  }
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t num = rng() >> (11 + rng() % 50);  // up to 2^53, all magnitudes
    const std::uint32_t den = static_cast<std::uint32_t>(rng() % 100000) + 1;
    if (num == 0) continue;
    ASSERT_EQ(fw_f64_from_ratio(num, den),
              Bits(static_cast<double>(num) / static_cast<double>(den)))
        << num << "/" << den;
  }
  EXPECT_EQ(fw_f64_from_ratio(0, 100), Bits(0.0));
}

// Above 2^53 the numerator has no exact double; the exact quotient lies within half an ulp of the
// result (checked in 128-bit integers: |num - q den| <= den ulp / 2 with q = m 2^k).
TEST(FirmwareF64, RatioOfLargeNumeratorsIsWithinHalfAnUlp) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t num = rng() | ((std::uint64_t{1} << 63) >> (rng() % 10));
    const std::uint32_t den = static_cast<std::uint32_t>(rng() % 1000) + 1;
    const double q = FromBits(fw_f64_from_ratio(num, den));
    int exp = 0;
    const double mant = std::frexp(q, &exp);  // q = mant 2^exp, mant in [0.5, 1)
    const auto m = static_cast<unsigned __int128>(std::ldexp(mant, 53));  // 53-bit integer
    const int k = exp - 53;                                               // q = m 2^k
    // |num/den - m 2^k| <= 2^(k-1), scaled to integers on whichever side 2^k falls
    const unsigned __int128 lhs = k >= 0 ? (m << k) * den : m * den;
    const unsigned __int128 rhs = k >= 0 ? num : static_cast<unsigned __int128>(num) << -k;
    const unsigned __int128 diff = lhs > rhs ? lhs - rhs : rhs - lhs;
    const unsigned __int128 bound = k >= 0 ? static_cast<unsigned __int128>(den) << k : den;
    ASSERT_LE(2 * diff, bound) << num << "/" << den;
  }
}

// The ring against a deque of (seq, codes): capacity, eviction, discards, the guard slots.
TEST(FirmwareRing, HoldsTheNewestCapacitySamplesAndTheirGuard) {
  constexpr std::uint16_t kSlots = 40, kGuard = 8;
  std::vector<std::uint8_t> storage(kSlots * FW_RING_SLOT_BYTES);
  fw_ring ring;
  fw_ring_init(&ring, storage.data(), kSlots, kGuard);
  EXPECT_EQ(ring.capacity, kSlots - kGuard);
  std::mt19937 rng(1);
  std::deque<std::pair<std::uint16_t, std::uint16_t>> written;  // every sample, by seq
  std::uint64_t oldest = 0;
  for (int step = 0; step < 5000; ++step) {
    if (rng() % 7 == 0) {
      const std::uint64_t first = fw_ring_next(&ring) - rng() % 50 + rng() % 10;
      fw_ring_discard_before(&ring, first);
      oldest = std::max(oldest, std::min<std::uint64_t>(first, written.size()));
    } else {
      const std::uint16_t a = rng() % 4096, b = rng() % 4096;
      fw_ring_push(&ring, a, b);
      written.emplace_back(a, b);
      if (written.size() - oldest > ring.capacity) oldest = written.size() - ring.capacity;
    }
    ASSERT_EQ(fw_ring_next(&ring), written.size());
    ASSERT_EQ(fw_ring_oldest(&ring), oldest);
    const std::uint64_t next = written.size();
    for (std::uint64_t seq = next > 60 ? next - 60 : 0; seq < next + 3; ++seq) {
      std::uint16_t a = 0, b = 0;
      const bool in_slot = seq < next && next - seq <= kSlots;
      ASSERT_EQ(fw_ring_read(&ring, seq, &a, &b), in_slot) << seq;
      if (in_slot) {
        ASSERT_EQ(a, written[seq].first);
        ASSERT_EQ(b, written[seq].second);
      }
    }
  }
}

}  // namespace
}  // namespace dtg::firmware
