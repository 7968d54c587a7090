/* The board layer of the reference firmware on the ATmega2560 (board_config.h): the UART, the
 * timer-driven sampling, the stand's and the gyro's GPIO, and the functions the core asks for
 * (fw_board.h). */
#include "board.h"

#include <avr/eeprom.h>
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <string.h>

#include "board_config.h"
#include "fw_board.h"

#define PERIOD_TICKS (FW_TICK_HZ / FW_SAMPLE_RATE_HZ)
#define RX_BYTES 128u /* powers of two: the indices wrap by masking */
#define TX_BYTES 128u

/* PORTA outputs */
#define OUT_DRIVE (1u << PA0)
#define OUT_LOOP (1u << PA1)
#define OUT_XI_RUN (1u << PA2)
#define OUT_XI_DIR (1u << PA3)
#define OUT_Z_RUN (1u << PA4)
#define OUT_Z_DIR (1u << PA5)
/* PORTL inputs, active low */
#define IN_SPUN (1u << PL0)
#define IN_STOP (1u << PL1)
#define IN_SAT (1u << PL2)

static uint8_t g_slots[FW_RING_SLOTS * FW_RING_SLOT_BYTES];
fw_ring g_ring;
fw_stand g_stand;
static fw_config g_config;

static volatile uint8_t g_rx[RX_BYTES];
static volatile uint8_t g_rx_head, g_rx_tail;
static volatile uint8_t g_tx[TX_BYTES];
static volatile uint8_t g_tx_head, g_tx_tail;

static volatile uint32_t g_periods; /* sample periods since power-up */
static volatile uint16_t g_code_a;  /* ADC0 of the sample in conversion */

/* --- UART0 */

ISR(USART0_RX_vect) {
  const uint8_t byte = UDR0;
  const uint8_t next = (uint8_t)((g_rx_tail + 1u) & (RX_BYTES - 1u));
  if (next != g_rx_head) { /* full: the byte is lost, as with a UART's own overrun */
    g_rx[g_rx_tail] = byte;
    g_rx_tail = next;
  }
}

ISR(USART0_UDRE_vect) {
  if (g_tx_head == g_tx_tail) {
    UCSR0B &= (uint8_t) ~(1u << UDRIE0);
    return;
  }
  UDR0 = g_tx[g_tx_head];
  g_tx_head = (uint8_t)((g_tx_head + 1u) & (TX_BYTES - 1u));
}

int16_t fw_board_getc(void) {
  uint8_t byte;
  if (g_rx_head == g_rx_tail) return -1;
  byte = g_rx[g_rx_head];
  g_rx_head = (uint8_t)((g_rx_head + 1u) & (RX_BYTES - 1u));
  return byte;
}

void fw_board_putc(uint8_t byte) {
  const uint8_t next = (uint8_t)((g_tx_tail + 1u) & (TX_BYTES - 1u));
  /* full: sleep until the transmitter has taken a byte (any interrupt wakes the CPU) */
  while (next == g_tx_head) {
    cli();
    if (next == g_tx_head) {
      sleep_enable();
      sei();
      sleep_cpu();
      sleep_disable();
    }
    sei();
  }
  g_tx[g_tx_tail] = byte;
  g_tx_tail = next;
  UCSR0B |= (uint8_t)(1u << UDRIE0);
}

/* --- sampling: Timer1 starts ADC0, its completion starts ADC1, the second one stores */

void fw_board_stand_inputs(fw_stand_inputs* in) {
  const uint8_t c = (uint8_t)~PINC; /* active low */
  in->code[FW_XI] = (uint8_t)(c & 0x07u);
  in->locked[FW_XI] = (uint8_t)((c >> 3) & 1u);
  in->code[FW_Z] = (uint8_t)((c >> 4) & 0x07u);
  in->locked[FW_Z] = (uint8_t)((c >> 7) & 1u);
}

static void ApplyMotors(void) {
  uint8_t out = (uint8_t)(PORTA & (uint8_t) ~(OUT_XI_RUN | OUT_XI_DIR | OUT_Z_RUN | OUT_Z_DIR));
  const int8_t xi = g_stand.axis[FW_XI].direction, z = g_stand.axis[FW_Z].direction;
  if (xi) out |= (uint8_t)(OUT_XI_RUN | (xi > 0 ? OUT_XI_DIR : 0));
  if (z) out |= (uint8_t)(OUT_Z_RUN | (z > 0 ? OUT_Z_DIR : 0));
  PORTA = out;
}

ISR(TIMER1_COMPA_vect) {
  fw_stand_inputs in;
  /* first the conversion, so that the sample instant does not depend on the work below */
  ADMUX = 0; /* AREF, right-adjusted, ADC0 */
  ADCSRA |= (uint8_t)(1u << ADSC);
  ++g_periods;
  fw_board_stand_inputs(&in);
  fw_stand_tick(&g_stand, &in, 1000000ul / FW_SAMPLE_RATE_HZ,
                (uint8_t) !(PORTA & (OUT_DRIVE | OUT_LOOP)));
  ApplyMotors();
}

ISR(ADC_vect) {
  const uint16_t code = ADC;
  if (!(ADMUX & 0x07u)) {
    g_code_a = code;
    ADMUX = 1; /* ADC1 */
    ADCSRA |= (uint8_t)(1u << ADSC);
  } else {
    fw_ring_push(&g_ring, g_code_a, code);
  }
}

