#include <math.h>
#include <string.h>

#include "fw_board.h"
#include "fw_host.h"
#include DTG_FW_BOARD_CONFIG

#define TICK_HZ 250000u
#define QUEUE_BYTES 65536u

static struct {
  fw_host_options o;
  fw_config config;
  fw_ring ring;
  fw_stand stand;
  fw_device device;
  uint8_t slots[FW_HOST_MAX_SLOTS * FW_RING_SLOT_BYTES];
  uint64_t ticks;
  uint32_t period_ticks;
  fw_host_sink sink;
  void* sink_context;
  fw_host_sampler sampler;
  void* sampler_context;
  uint8_t queue[QUEUE_BYTES];
  size_t head, tail;
  uint8_t drive_on, loop_closed;
  double drive_on_s;
  double crank[2]; /* indices */
  uint8_t jammed[2];
  uint8_t rotor_stop, saturated;
  long unsafe_steps;
} b;

/* the ATmega2560 board's figures (the chip's board_config.h, named by the build) */
void fw_host_default_options(fw_host_options* o) {
  o->sample_rate_hz = FW_SAMPLE_RATE_HZ;
  o->ring_slots = FW_RING_SLOTS;
  o->ring_guard = FW_RING_GUARD;
  o->index_step_s = FW_INDEX_STEP_US / 1e6;
  o->spin_up_s = FW_SPIN_UP_US / 1e6;
  o->xi_index = 0;
  o->z_index = 0;
}

static void DefaultSampler(void* context, uint64_t seq, uint16_t* a, uint16_t* b_) {
  (void)context;
  (void)seq;
  *a = 512;
  *b_ = 512;
}

static double Now_s(void) { return (double)b.ticks / TICK_HZ; }

/* the dwell: within 225/2 deg of crank either side of a position */
static uint8_t Locked(uint8_t axis) {
  const double off = b.crank[axis] - floor(b.crank[axis] + 0.5);
  return (uint8_t)(fabs(off) <= 112.5 / 360.0);
}

void fw_board_stand_inputs(fw_stand_inputs* in) {
  uint8_t a;
  for (a = 0; a < 2; ++a) {
    const long index = (long)floor(b.crank[a] + 0.5);
    in->locked[a] = Locked(a);
    in->code[a] = (uint8_t)(((index % 8) + 8) % 8);
  }
}

uint64_t fw_board_ticks(void) { return b.ticks; }

void fw_board_set_gyro(uint8_t drive_on, uint8_t loop_closed) {
  if (drive_on && !b.drive_on) b.drive_on_s = Now_s();
  b.drive_on = drive_on;
  b.loop_closed = loop_closed;
}

uint8_t fw_board_gyro_inputs(void) {
  uint8_t in = 0;
  if (b.drive_on && Now_s() - b.drive_on_s >= b.o.spin_up_s) in |= FW_IN_SPUN;
  if (b.rotor_stop) in |= FW_IN_ROTOR_STOP;
  if (b.saturated) in |= FW_IN_SATURATED;
  return in;
}

int16_t fw_board_getc(void) {
  uint8_t c;
  if (b.head == b.tail) return -1;
  c = b.queue[b.head];
  b.head = (b.head + 1) % QUEUE_BYTES;
  return c;
}

void fw_board_putc(uint8_t byte) {
  if (b.sink) b.sink(b.sink_context, byte);
}

/* One sample period: the board's timer interrupt. */
static void Interrupt(void) {
  fw_stand_inputs in;
  uint16_t code_a, code_b;
  uint8_t a;
  const double dt_s = (double)b.period_ticks / TICK_HZ;
  b.ticks += b.period_ticks;
  b.sampler(b.sampler_context, b.ring.next, &code_a, &code_b);
  fw_ring_push(&b.ring, code_a, code_b);
  fw_board_stand_inputs(&in);
  fw_stand_tick(&b.stand, &in, b.period_ticks * (1000000u / TICK_HZ),
                (uint8_t)(!b.drive_on && !b.loop_closed));
  for (a = 0; a < 2; ++a) {
    const int8_t dir = b.stand.axis[a].direction;
    if (dir && !b.jammed[a]) {
      b.crank[a] += dir * dt_s / b.o.index_step_s;
      if (a == FW_XI && (b.drive_on || b.loop_closed)) ++b.unsafe_steps;
    }
  }
}

