/* The reference firmware's board: an Arduino Mega 2560 (ATmega2560, 16 MHz crystal) wired to the
 * cheap stand's electronics as docs/firmware.md draws it. Everything a lab changes for its own
 * stand is here.
 *
 *   link      USART0 (D0 RXD0, D1 TXD0, the board's USB serial), 115200 8N1
 *   currents  ADC0 (A0) Jx, ADC1 (A1) Jy; reference AREF = 4.096 V (external reference);
 *             conditioning: shunt 100 ohm, instrumentation amplifier gain 10.24, offset
 *             AREF / 2: V = 2.048 V + 1.024 V/mA x J, so one 10-bit step is 2^-8 mA and
 *             J = (code + 1/2 - 512) / 256 mA over +-2 mA (the firmware's conversion is exact)
 *   sampling  Timer1, CTC, clk/64 = 250 kHz (the device clock): one sample per 2500 ticks at
 *             100 Hz; each sample converts ADC0 then ADC1 (13 ADC clocks each at clk/128:
 *             104 us apart)
 *   outputs   PORTA, active high: PA0 drive on (D22), PA1 loop closed (D23), PA2 xi motor run
 *             (D24), PA3 xi motor direction (D25, high: towards +index), PA4 z motor run (D26),
 *             PA5 z motor direction (D27)
 *   inputs    PORTC, active low (internal pull-ups; an open wire reads "not locked"): PC0..PC2
 *             xi microswitch code bits 0..2 (D37..D35), PC3 xi lock sensor (D34), PC4..PC6 z code
 *             bits (D33..D31), PC7 z lock sensor (D30)
 *             PORTL, active low: PL0 drive at synchronous speed (D49), PL1 rotor at its stop (D48),
 *             PL2 torquer amplifier saturated (D47)
 *   EEPROM    0..3 "DTG1", 4..19 the stand's serial, 20..35 the gyro's (NUL-padded), *IDN?; the
 *             defaults below without it */
#ifndef DTG_FW_BOARD_CONFIG_H
#define DTG_FW_BOARD_CONFIG_H

#define FW_BAUD 115200ul
#define FW_TICK_HZ 250000ul
#define FW_SAMPLE_RATE_HZ 100u
#define FW_ADC_ZERO_CODE 512u
#define FW_ADC_LSB_EXP2 (-8)

/* the stand: one 45 deg step is one crank turn at 22 deg/s; the drive's run-up */
#define FW_INDEX_STEP_US 16363636ul
#define FW_SPIN_UP_US 20000000ul
#define FW_SPIN_UP_TIMEOUT_S 120u
#define FW_STALL_S 20u

/* the ring: what SRAM leaves (docs/firmware.md, the SRAM budget) */
#define FW_RING_SLOTS 1900u
#define FW_RING_GUARD 16u

#define FW_DEFAULT_STAND_SERIAL "FW-STAND-1"
#define FW_DEFAULT_GYRO_SERIAL "GYRO-1"

/* a block streams out at the line's rate while sampling goes on: the line must be the faster
 * (fw_ring.h); 32-byte records, 10 bits a byte, with a factor 2 to spare */
#if FW_SAMPLE_RATE_HZ * 32ul * 10ul * 2ul > FW_BAUD
#error "the sample rate is too high for the line: records would be overwritten while sent"
#endif
#if FW_TICK_HZ % FW_SAMPLE_RATE_HZ != 0
#error "the sample period must be a whole number of device-clock ticks"
#endif

#endif
