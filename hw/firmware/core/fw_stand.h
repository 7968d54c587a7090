/* The stand's two Geneva drives under the firmware's control (docs/physics.md section 13,
 * docs/firmware.md): a move runs the axis's motor towards the target index and switches it off
 * when the lock sensor shows the cross locked and the microswitch code shows the target; the
 * crank then coasts into the dwell. The frame (xi) turns within -3..3 (codes 5..7 are -3..-1), the
 * platform (z) the shorter way round its 8 slots, as the reference device's stand does.
 *
 *   settling  after the motor is switched off the braked motor still turns for a moment; the
 *             move is done (STAND:MOT? IDLE, *OPC?) FW_SETTLE_US later, so that nothing sees the
 *             frame still while it turns
 *   stall     a running motor whose lock sensor does not change for stall_us has stalled: motor
 *             off, STAND:MOT? STALLED, -240 to the next *OPC?
 *   interlock the safety rule of docs/protocol.md, once more at the motor: the xi motor runs only
 *             while the board reports the drive off and the loop open (`xi_allowed`)
 *
 * fw_stand_tick is the control step: the board calls it from its sampling interrupt with the
 * sensors read and applies the motor directions it leaves in axis[].direction. fw_stand_move and
 * fw_stand_stop run in the main loop, in the board's critical section. */
#ifndef DTG_FW_STAND_H
#define DTG_FW_STAND_H

#include <stdint.h>

enum { FW_XI = 0, FW_Z = 1 };
enum { FW_XI_MIN = -3, FW_XI_MAX = 3, FW_Z_SLOTS = 8 };
/* STAND:POS? between positions (no microswitch code) */
enum { FW_NO_CODE = 99 };

typedef enum {
  FW_AXIS_IDLE = 0,
  FW_AXIS_RUNNING, /* motor on, towards the target */
  FW_AXIS_SETTLING,
  FW_AXIS_STALLED
} fw_axis_phase;

typedef enum { FW_FAULT_NONE = 0, FW_FAULT_STALL, FW_FAULT_INTERLOCK } fw_axis_fault;

typedef struct fw_stand_inputs {
  uint8_t locked[2]; /* the cross is held by the locking disc */
  uint8_t code[2];   /* the microswitch code 0..7, meaningful while locked */
} fw_stand_inputs;

typedef struct fw_axis_state {
  uint8_t phase;
  uint8_t fault;    /* of the last move, until fw_stand_take_fault */
  int8_t target;    /* index */
  int8_t direction; /* the motor: -1, 0, +1 */
  int8_t last_index;
  uint8_t last_locked;
  uint8_t ran;        /* the motor ran during this move */
  uint32_t quiet_us;  /* since the lock sensor last changed */
  uint32_t settle_us; /* since the motor was switched off at the target */
} fw_axis_state;

typedef struct fw_stand {
  volatile fw_axis_state axis[2];
  uint32_t stall_us;
  uint32_t settle_us;
} fw_stand;

#define FW_SETTLE_US 1000000ul

void fw_stand_init(fw_stand* stand, uint32_t stall_us, const fw_stand_inputs* now);
/* main loop */
void fw_stand_move(fw_stand* stand, uint8_t axis, int8_t target);
/* both motors off, moves dropped (reset); an axis whose motor ran settles first */
void fw_stand_stop(fw_stand* stand);
uint8_t fw_stand_phase(const fw_stand* stand, uint8_t axis);
uint8_t fw_stand_take_fault(fw_stand* stand, uint8_t axis);
/* the frame is turning or may still turn: a move not done */
uint8_t fw_stand_xi_busy(const fw_stand* stand);
/* interrupt */
void fw_stand_tick(fw_stand* stand, const fw_stand_inputs* in, uint32_t dt_us, uint8_t xi_allowed);

/* the index a locked axis's code means: xi codes 5..7 are -3..-1 */
int8_t fw_stand_index_of_code(uint8_t axis, uint8_t code);

#endif
