#include "fw_ring.h"

#include "fw_port.h"

void fw_ring_init(fw_ring* ring, uint8_t* storage, uint16_t slot_count, uint16_t guard) {
  ring->slots = storage;
  ring->slot_count = slot_count;
  ring->capacity = (uint16_t)(slot_count - guard);
  ring->write_slot = 0;
  ring->next = 0;
  ring->oldest = 0;
}

void fw_ring_push(fw_ring* ring, uint16_t code_a, uint16_t code_b) {
  uint8_t* slot = ring->slots + (uint32_t)ring->write_slot * FW_RING_SLOT_BYTES;
  slot[0] = (uint8_t)code_a;
  slot[1] = (uint8_t)(((code_a >> 8) & 0x0Fu) | ((code_b & 0x0Fu) << 4));
  slot[2] = (uint8_t)(code_b >> 4);
  if (++ring->write_slot == ring->slot_count) ring->write_slot = 0;
  ++ring->next;
  if (ring->next - ring->oldest > ring->capacity) ring->oldest = ring->next - ring->capacity;
}

uint64_t fw_ring_next(const fw_ring* ring) {
  uint64_t v;
  FW_CRITICAL_BEGIN();
  v = ring->next;
  FW_CRITICAL_END();
  return v;
}

uint64_t fw_ring_oldest(const fw_ring* ring) {
  uint64_t v;
  FW_CRITICAL_BEGIN();
  v = ring->oldest;
  FW_CRITICAL_END();
  return v;
}

void fw_ring_discard_before(fw_ring* ring, uint64_t first) {
  FW_CRITICAL_BEGIN();
  if (first > ring->next) first = ring->next;
  if (first > ring->oldest) ring->oldest = first;
  FW_CRITICAL_END();
}

uint8_t fw_ring_read(const fw_ring* ring, uint64_t seq, uint16_t* code_a, uint16_t* code_b) {
  uint8_t held, b0 = 0, b1 = 0, b2 = 0;
  FW_CRITICAL_BEGIN();
  held = (uint8_t)(seq < ring->next && ring->next - seq <= ring->slot_count);
  if (held) {
    /* next - seq <= slot_count: a 16-bit distance back from the write slot */
    const uint16_t back = (uint16_t)(ring->next - seq);
    const uint16_t slot = ring->write_slot >= back
                              ? (uint16_t)(ring->write_slot - back)
                              : (uint16_t)(ring->write_slot + ring->slot_count - back);
    const uint8_t* p = ring->slots + (uint32_t)slot * FW_RING_SLOT_BYTES;
    b0 = p[0];
    b1 = p[1];
    b2 = p[2];
  }
  FW_CRITICAL_END();
  if (!held) return 0;
  *code_a = (uint16_t)(b0 | ((uint16_t)(b1 & 0x0Fu) << 8));
  *code_b = (uint16_t)((b1 >> 4) | ((uint16_t)b2 << 4));
  return 1;
}
