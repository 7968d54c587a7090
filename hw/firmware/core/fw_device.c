#include "fw_device.h"

#include "fw_board.h"
#include "fw_f64.h"
#include "fw_port.h"

/* The command table of docs/protocol.md. */
enum {
  kIdn = 0,
  kRst,
  kCls,
  kOpc,
  kSystErr,
  kSystTime,
  kSystTiming,
  kStandMove,
  kStandPos,
  kStandLock,
  kStandMot,
  kGyroDrive,
  kGyroLoop,
  kGyroStat,
  kDataRate,
  kDataNext,
  kDataDepth,
  kDataFetch,
  kCommandCount
};

static const char kHIdn[] FW_FLASH = "*IDN?";
static const char kHRst[] FW_FLASH = "*RST";
static const char kHCls[] FW_FLASH = "*CLS";
static const char kHOpc[] FW_FLASH = "*OPC?";
static const char kHSystErr[] FW_FLASH = "SYST:ERR?";
static const char kHSystTime[] FW_FLASH = "SYST:TIME?";
static const char kHSystTiming[] FW_FLASH = "SYST:TIMING?";
static const char kHStandMove[] FW_FLASH = "STAND:MOVE";
static const char kHStandPos[] FW_FLASH = "STAND:POS?";
static const char kHStandLock[] FW_FLASH = "STAND:LOCK?";
static const char kHStandMot[] FW_FLASH = "STAND:MOT?";
static const char kHGyroDrive[] FW_FLASH = "GYRO:DRIVE";
static const char kHGyroLoop[] FW_FLASH = "GYRO:LOOP";
static const char kHGyroStat[] FW_FLASH = "GYRO:STAT?";
static const char kHDataRate[] FW_FLASH = "DATA:RATE?";
static const char kHDataNext[] FW_FLASH = "DATA:NEXT?";
static const char kHDataDepth[] FW_FLASH = "DATA:DEPTH?";
static const char kHDataFetch[] FW_FLASH = "DATA:FETCH?";

static const char* const kHeaders[kCommandCount] FW_FLASH = {
    kHIdn,        kHRst,       kHCls,      kHOpc,       kHSystErr,   kHSystTime,
    kHSystTiming, kHStandMove, kHStandPos, kHStandLock, kHStandMot,  kHGyroDrive,
    kHGyroLoop,   kHGyroStat,  kHDataRate, kHDataNext,  kHDataDepth, kHDataFetch,
};

static const char kXi[] FW_FLASH = "XI";
static const char kZ[] FW_FLASH = "Z";
static const char kOn[] FW_FLASH = "ON";
static const char kOff[] FW_FLASH = "OFF";
static const char kClosed[] FW_FLASH = "CLOSED";
static const char kOpen[] FW_FLASH = "OPEN";
static const char kIdle[] FW_FLASH = "IDLE";
static const char kMoving[] FW_FLASH = "MOVING";
static const char kStalled[] FW_FLASH = "STALLED";
static const char kMakerModel[] FW_FLASH = "DTGLAB,DTG-STAND-FW,";
static const char kNoError[] FW_FLASH = "0,\"No error\"";

static void Put(void* context, uint8_t byte) {
  (void)context;
  fw_board_putc(byte);
}

static uint8_t Lookup(const fw_command* c) {
  uint8_t id, i;
  if (c->header_long) return kCommandCount;
  for (id = 0; id < kCommandCount; ++id) {
    const char* name = (const char*)FW_FLASH_POINTER(&kHeaders[id]);
    /* a header may hold any byte, NUL too: a name's end never matches */
    for (i = 0; i < c->header_length; ++i) {
      const uint8_t n = FW_FLASH_BYTE(name + i);
      if (!n || (uint8_t)c->header[i] != n) break;
    }
    if (i == c->header_length && FW_FLASH_BYTE(name + i) == 0) return id;
  }
  return kCommandCount;
}

/* --- replies */

static void LineFlash(fw_device* dev, const char* flash_text) {
  fw_out_begin(&dev->out);
  fw_out_flash(&dev->out, flash_text);
  fw_out_end(&dev->out);
}