uint64_t fw_board_ticks(void) {
  uint32_t periods;
  uint16_t count;
  uint8_t pending;
  FW_CRITICAL_BEGIN();
  periods = g_periods;
  count = TCNT1;
  /* a compare match not yet served: the counter has restarted */
  pending = (uint8_t)(TIFR1 & (1u << OCF1A));
  if (pending) count = TCNT1;
  FW_CRITICAL_END();
  if (pending) ++periods;
  return (uint64_t)periods * PERIOD_TICKS + count;
}

/* --- the gyro's electronics */

void fw_board_set_gyro(uint8_t drive_on, uint8_t loop_closed) {
  FW_CRITICAL_BEGIN();
  PORTA = (uint8_t)((PORTA & (uint8_t) ~(OUT_DRIVE | OUT_LOOP)) | (drive_on ? OUT_DRIVE : 0) |
                    (loop_closed ? OUT_LOOP : 0));
  FW_CRITICAL_END();
}

uint8_t fw_board_gyro_inputs(void) {
  const uint8_t l = (uint8_t)~PINL;
  return (uint8_t)(((l & IN_SPUN) ? FW_IN_SPUN : 0) | ((l & IN_STOP) ? FW_IN_ROTOR_STOP : 0) |
                   ((l & IN_SAT) ? FW_IN_SATURATED : 0));
}

/* --- start-up */

static void Serial(char* out, const uint8_t* eeprom_at, const char* fallback) {
  uint8_t i;
  eeprom_read_block(out, eeprom_at, FW_SERIAL_CHARS);
  out[FW_SERIAL_CHARS] = 0;
  for (i = 0; i < FW_SERIAL_CHARS && out[i]; ++i)
    if (out[i] < ' ' || out[i] > '~' || out[i] == ',') break;
  if (i == 0 || (i < FW_SERIAL_CHARS && out[i])) strcpy(out, fallback);
}

static void Identity(void) {
  char magic[4];
  eeprom_read_block(magic, (const void*)0, 4);
  if (memcmp(magic, "DTG1", 4) == 0) {
    Serial(g_config.stand_serial, (const uint8_t*)4, FW_DEFAULT_STAND_SERIAL);
    Serial(g_config.gyro_serial, (const uint8_t*)20, FW_DEFAULT_GYRO_SERIAL);
  } else {
    strcpy(g_config.stand_serial, FW_DEFAULT_STAND_SERIAL);
    strcpy(g_config.gyro_serial, FW_DEFAULT_GYRO_SERIAL);
  }
}

const fw_config* board_init(void) {
  fw_stand_inputs in;
  /* outputs low (drive off, loop open, motors off) before they are outputs */
  PORTA = 0;
  DDRA = (uint8_t)(OUT_DRIVE | OUT_LOOP | OUT_XI_RUN | OUT_XI_DIR | OUT_Z_RUN | OUT_Z_DIR);
  DDRC = 0;
  PORTC = 0xFF; /* pull-ups */
  DDRL &= (uint8_t) ~(IN_SPUN | IN_STOP | IN_SAT);
  PORTL |= (uint8_t)(IN_SPUN | IN_STOP | IN_SAT);

  /* USART0: 115200 8N1, double speed (UBRR 16: 117647 baud, +2.1 %, as the Arduino core) */
  UCSR0A = (uint8_t)(1u << U2X0);
  UBRR0 = (uint16_t)((F_CPU / (8ul * FW_BAUD)) - 1ul);
  UCSR0C = (uint8_t)((1u << UCSZ01) | (1u << UCSZ00));
  UCSR0B = (uint8_t)((1u << RXEN0) | (1u << TXEN0) | (1u << RXCIE0));

  /* ADC: AREF, clk/128 (125 kHz), interrupt on completion; ADC0 and ADC1 digital inputs off */
  DIDR0 = 0x03;
  ADMUX = 0;
  ADCSRA = (uint8_t)((1u << ADEN) | (1u << ADIE) | (1u << ADPS2) | (1u << ADPS1) | (1u << ADPS0));

  Identity();
  g_config.tick_hz = FW_TICK_HZ;
  g_config.sample_rate_hz = FW_SAMPLE_RATE_HZ;
  g_config.index_step_us = FW_INDEX_STEP_US;
  g_config.spin_up_us = FW_SPIN_UP_US;
  g_config.spin_up_timeout_s = FW_SPIN_UP_TIMEOUT_S;
  g_config.stall_s = FW_STALL_S;
  g_config.zero_code = FW_ADC_ZERO_CODE;
  g_config.lsb_exp2 = FW_ADC_LSB_EXP2;
  fw_ring_init(&g_ring, g_slots, FW_RING_SLOTS, FW_RING_GUARD);
  fw_board_stand_inputs(&in);
  fw_stand_init(&g_stand, (uint32_t)FW_STALL_S * 1000000ul, &in);

  /* Timer1: CTC at the sample rate from clk/64 */
  TCCR1A = 0;
  TCNT1 = 0;
  OCR1A = (uint16_t)(PERIOD_TICKS - 1u);
  TIMSK1 = (uint8_t)(1u << OCIE1A);
  TCCR1B = (uint8_t)((1u << WGM12) | (1u << CS11) | (1u << CS10));
  set_sleep_mode(SLEEP_MODE_IDLE);
  return &g_config;
}

void board_idle(void) {
  /* sleep unless a byte came in meanwhile; the next interrupt (a byte, a sample) wakes */
  cli();
  if (g_rx_head == g_rx_tail) {
    sleep_enable();
    sei();
    sleep_cpu();
    sleep_disable();
  }
  sei();
}
