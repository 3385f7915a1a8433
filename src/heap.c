/* Indexed 4-ary min-heap: the priority queue of length-ordered contraction.
 * A 4-ary heap halves the depth of a binary one and keeps a node's children
 * in one cache line, which matters for the millions of updates contraction
 * makes.
 *
 * Based on: D. B. Johnson, "Priority queues with update and finding minimum
 * spanning trees", Information Processing Letters 4 (1975) (d-ary heaps). */
#include "heap.h"

#include <string.h>

#define NONE UINT32_MAX

int mdc__heap_init(const mdc__alloc *al, mdc__heap *h, size_t capacity)
{
    memset(h, 0, sizeof *h);
    h->key = (uint64_t *)mdc__malloc_array(al, capacity ? capacity : 1, sizeof(uint64_t));
    h->pos = (uint32_t *)mdc__malloc_array(al, capacity ? capacity : 1, sizeof(uint32_t));
    if (!h->key || !h->pos) {
        mdc__heap_free(al, h);
        return 0;
    }
    memset(h->pos, 0xff, (capacity ? capacity : 1) * sizeof(uint32_t));
    h->capacity = capacity;
    return 1;
}

void mdc__heap_free(const mdc__alloc *al, mdc__heap *h)
{
    mdc__free(al, h->key);
    mdc__free(al, h->pos);
    memset(h, 0, sizeof *h);
}

static void sift_up(mdc__heap *h, size_t i)
{
    uint64_t k = h->key[i];
    while (i > 0) {
        size_t p = (i - 1) >> 2;
        if (h->key[p] <= k) break;
        h->key[i] = h->key[p];
        h->pos[(uint32_t)h->key[i]] = (uint32_t)i;
        i = p;
    }
    h->key[i] = k;
    h->pos[(uint32_t)k] = (uint32_t)i;
}

static void sift_down(mdc__heap *h, size_t i)
{
    uint64_t k = h->key[i];
    const size_t n = h->size;
    for (;;) {
        size_t c = 4 * i + 1, best, end;
        uint64_t bk;
        if (c >= n) break;
        best = c;
        bk = h->key[c];
        end = c + 4 < n ? c + 4 : n;
        for (size_t j = c + 1; j < end; ++j)
            if (h->key[j] < bk) {
                bk = h->key[j];
                best = j;
            }
        if (bk >= k) break;
        h->key[i] = bk;
        h->pos[(uint32_t)bk] = (uint32_t)i;
        i = best;
    }
    h->key[i] = k;
    h->pos[(uint32_t)k] = (uint32_t)i;
}

void mdc__heap_append(mdc__heap *h, uint64_t key)
{
    h->key[h->size] = key;
    h->pos[(uint32_t)key] = (uint32_t)h->size;
    h->size++;
}

void mdc__heap_build(mdc__heap *h)
{
    if (h->size < 2) return;
    for (size_t i = (h->size - 2) / 4 + 1; i-- > 0;) sift_down(h, i);
}

void mdc__heap_push(mdc__heap *h, uint64_t key)
{
    mdc__heap_append(h, key);
    sift_up(h, h->size - 1);
}

uint32_t mdc__heap_pop(mdc__heap *h, uint64_t *key_out)
{
    uint32_t top = (uint32_t)h->key[0];
    if (key_out) *key_out = h->key[0];
    h->pos[top] = NONE;
    h->size--;
    if (h->size > 0) {
        h->key[0] = h->key[h->size];
        h->pos[(uint32_t)h->key[0]] = 0;
        sift_down(h, 0);
    }
    return top;
}

void mdc__heap_update(mdc__heap *h, uint64_t key)
{
    size_t i = h->pos[(uint32_t)key];
    uint64_t old = h->key[i];
    h->key[i] = key;
    if (key < old) sift_up(h, i);
    else if (key > old) sift_down(h, i);
}

void mdc__heap_remove(mdc__heap *h, uint32_t item)
{
    size_t i = h->pos[item];
    uint64_t old;
    if (i == NONE) return;
    h->pos[item] = NONE;
    h->size--;
    if (i == h->size) return;
    old = h->key[i];
    h->key[i] = h->key[h->size];
    h->pos[(uint32_t)h->key[i]] = (uint32_t)i;
    if (h->key[i] < old) sift_up(h, i);
    else sift_down(h, i);
}