static void Ok(fw_device* dev) {
  fw_out_begin(&dev->out);
  fw_out_text(&dev->out, "OK");
  fw_out_end(&dev->out);
}

static void Flag(fw_device* dev, uint8_t v) {
  fw_out_begin(&dev->out);
  fw_out_byte(&dev->out, v ? '1' : '0');
  fw_out_end(&dev->out);
}

static void Number(fw_device* dev, uint64_t value) {
  fw_out_begin(&dev->out);
  fw_out_u64(&dev->out, value);
  fw_out_end(&dev->out);
}

static void ErrorReply(fw_device* dev, const fw_error* e) {
  fw_errq_push(&dev->errors, e);
  fw_out_begin(&dev->out);
  fw_out_text(&dev->out, "ERR ");
  fw_error_write(&dev->out, e);
  fw_out_end(&dev->out);
}

static void Error0(fw_device* dev, uint8_t message) {
  fw_error e;
  e.message = message;
  e.text_length = 0;
  e.arg.number[0] = 0;
  e.arg.number[1] = 0;
  ErrorReply(dev, &e);
}

static void Error2(fw_device* dev, uint8_t message, uint64_t a, uint64_t b) {
  fw_error e;
  e.message = message;
  e.text_length = 0;
  e.arg.number[0] = a;
  e.arg.number[1] = b;
  ErrorReply(dev, &e);
}

static void UndefinedHeader(fw_device* dev, const fw_command* c) {
  fw_error e;
  uint8_t i;
  e.message = FW_MSG_UNDEFINED_HEADER;
  for (i = 0; i < c->header_length; ++i) e.arg.text[i] = c->header[i];
  if (c->header_long)
    for (; i < c->header_length + 3; ++i) e.arg.text[i] = '.';
  e.text_length = i;
  ErrorReply(dev, &e);
}

/* --- state */

void fw_device_reset(fw_device* dev) {
  dev->loop_closed = 0;
  dev->drive_on = 0;
  fw_board_set_gyro(0, 0);
  fw_stand_stop(dev->stand);
  dev->spin_pending = 0;
  dev->spin_failed = 0;
  dev->wait = FW_WAIT_NONE;
}

void fw_device_init(fw_device* dev, const fw_config* config, fw_ring* ring, fw_stand* stand) {
  dev->config = config;
  dev->ring = ring;
  dev->stand = stand;
  dev->out.put = Put;
  dev->out.context = dev;
  dev->out.crc = 0;
  fw_line_init(&dev->line);
  fw_errq_clear(&dev->errors);
  fw_device_reset(dev);
}

static uint8_t Spun(void) { return (uint8_t)((fw_board_gyro_inputs() & FW_IN_SPUN) != 0); }

/* --- commands */

static void Idn(fw_device* dev) {
  fw_out_begin(&dev->out);
  fw_out_flash(&dev->out, kMakerModel);
  fw_out_text(&dev->out, dev->config->stand_serial);
  fw_out_byte(&dev->out, ',');
  fw_out_text(&dev->out, dev->config->gyro_serial);
  fw_out_end(&dev->out);
}

static void SystErr(fw_device* dev) {
  fw_error e;
  if (!fw_errq_pop(&dev->errors, &e)) {
    LineFlash(dev, kNoError);
    return;
  }
  fw_out_begin(&dev->out);
  fw_error_write(&dev->out, &e);
  fw_out_end(&dev->out);
}

static void Fixed(fw_device* dev, uint64_t value, uint32_t scale) {
  fw_out_begin(&dev->out);
  fw_out_fixed9(&dev->out, value, scale);
  fw_out_end(&dev->out);
}

static void Timing(fw_device* dev) {
  fw_out_begin(&dev->out);
  fw_out_fixed9(&dev->out, dev->config->index_step_us, 1000000ul);
  fw_out_byte(&dev->out, ',');
  fw_out_fixed9(&dev->out, dev->config->spin_up_us, 1000000ul);
  fw_out_end(&dev->out);
}

