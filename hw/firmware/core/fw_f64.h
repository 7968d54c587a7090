/* IEEE 754 binary64 bit patterns built from integers, for the sample records of docs/protocol.md
 * (float64 t_s, Jx_mA, Jy_mA) on a chip whose C double is not binary64 (avr-gcc 5: 32 bits) and
 * that has no floating-point unit: integer arithmetic only, results exact or correctly rounded,
 * so that the host reads the same value a binary64 computation would give.
 *
 *   fw_f64_from_int_pow2(n, e)   n * 2^e exactly (|n| < 2^31; no subnormals or overflow arise
 *                                for the exponents a board uses, |e| < 900)
 *   fw_f64_from_ratio(num, den)  num / den rounded to nearest, ties to even (den > 0)
 *
 * The torquer currents use the first: the board's conditioning makes one ADC step a power of two
 * of a milliampere (docs/firmware.md), so the conversion is exact. Sample times use the second:
 * t = (seq + 1) / rate. */
#ifndef DTG_FW_F64_H
#define DTG_FW_F64_H

#include <stdint.h>

uint64_t fw_f64_from_int_pow2(int32_t n, int16_t exp2);
uint64_t fw_f64_from_ratio(uint64_t num, uint32_t den);

#endif