void fw_host_start(const fw_host_options* o, fw_host_sink sink, void* sink_context) {
  fw_stand_inputs in;
  memset(&b, 0, sizeof b);
  b.o = *o;
  if (b.o.ring_slots > FW_HOST_MAX_SLOTS) b.o.ring_slots = FW_HOST_MAX_SLOTS;
  b.sink = sink;
  b.sink_context = sink_context;
  b.sampler = DefaultSampler;
  b.period_ticks = TICK_HZ / o->sample_rate_hz;
  b.crank[FW_XI] = o->xi_index;
  b.crank[FW_Z] = o->z_index;
  strcpy(b.config.stand_serial, "HOST-STAND-1");
  strcpy(b.config.gyro_serial, "HOST-GYRO-1");
  b.config.tick_hz = TICK_HZ;
  b.config.sample_rate_hz = o->sample_rate_hz;
  b.config.index_step_us = (uint32_t)(o->index_step_s * 1e6 + 0.5);
  b.config.spin_up_us = (uint32_t)(o->spin_up_s * 1e6 + 0.5);
  b.config.spin_up_timeout_s = FW_SPIN_UP_TIMEOUT_S;
  b.config.stall_s = FW_STALL_S;
  b.config.zero_code = FW_ADC_ZERO_CODE;
  b.config.lsb_exp2 = FW_ADC_LSB_EXP2;
  fw_ring_init(&b.ring, b.slots, b.o.ring_slots, b.o.ring_guard);
  fw_board_stand_inputs(&in);
  fw_stand_init(&b.stand, (uint32_t)b.config.stall_s * 1000000ul, &in);
  fw_device_init(&b.device, &b.config, &b.ring, &b.stand);
}

void fw_host_set_sampler(fw_host_sampler sampler, void* context) {
  b.sampler = sampler ? sampler : DefaultSampler;
  b.sampler_context = context;
}

void fw_host_feed(const uint8_t* bytes, size_t count) {
  size_t i;
  for (i = 0; i < count; ++i) {
    const size_t next = (b.tail + 1) % QUEUE_BYTES;
    if (next == b.head) return; /* a full receiver drops bytes, as a UART does */
    b.queue[b.tail] = bytes[i];
    b.tail = next;
  }
}

double fw_host_run(double limit_s) {
  const uint64_t start = b.ticks;
  const uint64_t limit = (uint64_t)(limit_s * TICK_HZ);
  for (;;) {
    if (fw_device_poll(&b.device)) continue;
    /* nothing to do: idle until the input is taken and nothing waits, or time is up */
    if (b.head == b.tail && b.device.wait == FW_WAIT_NONE) break;
    if (b.ticks - start >= limit) break;
    Interrupt();
  }
  return (double)(b.ticks - start) / TICK_HZ;
}

void fw_host_advance(double seconds) {
  const uint64_t end = b.ticks + (uint64_t)(seconds * TICK_HZ);
  while (b.ticks < end) {
    while (fw_device_poll(&b.device)) {
    }
    Interrupt();
  }
}

fw_device* fw_host_device(void) { return &b.device; }
double fw_host_time_s(void) { return Now_s(); }
void fw_host_jam(uint8_t axis, uint8_t jammed) { b.jammed[axis] = jammed; }
void fw_host_set_rotor_stop(uint8_t on) { b.rotor_stop = on; }
void fw_host_set_saturated(uint8_t on) { b.saturated = on; }
double fw_host_crank(uint8_t axis) { return b.crank[axis]; }
int8_t fw_host_motor(uint8_t axis) { return b.stand.axis[axis].direction; }
long fw_host_unsafe_steps(void) { return b.unsafe_steps; }
