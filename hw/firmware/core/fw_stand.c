#include "fw_stand.h"

#include "fw_port.h"

int8_t fw_stand_index_of_code(uint8_t axis, uint8_t code) {
  if (axis == FW_XI && code > 4) return (int8_t)(code - 8);
  return (int8_t)code;
}

void fw_stand_init(fw_stand* stand, uint32_t stall_us, const fw_stand_inputs* now) {
  uint8_t a;
  stand->stall_us = stall_us;
  stand->settle_us = FW_SETTLE_US;
  for (a = 0; a < 2; ++a) {
    volatile fw_axis_state* s = &stand->axis[a];
    s->phase = FW_AXIS_IDLE;
    s->fault = FW_FAULT_NONE;
    s->direction = 0;
    s->last_locked = now->locked[a];
    s->last_index = fw_stand_index_of_code(a, (uint8_t)(now->code[a] & 7u));
    s->target = s->last_index;
    s->ran = 0;
    s->quiet_us = 0;
    s->settle_us = 0;
  }
}

void fw_stand_move(fw_stand* stand, uint8_t axis, int8_t target) {
  volatile fw_axis_state* s = &stand->axis[axis];
  FW_CRITICAL_BEGIN();
  s->target = target;
  s->fault = FW_FAULT_NONE;
  s->quiet_us = 0;
  if (s->phase != FW_AXIS_RUNNING) s->ran = 0;
  s->phase = FW_AXIS_RUNNING;
  FW_CRITICAL_END();
}

void fw_stand_stop(fw_stand* stand) {
  uint8_t a;
  FW_CRITICAL_BEGIN();
  for (a = 0; a < 2; ++a) {
    volatile fw_axis_state* s = &stand->axis[a];
    /* a motor that ran still turns for a moment: the axis settles as after a move, so that the
     * frame is not reported still (and the drive allowed on) while it coasts */
    if (s->direction || s->phase == FW_AXIS_SETTLING) {
      s->phase = FW_AXIS_SETTLING;
      s->settle_us = 0;
    } else {
      s->phase = FW_AXIS_IDLE;
    }
    s->direction = 0;
    s->fault = FW_FAULT_NONE;
  }
  FW_CRITICAL_END();
}

uint8_t fw_stand_phase(const fw_stand* stand, uint8_t axis) { return stand->axis[axis].phase; }

uint8_t fw_stand_take_fault(fw_stand* stand, uint8_t axis) {
  uint8_t f;
  FW_CRITICAL_BEGIN();
  f = stand->axis[axis].fault;
  stand->axis[axis].fault = FW_FAULT_NONE;
  FW_CRITICAL_END();
  return f;
}

uint8_t fw_stand_xi_busy(const fw_stand* stand) {
  const uint8_t p = stand->axis[FW_XI].phase;
  return (uint8_t)(p == FW_AXIS_RUNNING || p == FW_AXIS_SETTLING || stand->axis[FW_XI].direction);
}

/* The motor's direction from a locked position towards the target. */
static int8_t Towards(uint8_t axis, int8_t index, int8_t target) {
  if (axis == FW_Z) {
    const uint8_t d = (uint8_t)(((target - index) % FW_Z_SLOTS + FW_Z_SLOTS) % FW_Z_SLOTS);
    return d == 0 ? 0 : (d > FW_Z_SLOTS / 2 ? -1 : 1);
  }
  return target > index ? 1 : (target < index ? -1 : 0);
}

static void TickAxis(fw_stand* stand, uint8_t a, const fw_stand_inputs* in, uint32_t dt_us) {
  volatile fw_axis_state* s = &stand->axis[a];
  const uint8_t locked = in->locked[a];
  const int8_t index = fw_stand_index_of_code(a, (uint8_t)(in->code[a] & 7u));
  if (locked != s->last_locked) {
    s->last_locked = locked;
    s->quiet_us = 0;
  } else if (s->quiet_us < 0xFFFFFFFFul - dt_us) {
    s->quiet_us += dt_us;
  }
  if (locked) s->last_index = index;
  switch (s->phase) {
    case FW_AXIS_RUNNING: {
      const uint8_t at_target =
          (uint8_t)(locked &&
                    (a == FW_Z ? index == (int8_t)((s->target % 8 + 8) % 8) : index == s->target));
      if (at_target) {
        s->direction = 0;
        s->settle_us = 0;
        s->phase = s->ran ? FW_AXIS_SETTLING : FW_AXIS_IDLE;
      } else if (s->ran && s->quiet_us > stand->stall_us) {
        s->direction = 0;
        s->phase = FW_AXIS_STALLED;
        s->fault = FW_FAULT_STALL;
      } else {
        /* between positions the motor keeps its way; from a position it heads for the target */
        if (locked || !s->direction) s->direction = Towards(a, s->last_index, s->target);
        if (s->direction && !s->ran) {
          s->ran = 1;
          s->quiet_us = 0;
        }
      }
      break;
    }
    case FW_AXIS_SETTLING:
      s->settle_us += dt_us;
      if (s->settle_us >= stand->settle_us) s->phase = FW_AXIS_IDLE;
      break;
    default:
      s->direction = 0;
      break;
  }
}

void fw_stand_tick(fw_stand* stand, const fw_stand_inputs* in, uint32_t dt_us, uint8_t xi_allowed) {
  TickAxis(stand, FW_XI, in, dt_us);
  TickAxis(stand, FW_Z, in, dt_us);
  if (!xi_allowed && stand->axis[FW_XI].direction) {
    /* never reached through the commands (they refuse with -221): the last line of defence */
    stand->axis[FW_XI].direction = 0;
    stand->axis[FW_XI].phase = FW_AXIS_STALLED;
    stand->axis[FW_XI].fault = FW_FAULT_INTERLOCK;
  }
}
