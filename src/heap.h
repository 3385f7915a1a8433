/* Indexed 4-ary min-heap over a fixed set of item ids, with O(log n) update
 * and removal of any item. A key is 64 bits whose low 32 bits are the item
 * id itself (build keys with mdc__heap_key): ties then break by id, and the
 * heap needs no separate item array. */
#ifndef MDC_HEAP_H
#define MDC_HEAP_H

#include "internal.h"

typedef struct mdc__heap {
    uint64_t *key;  /* key of heap slot i; its low 32 bits are the item */
    uint32_t *pos;  /* heap slot of each item, or UINT32_MAX when absent */
    size_t size;
    size_t capacity; /* number of item ids */
} mdc__heap;

/* Allocates a heap for items 0 .. capacity-1; 0 on failure. */
int mdc__heap_init(const mdc__alloc *al, mdc__heap *h, size_t capacity);
void mdc__heap_free(const mdc__alloc *al, mdc__heap *h);
/* Appends without ordering; call mdc__heap_build once after the appends. */
void mdc__heap_append(mdc__heap *h, uint64_t key);
void mdc__heap_build(mdc__heap *h);
void mdc__heap_push(mdc__heap *h, uint64_t key);
/* Removes and returns the item with the least key; the heap must not be
 * empty. *key_out (may be NULL) receives its key. */
uint32_t mdc__heap_pop(mdc__heap *h, uint64_t *key_out);
/* Changes the key of an item in the heap (the item is key's low bits). */
void mdc__heap_update(mdc__heap *h, uint64_t key);
/* Removes an item if present. */
void mdc__heap_remove(mdc__heap *h, uint32_t item);

static inline uint64_t mdc__heap_key(uint32_t priority, uint32_t item)
{
    return ((uint64_t)priority << 32) | item;
}

static inline int mdc__heap_contains(const mdc__heap *h, uint32_t item)
{
    return h->pos[item] != UINT32_MAX;
}

#endif /* MDC_HEAP_H */