static void StandMove(fw_device* dev, const fw_command* c) {
  uint8_t axis;
  int64_t index;
  if (c->arg_count != 2) {
    Error0(dev, FW_MSG_MOVE_MISSING);
    return;
  }
  if (fw_arg_is(&c->args[0], kXi))
    axis = FW_XI;
  else if (fw_arg_is(&c->args[0], kZ))
    axis = FW_Z;
  else
    axis = 2;
  if (axis == 2 || !fw_arg_integer(&c->args[1], &index)) {
    Error0(dev, FW_MSG_MOVE_TYPE);
    return;
  }
  if ((axis == FW_XI && (index < FW_XI_MIN || index > FW_XI_MAX)) ||
      (axis == FW_Z && (index < 0 || index >= FW_Z_SLOTS))) {
    Error0(dev, FW_MSG_INDEX_RANGE);
    return;
  }
  if (axis == FW_XI && (dev->drive_on || dev->loop_closed)) {
    Error0(dev, FW_MSG_XI_INTERLOCK);
    return;
  }
  fw_stand_move(dev->stand, axis, (int8_t)index);
  Ok(dev);
}

static void StandPos(fw_device* dev) {
  fw_stand_inputs in;
  fw_board_stand_inputs(&in);
  fw_out_begin(&dev->out);
  if (in.locked[FW_XI])
    fw_out_i32(&dev->out, fw_stand_index_of_code(FW_XI, (uint8_t)(in.code[FW_XI] & 7u)));
  else
    fw_out_u64(&dev->out, FW_NO_CODE);
  fw_out_byte(&dev->out, ',');
  fw_out_u64(&dev->out, in.locked[FW_Z] ? (uint64_t)(in.code[FW_Z] & 7u) : FW_NO_CODE);
  fw_out_end(&dev->out);
}

static void StandLock(fw_device* dev) {
  fw_stand_inputs in;
  fw_board_stand_inputs(&in);
  Flag(dev, (uint8_t)(in.locked[FW_XI] && in.locked[FW_Z]));
}

static void StandMot(fw_device* dev, const fw_command* c) {
  uint8_t axis = 2, phase;
  if (c->arg_count == 1 && fw_arg_is(&c->args[0], kXi)) axis = FW_XI;
  if (c->arg_count == 1 && fw_arg_is(&c->args[0], kZ)) axis = FW_Z;
  if (axis == 2) {
    Error0(dev, FW_MSG_MOT_MISSING);
    return;
  }
  phase = fw_stand_phase(dev->stand, axis);
  LineFlash(dev, phase == FW_AXIS_IDLE ? kIdle : phase == FW_AXIS_STALLED ? kStalled : kMoving);
}

static void GyroDrive(fw_device* dev, const fw_command* c) {
  const uint8_t on = (uint8_t)(c->arg_count == 1 && fw_arg_is(&c->args[0], kOn));
  const uint8_t off = (uint8_t)(c->arg_count == 1 && fw_arg_is(&c->args[0], kOff));
  if (!on && !off) {
    Error0(dev, FW_MSG_DRIVE_TYPE);
    return;
  }
  if (on && fw_stand_xi_busy(dev->stand)) {
    Error0(dev, FW_MSG_SWITCH_INTERLOCK);
    return;
  }
  if (on && !dev->drive_on) dev->spin_start_ticks = fw_board_ticks();
  dev->drive_on = on;
  dev->spin_pending = on; /* *OPC? waits for the spin-up, re-issued or not */
  dev->spin_failed = 0;
  fw_board_set_gyro(dev->drive_on, dev->loop_closed);
  Ok(dev);
}

static void GyroLoop(fw_device* dev, const fw_command* c) {
  const uint8_t closed = (uint8_t)(c->arg_count == 1 && fw_arg_is(&c->args[0], kClosed));
  const uint8_t open = (uint8_t)(c->arg_count == 1 && fw_arg_is(&c->args[0], kOpen));
  if (!closed && !open) {
    Error0(dev, FW_MSG_LOOP_TYPE);
    return;
  }
  if (closed && fw_stand_xi_busy(dev->stand)) {
    Error0(dev, FW_MSG_SWITCH_INTERLOCK);
    return;
  }
  dev->loop_closed = closed;
  fw_board_set_gyro(dev->drive_on, dev->loop_closed);
  Ok(dev);
}

