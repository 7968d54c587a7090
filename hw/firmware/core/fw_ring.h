/* The sample ring of docs/protocol.md (DATA:FETCH?): sample seq counts every sample since
 * power-up without gaps; the ring holds the newest `capacity` of them, OLDEST .. NEXT-1, three
 * bytes each (two 12-bit ADC codes: the seq and the time follow from the slot). A fetch discards
 * samples older than its FIRST.
 *
 * Behind the capacity the ring keeps `guard` more slots that the sampling interrupt has not yet
 * overwritten: a block that the device decided to send streams out at the line's rate while
 * sampling goes on, and a record that left the held range meanwhile is still in its slot, as long
 * as the line is faster than the samples (the board checks rate x 320 bits < baud, fw_port.h).
 *
 * fw_ring_push runs in the sampling interrupt; the other functions in the main loop, inside the
 * board's critical section (FW_CRITICAL_BEGIN / END). */
#ifndef DTG_FW_RING_H
#define DTG_FW_RING_H

#include <stdint.h>

#define FW_RING_SLOT_BYTES 3

typedef struct fw_ring {
  uint8_t* slots;      /* slot_count x FW_RING_SLOT_BYTES */
  uint16_t slot_count; /* capacity + guard */
  uint16_t capacity;   /* samples held at most (DATA:DEPTH?) */
  uint16_t write_slot; /* where sample `next` goes */
  uint64_t next;       /* seq of the next sample */
  uint64_t oldest;     /* seq of the oldest sample held; next when none */
} fw_ring;

void fw_ring_init(fw_ring* ring, uint8_t* storage, uint16_t slot_count, uint16_t guard);
void fw_ring_push(fw_ring* ring, uint16_t code_a, uint16_t code_b);

uint64_t fw_ring_next(const fw_ring* ring);
uint64_t fw_ring_oldest(const fw_ring* ring);
/* OLDEST becomes FIRST, if that is later and not beyond NEXT */
void fw_ring_discard_before(fw_ring* ring, uint64_t first);
/* 1 and the codes of sample `seq` while its slot holds it (held, or in the guard) */
uint8_t fw_ring_read(const fw_ring* ring, uint64_t seq, uint16_t* code_a, uint16_t* code_b);

#endif
