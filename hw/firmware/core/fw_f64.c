#include "fw_f64.h"

#define FW_F64_BIAS 1023
#define FW_F64_FRACTION_MASK ((((uint64_t)1) << 52) - 1u)

/* sign, unbiased exponent of the leading bit, 53-bit significand with its leading bit set */
static uint64_t Pack(int negative, int16_t exponent, uint64_t significand) {
  return (negative ? ((uint64_t)1) << 63 : 0u) |
         ((uint64_t)(uint16_t)(exponent + FW_F64_BIAS) << 52) |
         (significand & FW_F64_FRACTION_MASK);
}

uint64_t fw_f64_from_int_pow2(int32_t n, int16_t exp2) {
  const int negative = n < 0;
  /* |INT32_MIN| does not fit an int32: negate in 32-bit unsigned arithmetic */
  const uint32_t magnitude = negative ? (uint32_t)0u - (uint32_t)n : (uint32_t)n;
  int16_t top = 31;
  if (magnitude == 0) return negative ? ((uint64_t)1) << 63 : 0u;
  while (!(magnitude & ((uint32_t)1u << top))) --top;
  return Pack(negative, (int16_t)(top + exp2), ((uint64_t)magnitude) << (52 - top));
}

/* Long division, one quotient bit at a time from the numerator's leading bit on, until 55
 * significant bits (53 + a guard and a round bit) are known; what is left (the remainder and the
 * numerator's bits not brought down yet) is the sticky bit.
 * The remainder stays below 2 den < 2^33. */
uint64_t fw_f64_from_ratio(uint64_t num, uint32_t den) {
  uint64_t remainder = 0, quotient = 0;
  int16_t bit = 63, exponent = 0, bits = 0;
  uint8_t half, rest;
  if (num == 0 || den == 0) return 0u;
  while (!(num & (((uint64_t)1) << bit))) --bit;
  /* bit >= 0: numerator bits; bit < 0: the fraction's bits (shifted-in zeros) */
  for (; bits < 55; --bit) {
    const uint64_t in = bit >= 0 ? (num >> bit) & 1u : 0u;
    remainder = (remainder << 1) | in;
    if (remainder >= den) {
      remainder -= den;
      if (bits == 0) exponent = bit;
      quotient = (quotient << 1) | 1u;
      ++bits;
    } else if (bits > 0) {
      quotient <<= 1;
      ++bits;
    }
  }
  /* sticky: the remainder, and the numerator's bits not yet brought down (bit .. 0) */
  half = (uint8_t)((quotient >> 1) & 1u);
  rest = (uint8_t)((quotient & 1u) || remainder != 0 ||
                   (bit >= 0 && (num & ((((uint64_t)2) << bit) - 1u)) != 0));
  quotient >>= 2;
  if (half && (rest || (quotient & 1u))) {
    ++quotient;
    if (quotient >> 53) {
      quotient >>= 1;
      ++exponent;
    }
  }
  return Pack(0, exponent, quotient);
}