static void GyroStat(fw_device* dev) {
  const uint8_t in = fw_board_gyro_inputs();
  fw_out_begin(&dev->out);
  fw_out_byte(&dev->out, dev->drive_on ? '1' : '0');
  fw_out_byte(&dev->out, ',');
  fw_out_byte(&dev->out, (dev->drive_on && (in & FW_IN_SPUN)) ? '1' : '0');
  fw_out_byte(&dev->out, ',');
  fw_out_byte(&dev->out, dev->loop_closed ? '1' : '0');
  fw_out_byte(&dev->out, ',');
  fw_out_byte(&dev->out, (in & FW_IN_ROTOR_STOP) ? '1' : '0');
  fw_out_byte(&dev->out, ',');
  fw_out_byte(&dev->out, (in & FW_IN_SATURATED) ? '1' : '0');
  fw_out_end(&dev->out);
}

/* --- *OPC?: waits for the moves and the spin-up; their failure is its reply */

static uint8_t OpcDone(fw_device* dev) {
  uint8_t a;
  for (a = 0; a < 2; ++a) {
    const uint8_t p = fw_stand_phase(dev->stand, a);
    if (p == FW_AXIS_RUNNING || p == FW_AXIS_SETTLING) return 0;
  }
  if (dev->spin_pending && !Spun()) {
    const uint64_t limit = (uint64_t)dev->config->spin_up_timeout_s * dev->config->tick_hz;
    if (fw_board_ticks() - dev->spin_start_ticks < limit) return 0;
    dev->spin_pending = 0;
    dev->spin_failed = 1;
  }
  return 1;
}

static void OpcReply(fw_device* dev) {
  uint8_t a;
  for (a = 0; a < 2; ++a) {
    const uint8_t fault = fw_stand_take_fault(dev->stand, a);
    if (fault == FW_FAULT_STALL) {
      Error2(dev, FW_MSG_STALLED, a, dev->config->stall_s);
      return;
    }
    if (fault == FW_FAULT_INTERLOCK) {
      Error0(dev, FW_MSG_INTERLOCK_STOP);
      return;
    }
  }
  if (dev->spin_failed) {
    dev->spin_failed = 0;
    Error2(dev, FW_MSG_SPIN_UP, dev->config->spin_up_timeout_s, 0);
    return;
  }
  dev->spin_pending = 0;
  Flag(dev, 1);
}

/* --- DATA:FETCH? (docs/protocol.md, DATA:FETCH?) */

static void Stale(fw_device* dev, uint64_t first, uint64_t oldest) {
  Error2(dev, FW_MSG_STALE, first, oldest);
}

static void FetchStart(fw_device* dev, const fw_command* c) {
  int64_t first = 0, min_count = 0, max_count = 0;
  if (c->arg_count != 3 || !fw_arg_integer(&c->args[0], &first) ||
      !fw_arg_integer(&c->args[1], &min_count) || !fw_arg_integer(&c->args[2], &max_count) ||
      first < 0 || min_count < 0 || max_count < min_count || max_count > (int64_t)FW_FETCH_MAX) {
    Error0(dev, FW_MSG_FETCH_ARGS);
    return;
  }
  if ((uint64_t)first > fw_ring_next(dev->ring) + FW_FETCH_MAX) {
    Error0(dev, FW_MSG_FETCH_AHEAD);
    return;
  }
  if ((uint64_t)min_count > dev->ring->capacity) {
    Error2(dev, FW_MSG_FETCH_MIN_CAP, dev->ring->capacity, 0);
    return;
  }
  if ((uint64_t)first < fw_ring_oldest(dev->ring)) {
    Stale(dev, (uint64_t)first, fw_ring_oldest(dev->ring));
    return;
  }
  dev->fetch_first = (uint64_t)first;
  dev->fetch_min = (uint32_t)min_count;
  dev->fetch_max = (uint32_t)max_count;
  dev->wait = FW_WAIT_FETCH;
}

static void Record(fw_device* dev, uint64_t seq, uint16_t a, uint16_t b) {
  const fw_config* k = dev->config;
  fw_out_le64(&dev->out, seq);
  fw_out_le64(&dev->out, fw_f64_from_ratio(seq + 1u, k->sample_rate_hz));
  /* (code + 1/2 - zero) 2^e = (2 code + 1 - 2 zero) 2^(e-1): exact */
  fw_out_le64(&dev->out,
              fw_f64_from_int_pow2((int32_t)(2 * (int32_t)a + 1 - 2 * (int32_t)k->zero_code),
                                   (int16_t)(k->lsb_exp2 - 1)));
  fw_out_le64(&dev->out,
              fw_f64_from_int_pow2((int32_t)(2 * (int32_t)b + 1 - 2 * (int32_t)k->zero_code),
                                   (int16_t)(k->lsb_exp2 - 1)));
}

/* 1 when the fetch has its reply */
static uint8_t FetchContinue(fw_device* dev) {
  const uint64_t first = dev->fetch_first;
  uint64_t next = fw_ring_next(dev->ring), oldest, count, i;
  uint8_t lost = 0;
  if (next < first + dev->fetch_min) return 0;
  fw_ring_discard_before(dev->ring, first);
  oldest = fw_ring_oldest(dev->ring);
  if (first < oldest) {
    Stale(dev, first, oldest);
    return 1;
  }
  count = next > first ? next - first : 0;
  if (count > dev->fetch_max) count = dev->fetch_max;
  fw_out_block_begin(&dev->out, (uint32_t)(count * 32u));
  for (i = 0; i < count; ++i) {
    uint16_t a = 0, b = 0;
    /* a record overwritten while the block streamed out (a line slower than the samples):
     * the block goes out whole, but with a CRC that fails, so the host never stores it */
    if (!fw_ring_read(dev->ring, first + i, &a, &b)) lost = 1;
    Record(dev, first + i, a, b);
  }
  if (lost) dev->out.crc = (uint16_t)~dev->out.crc;
  fw_out_end(&dev->out);
  return 1;
}

/* --- dispatch */

static void Execute(fw_device* dev, const fw_command* c) {
  switch (Lookup(c)) {
    case kIdn:
      Idn(dev);
      break;
    case kRst:
      fw_device_reset(dev);
      Ok(dev);
      break;
    case kCls:
      fw_errq_clear(&dev->errors);
      Ok(dev);
      break;
    case kOpc:
      dev->wait = FW_WAIT_OPC;
      break;
    case kSystErr:
      SystErr(dev);
      break;
    case kSystTime:
      Fixed(dev, fw_board_ticks(), dev->config->tick_hz);
      break;
    case kSystTiming:
      Timing(dev);
      break;
    case kStandMove:
      StandMove(dev, c);
      break;
    case kStandPos:
      StandPos(dev);
      break;
    case kStandLock:
      StandLock(dev);
      break;
    case kStandMot:
      StandMot(dev, c);
      break;
    case kGyroDrive:
      GyroDrive(dev, c);
      break;
    case kGyroLoop:
      GyroLoop(dev, c);
      break;
    case kGyroStat:
      GyroStat(dev);
      break;
    case kDataRate:
      Fixed(dev, dev->config->sample_rate_hz, 1);
      break;
    case kDataNext:
      Number(dev, fw_ring_next(dev->ring));
      break;
    case kDataDepth:
      Number(dev, dev->ring->capacity);
      break;
    case kDataFetch:
      FetchStart(dev, c);
      break;
    default:
      UndefinedHeader(dev, c);
      break;
  }
}

uint8_t fw_device_poll(fw_device* dev) {
  int16_t c;
  uint8_t event;
  if (dev->wait == FW_WAIT_OPC) {
    if (!OpcDone(dev)) return 0;
    dev->wait = FW_WAIT_NONE;
    OpcReply(dev);
    return 1;
  }
  if (dev->wait == FW_WAIT_FETCH) {
    if (!FetchContinue(dev)) return 0;
    dev->wait = FW_WAIT_NONE;
    return 1;
  }
  c = fw_board_getc();
  if (c < 0) return 0;
  event = fw_line_feed(&dev->line, (uint8_t)c);
  if (event == FW_LINE_TOO_LONG) Error0(dev, FW_MSG_TOO_LONG);
  if (event == FW_LINE_COMMAND) Execute(dev, &dev->line.command);
  return 1;
}
