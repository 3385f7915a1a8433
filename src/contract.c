/* Length-ordered edge contraction: collapses the shortest edge that still
 * has live triangles to its midpoint until no triangle is left, keeping the
 * associated triangle list (ATL) of every edge, freezing skeletal edges and
 * recording virtual edges.
 *
 * Based on: X. Li, T. W. Toon, T. S. Tan, Z. Huang, "Decomposing Polygon
 * Meshes for Interactive Applications", I3D 2001, sec. 4, sec. 5 (virtual
 * edges) and Appendix A; H. Hoppe, "Progressive Meshes", SIGGRAPH 1996 (edge
 * collapse); docs/algorithm.md sec. 1 for the open points.
 *
 * Data layout. Vertex slots are the mesh's vertices; contracting (u, v)
 * moves the surviving slot u to the midpoint and retires v. A frozen vertex
 * (an endpoint of a skeletal edge) is a separate skeleton vertex ("node")
 * created at the moment of freezing, so a slot can move on after its node
 * was made: that is exactly the paper's "the skeletal edge keeps u where it
 * is and the mesh goes on with w", with a virtual edge (w, node) recorded.
 *
 * Each slot keeps its triangle corners in a block of one arena, so the
 * walks that dominate the run read memory in order; blocks grow by 1.5x
 * and the arena is compacted in place when full. Edges need no lists of
 * their own: every live edge has a live triangle, each triangle knows its
 * three edge ids, and contracting (u, v) only changes the edges of v's
 * triangles, which it walks anyway. A dying triangle records the edge it
 * dies onto; an edge that merges into another, or the contracted edge whose
 * ATL passes to a neighbour, forwards to it, so joining two ATLs costs O(1)
 * and the end resolves each triangle's ATL by following the forwards (one
 * pass in triangle order, with path halving, instead of walking linked
 * lists through triangle records one cache miss at a time). Pending virtual
 * edges are circular lists held by their tail. One contraction costs
 * O(deg u + deg v) plus as many queue updates: O(n log n) for bounded
 * degree.
 *
 * The queue. Lengths leave the queue in nearly increasing order, so it is
 * bucketed by the top bits of the length's float representation (a bucket
 * spans 1/128 of an octave), over the 32 octaves below the longest length
 * there can be (the diagonal of the positions' box; a shorter key, of a
 * degenerate edge, starts in the heap). Every edge above a moving limit is
 * listed in its bucket: the bucket holds its id among its entries, in chunks,
 * and the edge record keeps its key's float bits. Nothing is ever unlinked.
 * An update whose key stays in the edge's bucket only stores the key; one
 * whose key moves appends the id to the new bucket and leaves a stale entry
 * behind (an entry is live when its edge is still listed, in that bucket). So
 * an update costs O(1) and writes no record but the edge's own, where a
 * linked list wrote its two neighbours' (random lines). When the edges below
 * the limit are used up, the next non-empty bucket comes up: its live
 * entries, with their keys, are sorted (radix, O(n)) into a run, and the
 * limit moves past it; each entry is looked at once. An edge of the run whose
 * key changes leaves it for a small 4-ary heap, which also takes edges that
 * get a key below the limit; the heap is lazy too (a key change pushes a new
 * entry, and a popped entry whose edge is no longer in the heap under that
 * key is skipped). A pop takes the lesser of the run's and the heap's heads.
 * The order is exactly that of one heap over all edges: every listed edge
 * lies in a bucket at or above the limit, above every key in the run and the
 * heap. Entries number the edges plus the updates, O(n) for bounded degree,
 * so the run stays O(n log n).
 *
 * On a large mesh memory, not arithmetic, bounds the loop: the shortest
 * edge of the mesh can be anywhere. (On one that fits in the caches, the
 * instructions do: the hot walks keep their arrays and counts in locals,
 * and the queue's functions are inlined.) Because the run is sorted, the
 * next few contractions are known (all but about 4% of the pops on the
 * dragon come from the run), so their loads go in a pipeline, one stage per
 * contraction (see prefetch_ahead); a bucket that comes up asks for its
 * entries' edge records well ahead of reading them.
 *
 * Dead corners are dropped the next time their block is walked, so each is
 * paid for once; those of the triangles a contraction kills leave u's block
 * at once, so that its last walk sees live corners only. */
#include "contract.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define NONE UINT32_MAX

#if defined(__GNUC__)
#define PREFETCH(p) __builtin_prefetch(p)
#define CTZ64(x) ((uint32_t)__builtin_ctzll(x))
#else
#define PREFETCH(p) ((void)(p))
static uint32_t CTZ64(uint64_t x)
{
    uint32_t n = 0;
    while (!(x & 1)) {
        x >>= 1;
        ++n;
    }
    return n;
}
#endif

/* An edge's state, in the top 3 bits of cedge.ls: a live edge is in one
 * of four places of the queue; the rest are out of it for good. */
enum {
    Q_LIST = 0, /* in its bucket's entries (the bucket of its key) */
    Q_RUN = 1,  /* in the run */
    Q_HEAP = 2, /* in the heap */
    Q_OUT = 3,  /* popped: being contracted */
    EDGE_SKELETAL = 4,
    EDGE_DEAD = 5,
    EDGE_MERGED = 6
};

/* A slot is read in two ways: as a neighbour of a contracted edge (its
 * position and mark, a few times per contraction) and as an endpoint (its
 * corners and skeleton links, once). Each way gets its own record, so that
 * a neighbour costs one cache line: the 32-byte records never straddle
 * one. */
typedef struct vhot {
    double pos[3];
    uint32_t mark;  /* scratch: the surviving slot's edge to this slot */
    uint32_t ghost; /* dead corners dropped from the block before their
                       time (see contract_edge) */
} vhot;

typedef struct vrec {
    uint32_t cbeg;  /* corners: pool[cbeg .. cbeg + ccnt); the block's
                       header is pool[cbeg - 2] (owner), pool[cbeg - 1]
                       (capacity) */
    uint32_t ccnt;
    uint32_t node;  /* skeleton vertex the slot is frozen as, or NONE */
    uint32_t vpend; /* tail of the slot's pending virtual edges */
} vrec;

/* Per-edge and per-triangle data sit in one record each, so that the
 * random accesses contraction makes touch one cache line per element. */
typedef struct cedge {
    uint32_t v[2];  /* slots; v[0] is the target edge once merged */
    uint32_t ls;    /* live triangles (low 29 bits) and state (top 3) */
    uint32_t aux;   /* HAS_ATL once some triangle's ATL leads here, and the
                     * bits of the length's float while queued (their top
                     * bits are the bucket); at the end, the skeletal
                     * edge's index */
} cedge;

#define HAS_ATL 0x80000000u
#define KEY_BITS 0x7fffffffu /* aux: the length's float bits (sign bit 0) */
#define AUX_BUCKET(E) (((E).aux & KEY_BITS) >> (QSHIFT - 32))
#define QSHIFT 48 /* bucket = key >> QSHIFT: exponent and 7 mantissa bits */
/* Buckets cover the lengths from the longest there can be (see q_init)
 * down 32 octaves; the rare shorter key goes to the heap. Bucket b (the
 * key's bits from QSHIFT up) is bk[b mod NBUCKET]: the buckets in use
 * always lie in one range of NBUCKET. */
#define NBUCKET (32u << (55 - QSHIFT))
#define BK(b) ((b) & (NBUCKET - 1))

typedef struct qbucket {
    uint32_t tail, fill;
} qbucket;

#define CHUNK 32u

typedef struct equeue {
    uint64_t *run;  /* the least bucket's keys, sorted: run[rpos .. rlen) */
    uint64_t *tmp;  /* scratch of the sort */
    size_t rpos, rlen, rcap, tcap;
    uint64_t *key;  /* heap of the edges that got a key below `limit` after
                       their bucket was sorted; low bits = edge; an entry
                       whose edge left the heap or changed key since is
                       stale, and skipped when it comes up */
    size_t size, cap;
    uint32_t *chunk; /* the buckets' entries, CHUNK words a chunk: the
                        bucket's previous chunk, then CHUNK - 1 edges */
    size_t nchunk, chunk_cap;
    uint32_t free_chunk; /* freed chunks, linked through their first word */
    qbucket *bk;    /* per bucket b, at BK(b): last chunk and its fill */
    uint64_t used[NBUCKET / 64]; /* buckets that may be non-empty */
    uint64_t klimit; /* keys below it go to the heap: the least key of the
                        bucket after the run's (64-bit, as the keys are, so
                        that the updates' 32-bit stores do not make the
                        compiler read it again) */
    uint32_t top;    /* the last bucket */
    float lmax;      /* the longest length there can be (key_of clamps) */
} equeue;

#define LIVE_MASK 0x1fffffffu

/* A corner: triangle t's corner k (0, 1 or 2), as t * 4 + k; triangles
 * number at most LIVE_MASK, so it fits. */
#define CORNER(t, k) ((uint32_t)((t) << 2 | (k)))
#define CORNER_TRI(c) ((c) >> 2)
#define CORNER_K(c) ((c) & 3u)
#define NEXT3(k) ((0x09u >> (2 * (k))) & 3u) /* k + 1 mod 3 */
#define PREV3(k) ((0x12u >> (2 * (k))) & 3u) /* k - 1 mod 3 */
#define EDGE_LIVE_COUNT(E) ((E).ls & LIVE_MASK)
#define EDGE_STATE(E) ((E).ls >> 29)
#define EDGE_IS_LIVE(E) (EDGE_STATE(E) <= Q_OUT)
#define SET_STATE(E, st) ((E).ls = ((E).ls & LIVE_MASK) | ((uint32_t)(st) << 29))

typedef struct ctri {
    uint32_t v[3];  /* slot of each corner */
    uint32_t e[3];  /* edge (corner k, corner k+1) */
    uint32_t anext; /* once dead: the edge it died onto (its ATL owner) */
    uint32_t dead;
} ctri;

typedef struct dying_rec {
    uint32_t edge, other;
} dying_rec;

typedef struct cstate {
    const mdc__alloc *al;
    const mdc_mesh *m;
    size_t nv, nf, ne, ninvalid;
    size_t bytes, peak;

    vhot *P;          /* P, V, T, E, the bucket heads and the first */
    vrec *V;          /* corner arena share one block (arena_mem), each */
    cedge *E;         /* part on 64-byte lines: see setup */
    ctri *T;
    void *arena_mem;
    uint32_t *pool;   /* corner arena: in arena_mem, or pool_mem once grown */
    uint32_t *pool_mem;
    size_t pool_size, pool_cap, pool_grows, pool_compactions;
    equeue q;

    double *npos;     /* nodes */
    uint32_t *npart;
    size_t nn, ncap;
    uint32_t *sk;     /* skeletal edges: node a, node b, edge id */
    size_t nsk, skcap;
    uint32_t *vv;     /* virtual edges: node a, node b (NONE while pending) */
    uint32_t *vnext;
    size_t nvv, vcap;
    dying_rec *dying; /* scratch: merged edges of the dying triangles */
    size_t ndying, dcap;
    unsigned slack;   /* the first corner arena has 1/slack room to grow
                         (0: none at all; 4 but in tests) */
} cstate;

/* Room for count elements of size bytes, rounded up to whole cache lines;
 * 0 when that overflows. */
static size_t lines_of(size_t count, size_t size)
{
    size_t n;
    if (!mdc__mul_ok(count ? count : 1, size, &n) || n > SIZE_MAX - MDC__LINE) return 0;
    return (n + MDC__LINE - 1) & ~(size_t)(MDC__LINE - 1);
}

/* Grows a tracked array from *cap to at least need elements (1.5x). */
static int track_grow(cstate *s, void **p, size_t *cap, size_t need, size_t size)
{
    size_t nc;
    void *q;
    if (need <= *cap) return 1;
    nc = *cap < 64 ? 64 : *cap + *cap / 2;
    if (nc < need) nc = need;
    q = mdc__realloc_array(s->al, *p, nc, size);
    if (!q) return 0;
    s->bytes += (nc - *cap) * size;
    if (s->bytes > s->peak) s->peak = s->bytes;
    *p = q;
    *cap = nc;
    return 1;
}

/* Joins two circular lists given by their tails; returns the new tail. */
static uint32_t ring_join(uint32_t *next, uint32_t a, uint32_t b)
{
    uint32_t t;
    if (a == NONE) return b;
    if (b == NONE) return a;
    t = next[a];
    next[a] = next[b];
    next[b] = t;
    return b;
}

/* The length between positions a and b, as keys hold it. The order of a
 * and b does not matter, bit for bit (a difference only changes sign). */
static MDC__ALWAYS_INLINE float key_len(const double *a, const double *b)
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    /* a nonnegative float's bits order like its value; rounding the length
     * to float makes near-equal lengths (rounding noise of rotated or
     * rescaled copies of a mesh) tie exactly, and ties break by edge id */
    return (float)sqrt(dx * dx + dy * dy + dz * dz);
}

/* The key of edge e between positions a and b: its length's bits, and
 * e. */
static uint64_t key_of(const double *a, const double *b, uint32_t e, float lmax)
{
    float len = key_len(a, b);
    uint32_t bits;
    /* no length exceeds lmax (q_init); should that ever fail (positions
     * are finite), a longer or NaN length must not pick a bucket past the
     * last */
    if (!(len <= lmax)) len = lmax;
    memcpy(&bits, &len, sizeof bits);
    return ((uint64_t)bits << 32) | e;
}

static uint64_t edge_key(const cstate *s, uint32_t e)
{
    return key_of(s->P[s->E[e].v[0]].pos, s->P[s->E[e].v[1]].pos, e, s->q.lmax);
}

/* ---- the edge queue ------------------------------------------------------ */

/* Readies the empty queue for lengths up to lmax: every position lies
 * in the box of the mesh's positions (a midpoint of two stays in it), so
 * no edge is longer than the box's diagonal, computed as key_of computes a
 * length (rounding is monotone): the last bucket is the diagonal's. */
static void q_init(cstate *s, float lmax)
{
    uint32_t bits, top;
    if (!(lmax <= FLT_MAX)) lmax = FLT_MAX; /* never, for finite positions */
    memcpy(&bits, &lmax, sizeof bits);
    top = (bits & KEY_BITS) >> (QSHIFT - 32);
    s->q.lmax = lmax;
    s->q.top = top;
    s->q.klimit = (uint64_t)(top + 1 >= NBUCKET ? top + 1 - NBUCKET : 0) << QSHIFT;
    for (uint32_t b = 0; b < NBUCKET; ++b) {
        s->q.bk[b].tail = NONE;
        s->q.bk[b].fill = CHUNK - 1;
    }
    memset(s->q.used, 0, sizeof s->q.used);
    s->q.free_chunk = NONE;
}

/* Starts a new chunk for bucket B (bk[b]); returns 0 when memory ran
 * out. */
static int q_new_chunk(cstate *s, qbucket *B, uint32_t b)
{
    uint32_t c = s->q.free_chunk;
    if (c != NONE) {
        s->q.free_chunk = s->q.chunk[(size_t)c * CHUNK];
    } else {
        if (s->q.nchunk == s->q.chunk_cap &&
            !track_grow(s, (void **)&s->q.chunk, &s->q.chunk_cap, s->q.nchunk + 1, CHUNK * sizeof(uint32_t)))
            return 0;
        c = (uint32_t)s->q.nchunk++;
    }
    if (B->tail == NONE) s->q.used[b >> 6] |= (uint64_t)1 << (b & 63);
    s->q.chunk[(size_t)c * CHUNK] = B->tail;
    B->tail = c;
    B->fill = 0;
    return 1;
}

/* Adds edge e to the entries of bk[b] (its key is at least the limit, and
 * at most the last bucket's: see key_of). Returns 0 when memory ran
 * out. */
static MDC__ALWAYS_INLINE int q_append(cstate *s, uint32_t b, uint32_t e)
{
    qbucket *B = &s->q.bk[b];
    if (B->fill == CHUNK - 1 && !q_new_chunk(s, B, b)) return 0;
    s->q.chunk[(size_t)B->tail * CHUNK + 1 + B->fill++] = e;
    return 1;
}

static void h_sift_up(cstate *s, size_t i)
{
    uint64_t *key = s->q.key, k = key[i];
    while (i > 0) {
        size_t p = (i - 1) >> 2;
        if (key[p] <= k) break;
        key[i] = key[p];
        i = p;
    }
    key[i] = k;
}

static void h_sift_down(cstate *s, size_t i)
{
    uint64_t *key = s->q.key, k = key[i];
    const size_t n = s->q.size;
    for (;;) {
        size_t c = 4 * i + 1, best, end;
        uint64_t bk;
        if (c >= n) break;
        best = c;
        bk = key[c];
        end = c + 4 < n ? c + 4 : n;
        for (size_t j = c + 1; j < end; ++j)
            if (key[j] < bk) {
                bk = key[j];
                best = j;
            }
        if (bk >= k) break;
        key[i] = bk;
        i = best;
    }
    key[i] = k;
}

static int h_push(cstate *s, uint64_t k)
{
    if (s->q.size == s->q.cap) {
        size_t nc = s->q.cap < 1024 ? 1024 : s->q.cap + s->q.cap / 2;
        uint64_t *p = (uint64_t *)mdc__realloc_array(s->al, s->q.key, nc, sizeof(uint64_t));
        if (!p) return 0;
        s->bytes += (nc - s->q.cap) * sizeof(uint64_t);
        if (s->bytes > s->peak) s->peak = s->bytes;
        s->q.key = p;
        s->q.cap = nc;
    }
    s->q.key[s->q.size] = k;
    h_sift_up(s, s->q.size++);
    return 1;
}

static void h_pop(cstate *s)
{
    if (--s->q.size == 0) return;
    s->q.key[0] = s->q.key[s->q.size];
    h_sift_down(s, 0);
}

/* Keeps key k's float bits in its edge's record, beside HAS_ATL. */
static void set_key(cedge *E, uint64_t k) { E->aux = (E->aux & HAS_ATL) | (uint32_t)(k >> 32); }

/* Stores key k in its edge's record and puts the edge where the key
 * belongs: the heap below the limit, else its bucket. Returns 0 when
 * memory ran out. */
static MDC__ALWAYS_INLINE int q_place(cstate *s, uint64_t k)
{
    uint32_t e = (uint32_t)k;
    cedge *E = &s->E[e];
    set_key(E, k);
    if (k < s->q.klimit) {
        SET_STATE(*E, Q_HEAP);
        return h_push(s, k);
    }
    SET_STATE(*E, Q_LIST);
    return q_append(s, BK((uint32_t)(k >> QSHIFT)), e);
}

/* Gives a queued edge its new key k. Nothing is unlinked: an entry left
 * behind is stale, and skipped when it comes up (a bucket's entry when its
 * edge is no longer listed in that bucket; the heap's when its edge is no
 * longer in the heap under that key). */
static MDC__ALWAYS_INLINE int q_update(cstate *s, uint64_t k)
{
    uint32_t e = (uint32_t)k, b = (uint32_t)(k >> QSHIFT);
    cedge *E = &s->E[e];
    uint32_t st = EDGE_STATE(*E);
    if (st == Q_LIST) {
        /* a listed edge whose key stays in its bucket stays where it is,
         * with its key kept in aux for when the bucket comes up */
        if (b == AUX_BUCKET(*E)) {
            set_key(E, k);
            return 1;
        }
    } else if ((E->aux & KEY_BITS) == (uint32_t)(k >> 32)) {
        return 1; /* in the run or the heap, under the same key */
    }
    /* the run's order is fixed: an edge whose key changed leaves it (its
     * entry is skipped) for the heap or its bucket */
    return q_place(s, k);
}

/* An entry of the heap is live when its edge is in the heap under its
 * key. */
static int h_live(const cstate *s, uint64_t k)
{
    const cedge *E = &s->E[(uint32_t)k];
    return EDGE_STATE(*E) == Q_HEAP && (E->aux & KEY_BITS) == (uint32_t)(k >> 32);
}

/* Sorts the n keys a[] by insertion (for short ranges). */
static void sort_insert(uint64_t *a, size_t n)
{
    for (size_t i = 1; i < n; ++i) {
        uint64_t k = a[i];
        size_t j = i;
        for (; j > 0 && a[j - 1] > k; --j) a[j] = a[j - 1];
        a[j] = k;
    }
}

/* Sorts n keys by the bytes from `from` up to `to` (exclusive), least
 * significant first and stably, skipping the bytes every key shares; tmp
 * has room for n. */
static void sort_radix(uint64_t *a, uint64_t *tmp, size_t n, int from, int to)
{
    uint32_t cnt[4][256];
    uint64_t *src = a, *dst = tmp, all_or = 0, all_and = ~(uint64_t)0, vary;
    for (size_t i = 0; i < n; ++i) {
        all_or |= a[i];
        all_and &= a[i];
    }
    vary = all_or ^ all_and;
    while (from < to) {
        /* up to four bytes counted in one pass */
        int nd = 0, d[4];
        for (; from < to && nd < 4; ++from)
            if ((vary >> (8 * from)) & 255u) d[nd++] = from;
        if (nd == 0) break;
        memset(cnt, 0, (size_t)nd * sizeof cnt[0]);
        for (size_t i = 0; i < n; ++i)
            for (int j = 0; j < nd; ++j) cnt[j][(src[i] >> (8 * d[j])) & 255u]++;
        for (int j = 0; j < nd; ++j) {
            uint32_t sum = 0, *c = cnt[j];
            uint64_t *t;
            for (int x = 0; x < 256; ++x) {
                uint32_t k = c[x];
                c[x] = sum;
                sum += k;
            }
            for (size_t i = 0; i < n; ++i) dst[c[(src[i] >> (8 * d[j])) & 255u]++] = src[i];
            t = src;
            src = dst;
            dst = t;
        }
    }
    if (src != a) memcpy(a, src, n * sizeof *a);
}

/* Sorts the n keys a[] of one bucket (their bits from QSHIFT up are
 * equal); tmp has room for n. Keys are distinct (their low 32 bits are the
 * edge), so the order is total. The lengths' bits below QSHIFT go first;
 * then each run of equal lengths, rare but for regular meshes, is sorted
 * by edge. */
static void sort_keys(uint64_t *a, uint64_t *tmp, size_t n)
{
    if (n < 48) {
        sort_insert(a, n);
        return;
    }
    sort_radix(a, tmp, n, 4, (QSHIFT + 7) / 8);
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && (a[j] >> 32) == (a[i] >> 32)) ++j;
        if (j - i > 1) {
            if (j - i < 48) sort_insert(a + i, j - i);
            else sort_radix(a + i, tmp, j - i, 0, 4);
        }
        i = j;
    }
}

/* The edge with the least key; NONE when the queue is empty, and on no
 * memory (*oom set). The least keys are in the run (sorted when their
 * bucket came up) and in the heap (edges whose key changed since): the
 * smaller of the two heads goes. */
static uint32_t q_pop(cstate *s, int *oom)
{
    for (;;) {
        uint32_t b = (uint32_t)(s->q.klimit >> QSHIFT), x, w, c, cnt; /* x = BK(b) */
        size_t n = 0, total = 0;
        while (s->q.size > 0 && !h_live(s, s->q.key[0])) h_pop(s);
        while (s->q.rpos < s->q.rlen) {
            uint64_t k = s->q.run[s->q.rpos];
            uint32_t e = (uint32_t)k;
            if (EDGE_STATE(s->E[e]) != Q_RUN) { /* left the run since */
                s->q.rpos++;
                continue;
            }
            if (s->q.size > 0 && s->q.key[0] < k) break;
            s->q.rpos++;
            SET_STATE(s->E[e], Q_OUT);
            return e;
        }
        if (s->q.size > 0) {
            uint32_t top = (uint32_t)s->q.key[0];
            h_pop(s);
            SET_STATE(s->E[top], Q_OUT);
            return top;
        }
        /* the next bucket that has entries, up to the last (NBUCKET is a
         * multiple of 64, so the words of `used` hold 64 buckets in a row
         * even where BK wraps) */
        for (;;) {
            uint64_t bits;
            if (b > s->q.top) return NONE;
            x = BK(b);
            w = x >> 6;
            bits = s->q.used[w] & (~(uint64_t)0 << (x & 63));
            if (!bits) {
                b = (b | 63u) + 1;
                continue;
            }
            b += CTZ64(bits) - (x & 63);
            x = BK(b);
            if (b > s->q.top) return NONE;
            if (s->q.bk[x].tail != NONE) break;
            s->q.used[w] &= ~((uint64_t)1 << (x & 63));
            ++b;
        }
        s->q.klimit = (uint64_t)(b + 1) << QSHIFT;
        /* its entries, copied out chunk by chunk (each chunk goes back to
         * the free list) */
        for (c = s->q.bk[x].tail, cnt = s->q.bk[x].fill; c != NONE; cnt = CHUNK - 1) {
            const uint32_t *ent = s->q.chunk + (size_t)c * CHUNK;
            uint32_t prev = ent[0];
            if (total + cnt > s->q.rcap) {
                if (!track_grow(s, (void **)&s->q.run, &s->q.rcap, total + cnt, sizeof(uint64_t)) ||
                    !track_grow(s, (void **)&s->q.tmp, &s->q.tcap, s->q.rcap, sizeof(uint64_t))) {
                    *oom = 1;
                    return NONE;
                }
            }
            for (uint32_t i = 0; i < cnt; ++i) s->q.run[total++] = ent[1 + i];
            s->q.chunk[(size_t)c * CHUNK] = s->q.free_chunk;
            s->q.free_chunk = c;
            c = prev;
        }
        s->q.bk[x].tail = NONE;
        s->q.bk[x].fill = CHUNK - 1;
        s->q.used[x >> 6] &= ~((uint64_t)1 << (x & 63));
        /* the edges still listed here, with the keys kept in aux, become
         * the run; an edge listed twice (it left the bucket and came back)
         * is in the run after its first entry */
        {
            /* without branches: a tenth of the entries are live, at
             * random. The test reads the edge's state and key bucket as
             * one word (ls, then aux): live when the state is Q_LIST (0)
             * and the bucket is b. */
            cedge *const E0 = s->E;
            uint64_t *const run = s->q.run;
            const uint64_t mask = (uint64_t)7 << 29 | (uint64_t)(KEY_BITS >> (QSHIFT - 32)) << QSHIFT;
            const uint64_t want = (uint64_t)b << QSHIFT;
            const size_t ahead = total > 48 ? total - 48 : 0;
            for (size_t i = 0; i < total; ++i) {
                uint32_t e = (uint32_t)run[i], live;
                cedge *E = &E0[e];
                uint64_t lw;
                if (i < ahead) PREFETCH(&E0[(uint32_t)run[i + 48]]);
                lw = E->ls | (uint64_t)E->aux << 32;
                live = (uint32_t)((lw & mask) == want);
                E->ls = (uint32_t)lw | live << 29; /* Q_LIST becomes Q_RUN */
                run[n] = (lw & (uint64_t)KEY_BITS << 32) | e;
                n += live;
            }
        }
        sort_keys(s->q.run, s->q.tmp, n);
        s->q.rpos = 0;
        s->q.rlen = n;
    }
}

/* Grows two parallel tracked arrays to hold one more element. */
static int grow_pair(cstate *s, void **p1, size_t size1, void **p2, size_t size2, size_t n,
                     size_t *cap)
{
    size_t nc;
    void *a, *b;
    if (n < *cap) return 1;
    nc = *cap < 64 ? 64 : *cap + *cap / 2;
    a = mdc__realloc_array(s->al, *p1, nc, size1);
    if (!a) return 0;
    *p1 = a;
    b = mdc__realloc_array(s->al, *p2, nc, size2);
    if (!b) return 0;
    *p2 = b;
    s->bytes += (nc - *cap) * (size1 + size2);
    if (s->bytes > s->peak) s->peak = s->bytes;
    *cap = nc;
    return 1;
}

/* The part of slot v: that of its vertex's last triangle that takes part
 * in contraction (a slot keeps its vertex's part as it moves). */
static uint32_t slot_part(const cstate *s, uint32_t v)
{
    const mdc_mesh *m = s->m;
    for (uint32_t i = m->vert_face_off[v + 1]; i > m->vert_face_off[v]; --i) {
        const uint32_t t = m->vert_face[i - 1], *tv = m->tri + 3 * (size_t)t;
        if (s->ninvalid == 0 || mdc__tri_distinct(tv))
            return m->face_part[t];
    }
    return 0;
}

static int new_node(cstate *s, uint32_t v)
{
    if (!grow_pair(s, (void **)&s->npos, 3 * sizeof(double), (void **)&s->npart, sizeof(uint32_t),
                   s->nn, &s->ncap))
        return 0;
    memcpy(s->npos + 3 * s->nn, s->P[v].pos, 3 * sizeof(double));
    s->npart[s->nn] = slot_part(s, v);
    s->V[v].node = (uint32_t)s->nn++;
    return 1;
}

/* Freezes slot v: gives it a skeleton vertex at its current position and
 * resolves the virtual edges waiting for it. */
static int freeze(cstate *s, uint32_t v)
{
    if (s->V[v].node == NONE && !new_node(s, v)) return 0;
    if (s->V[v].vpend != NONE) {
        uint32_t tail = s->V[v].vpend, x = tail;
        do {
            x = s->vnext[x];
            s->vv[2 * (size_t)x + 1] = s->V[v].node;
        } while (x != tail);
        s->V[v].vpend = NONE;
    }
    return 1;
}

/* Records a virtual edge from skeleton vertex `from` to wherever slot w
 * will be frozen. */
static int add_pending(cstate *s, uint32_t w, uint32_t from)
{
    uint32_t id;
    if (!grow_pair(s, (void **)&s->vv, 2 * sizeof(uint32_t), (void **)&s->vnext, sizeof(uint32_t),
                   s->nvv, &s->vcap))
        return 0;
    id = (uint32_t)s->nvv++;
    s->vv[2 * (size_t)id] = from;
    s->vv[2 * (size_t)id + 1] = NONE;
    s->vnext[id] = id;
    s->V[w].vpend = ring_join(s->vnext, s->V[w].vpend, id);
    return 1;
}

static int add_skeletal(cstate *s, uint32_t e, uint32_t u, uint32_t x)
{
    if (!freeze(s, u) || !freeze(s, x)) return 0;
    if (!track_grow(s, (void **)&s->sk, &s->skcap, 3 * (s->nsk + 1), sizeof(uint32_t))) return 0;
    s->sk[3 * s->nsk] = s->V[u].node;
    s->sk[3 * s->nsk + 1] = s->V[x].node;
    s->sk[3 * s->nsk + 2] = e;
    s->nsk++;
    return 1;
}

/* ---- the corner arena --------------------------------------------------- */

/* Compacts the arena in place: live blocks move down in address order. */
static void pool_compact(cstate *s)
{
    size_t r = 0, w = 0;
    s->pool_compactions++;
    while (r < s->pool_size) {
        uint32_t owner = s->pool[r], cap = s->pool[r + 1];
        size_t len = 2 + (size_t)cap;
        if (owner != NONE && s->V[owner].cbeg == r + 2) {
            if (w != r) memmove(s->pool + w, s->pool + r, len * sizeof(uint32_t));
            s->V[owner].cbeg = (uint32_t)(w + 2);
            w += len;
        }
        r += len;
    }
    s->pool_size = w;
}

static int setup(cstate *s, const mdc_mesh *m, const double *q)
{
    const size_t nv = m->nv, nf = m->nf, ne = m->ne;
    size_t ninvalid = 0;
    s->nv = nv;
    s->nf = nf;
    s->ne = ne;
    /* One block for the records, the bucket heads and the corner
     * arena, each part on whole cache lines (so the 16- and 32-byte
     * records never straddle two). The arena holds a block per slot, two
     * header words and its corners, at most 3 per triangle, plus a quarter
     * for blocks that grow. The first touches of fresh pages are most of
     * this setup's time (docs/performance.md), and one block rather than
     * six pays fewer: the default allocator's huge-page advice (see
     * common.c) covers a block of 4 MiB or more, which the mesh's arrays
     * together reach long before each does; and glibc's malloc keeps one
     * large freed block for the next call where it gave six smaller
     * ones back to the kernel. */
    {
        size_t sz[6], total = MDC__LINE, at = 0;
        unsigned char *base;
        if (!mdc__mul_ok(nf, 3, &s->pool_cap) || !mdc__add_ok(s->pool_cap, 2 * nv, &s->pool_cap) ||
            !mdc__add_ok(s->pool_cap, s->slack ? s->pool_cap / s->slack + 16 : 0, &s->pool_cap))
            return 0;
        sz[0] = lines_of(nv, sizeof(vhot));
        sz[1] = lines_of(nv, sizeof(vrec));
        sz[2] = lines_of(nf, sizeof(ctri));
        sz[3] = lines_of(ne, sizeof(cedge));
        sz[4] = lines_of(NBUCKET, sizeof(qbucket));
        sz[5] = lines_of(s->pool_cap, sizeof(uint32_t));
        for (int i = 0; i < 6; ++i)
            if (!sz[i] || !mdc__add_ok(total, sz[i], &total)) return 0;
        s->arena_mem = mdc__malloc(s->al, total);
        if (!s->arena_mem) return 0;
        s->bytes += total;
        if (s->bytes > s->peak) s->peak = s->bytes;
        base = (unsigned char *)(((uintptr_t)s->arena_mem + MDC__LINE - 1) & ~(uintptr_t)(MDC__LINE - 1));
        s->P = (vhot *)(void *)(base + at);
        s->V = (vrec *)(void *)(base + (at += sz[0]));
        s->T = (ctri *)(void *)(base + (at += sz[1]));
        s->E = (cedge *)(void *)(base + (at += sz[2]));
        s->q.bk = (qbucket *)(void *)(base + (at += sz[3]));
        s->pool = (uint32_t *)(void *)(base + (at += sz[4]));
    }
    /* room for every edge's entry, and a third more for the entries the
     * updates add before their buckets come up */
    if (!track_grow(s, (void **)&s->q.chunk, &s->q.chunk_cap, ne / (CHUNK - 1) + ne / (3 * (CHUNK - 1)) + 64,
                    CHUNK * sizeof(uint32_t)))
        return 0;

    /* Triangles with a repeated vertex (only in uncleaned meshes) have no
     * area and no edge of their own to collapse onto: they stay out. */
    for (size_t t = 0; t < nf; ++t) {
        const uint32_t *tv = m->tri + 3 * t;
        int valid = mdc__tri_distinct(tv);
        ctri *T = &s->T[t];
        for (int k = 0; k < 3; ++k) {
            T->v[k] = tv[k];
            T->e[k] = m->face_edge[3 * t + (size_t)k];
        }
        T->anext = NONE;
        T->dead = (uint32_t)!valid;
        ninvalid += !valid;
    }
    s->m = m;
    s->ninvalid = ninvalid;
    /* A slot's corners and an edge's live triangles are its lists' lengths
     * in the mesh's adjacency; only when some triangle stays out are they
     * counted triangle by triangle (random updates, which the adjacency
     * saves). */
    {
        double lx = nv ? q[0] : 0, ly = nv ? q[1] : 0, lz = nv ? q[2] : 0, hx = lx, hy = ly, hz = lz;
        for (size_t v = 0; v < nv; ++v) {
            vrec *r = &s->V[v];
            const uint32_t f0 = m->vert_face_off[v], f1 = m->vert_face_off[v + 1];
            const double x = q[3 * v], y = q[3 * v + 1], z = q[3 * v + 2];
            s->P[v].pos[0] = x;
            s->P[v].pos[1] = y;
            s->P[v].pos[2] = z;
            /* the box, in scalars: min and max instructions */
            lx = x < lx ? x : lx;
            hx = x > hx ? x : hx;
            ly = y < ly ? y : ly;
            hy = y > hy ? y : hy;
            lz = z < lz ? z : lz;
            hz = z > hz ? z : hz;
            s->P[v].mark = NONE;
            s->P[v].ghost = 0;
            r->cbeg = 0;
            r->ccnt = ninvalid == 0 ? f1 - f0 : 0;
            r->node = r->vpend = NONE;
        }
        {
            /* the diagonal, as key_of computes a length */
            const double lo[3] = {lx, ly, lz}, hi[3] = {hx, hy, hz};
            q_init(s, key_len(lo, hi));
        }
    }
    for (size_t e = 0; e < ne; ++e) {
        s->E[e].v[0] = m->edge_v[2 * e];
        s->E[e].v[1] = m->edge_v[2 * e + 1];
        s->E[e].ls = ninvalid == 0 ? m->edge_face_off[e + 1] - m->edge_face_off[e] : 0;
        s->E[e].aux = 0;
    }
    if (ninvalid > 0)
        for (size_t t = 0; t < nf; ++t) {
            const ctri *T = &s->T[t];
            if (T->dead) continue;
            for (int k = 0; k < 3; ++k) {
                s->V[T->v[k]].ccnt++; /* counted here, filled below */
                s->E[T->e[k]].ls++;
            }
        }
    /* one block per slot, in slot order, sized to its corners */
    s->pool_size = 0;
    for (size_t v = 0; v < nv; ++v) {
        s->pool[s->pool_size] = (uint32_t)v;
        s->pool[s->pool_size + 1] = s->V[v].ccnt;
        s->V[v].cbeg = (uint32_t)(s->pool_size + 2);
        s->pool_size += 2 + (size_t)s->V[v].ccnt;
        s->V[v].ccnt = 0;
    }
    for (size_t t = 0; t < nf; ++t) {
        if (s->T[t].dead) continue;
        for (int k = 0; k < 3; ++k) {
            vrec *r = &s->V[m->tri[3 * t + (size_t)k]];
            s->pool[r->cbeg + r->ccnt++] = CORNER(t, k);
        }
    }
    {
        const float lmax = s->q.lmax;
        for (size_t e = 0; e < ne; ++e) {
            cedge *E = &s->E[e];
            if (e + 16 < ne) {
                /* the endpoints are anywhere in a mesh whose vertex order
                 * is scattered */
                PREFETCH(&s->P[s->E[e + 16].v[0]]);
                PREFETCH(&s->P[s->E[e + 16].v[1]]);
            }
            if (!EDGE_LIVE_COUNT(*E)) SET_STATE(*E, EDGE_DEAD);
            else if (!q_place(s, key_of(s->P[E->v[0]].pos, s->P[E->v[1]].pos, (uint32_t)e, lmax))) return 0;
        }
    }
    return 1;
}

static void merge_edge(cstate *s, uint32_t e, uint32_t f)
{
    s->E[f].ls += EDGE_LIVE_COUNT(s->E[e]);
    s->E[f].aux |= s->E[e].aux & HAS_ATL; /* e's ATL is f's from now on (e forwards to f) */
    s->E[e].v[0] = f;
    SET_STATE(s->E[e], EDGE_MERGED); /* which takes it out of the queue */
}

/* Asks for the spokes of slot w (each is some corner's edge (corner,
 * next corner) round a closed fan) and the neighbours they lead to, from
 * the triangle records of its corners. */
static void prefetch_spokes(const cstate *s, uint32_t w)
{
    const vrec *r = &s->V[w];
    const uint32_t *pc = s->pool + r->cbeg;
    for (uint32_t i = 0; i < r->ccnt; ++i) {
        uint32_t c = pc[i], k = CORNER_K(c), k1 = NEXT3(k);
        const ctri *T = &s->T[CORNER_TRI(c)];
        PREFETCH(&s->E[T->e[k]]);
        PREFETCH(&s->P[T->v[k1]]);
    }
}

/* The run entry d places ahead (0: the next), when it still holds its
 * edge. */
static const cedge *run_ahead(const cstate *s, size_t d)
{
    size_t i = s->q.rpos + d;
    const cedge *E;
    if (i >= s->q.rlen) return NULL;
    E = &s->E[(uint32_t)s->q.run[i]];
    return EDGE_STATE(*E) == Q_RUN ? E : NULL;
}

/* The load pipeline, for the run's next edges: the edge record of the
 * fifth, the slot records of the fourth, the corner blocks of the third
 * and the triangle records of the second; contract_edge asks for the
 * spokes and neighbours when it starts. */
static MDC__ALWAYS_INLINE void prefetch_ahead(cstate *s)
{
    const cedge *x;
    if (s->q.rpos + 4 < s->q.rlen) PREFETCH(&s->E[(uint32_t)s->q.run[s->q.rpos + 4]]);
    if ((x = run_ahead(s, 3)) != NULL)
        for (int j = 0; j < 2; ++j) {
            PREFETCH(&s->V[x->v[j]]);
            PREFETCH(&s->P[x->v[j]]);
        }
    if ((x = run_ahead(s, 2)) != NULL)
        for (int j = 0; j < 2; ++j) {
            const vrec *r = &s->V[x->v[j]];
            PREFETCH(&s->pool[r->cbeg]);
            if (r->ccnt) PREFETCH(&s->pool[r->cbeg + r->ccnt - 1]);
        }
    if ((x = run_ahead(s, 1)) != NULL)
        for (int j = 0; j < 2; ++j) {
            const vrec *r = &s->V[x->v[j]];
            const uint32_t *pc = s->pool + r->cbeg;
            for (uint32_t i = 0; i < r->ccnt; ++i) PREFETCH(&s->T[CORNER_TRI(pc[i])]);
        }
}

/* Contracts edge e0. Returns the number of triangles that died, or -1 when
 * memory ran out. */
static long contract_edge(cstate *s, uint32_t e0)
{
    uint32_t a = s->E[e0].v[0], b = s->E[e0].v[1], u, v;
    uint32_t kept = 0, ub, vb, n, ca, cb, gone;
    const double *pu;
    long died = 0;

    /* the slot whose corners move is the one with fewer of them, dead ones
     * not yet dropped included (ghosts count as such) */
    ca = s->V[a].ccnt + s->P[a].ghost;
    cb = s->V[b].ccnt + s->P[b].ghost;
    if (ca < cb || (ca == cb && a > b)) {
        u = b;
        v = a;
    } else {
        u = a;
        v = b;
    }

    /* the spokes and neighbours, whose triangle records the pipeline
     * asked for a contraction ago (asking a contraction ahead for these
     * too gained nothing: the walk cost what it saved) */
    prefetch_spokes(s, v);

    /* 1. virtual edges: a frozen endpoint stays, the mesh goes on with w */
    if (s->V[u].node != NONE) {
        uint32_t nd = s->V[u].node;
        s->V[u].node = NONE;
        if (!add_pending(s, u, nd)) return -1;
    }
    if (s->V[v].node != NONE) {
        uint32_t nd = s->V[v].node;
        s->V[v].node = NONE;
        if (!add_pending(s, u, nd)) return -1;
    }
    s->V[u].vpend = ring_join(s->vnext, s->V[u].vpend, s->V[v].vpend);
    s->V[v].vpend = NONE;

    /* 2. u's live triangles (dropping dead corners): mark u's neighbours
     * with the edge that leads to them. The triangles that hold v die in
     * step 3: their corners leave u's block now, so that step 6 walks live
     * corners only. They would have stayed in the block, dead, until its
     * next walk, and the choice of the slot that moves counts them until
     * then: they stay as ghosts (which keeps every choice, and so the
     * skeleton, as it was). */
    ub = s->V[u].cbeg;
    n = gone = 0;
    {
        /* locals: the stores below are of the same type as the count and
         * would make it (and the arrays) be read again every turn */
        uint32_t *const pc = s->pool + ub;
        const ctri *const T0 = s->T;
        const cedge *const E0 = s->E;
        vhot *const P = s->P;
        const uint32_t cnt = s->V[u].ccnt;
        for (uint32_t i = 0; i < cnt; ++i) {
            uint32_t c = pc[i], t = CORNER_TRI(c), k = CORNER_K(c);
            uint32_t k1 = NEXT3(k), k2 = PREV3(k), x1, x2, dies;
            const ctri *T = &T0[t];
            if (T->dead) continue;
            x1 = T->v[k1];
            x2 = T->v[k2];
            dies = (uint32_t)(x1 == v) | (uint32_t)(x2 == v);
            pc[n] = c;
            n += dies ^ 1u;
            gone += dies;
            PREFETCH(&E0[T->e[k]]);
            P[x1].mark = T->e[k];
            P[x2].mark = T->e[k2];
        }
    }
    s->V[u].ccnt = n;
    s->P[u].ghost = gone;
    s->P[v].ghost = 0;

    /* 3. v's triangles, each in turn: its two edges at v, (v,x), merge into
     * an existing (u,x), else become it; x's mark tells which (the edge
     * (u,x), from step 2 or from the triangle before that relabelled (v,x))
     * and whether it is done already; then the triangle, if it holds u, dies
     * onto the merged edge (u,x), else it is relabelled to u (and kept at
     * the front of v's block). Its third edge is current: only edges at v
     * merge here, and earlier merges were written into every live triangle
     * of the merged edge's endpoints. */
    vb = s->V[v].cbeg;
    s->ndying = 0;
    for (uint32_t i = 0, cnt = s->V[v].ccnt; i < cnt; ++i) {
        uint32_t c = s->pool[vb + i], t = CORNER_TRI(c), k = CORNER_K(c);
        uint32_t kj[2], y1, y2;
        ctri *T = &s->T[t];
        if (T->dead) continue;
        kj[0] = k;        /* edge (v, corner k + 1) */
        kj[1] = PREV3(k); /* edge (corner k - 1, v) */
        for (int j = 0; j < 2; ++j) {
            const uint32_t e = T->e[kj[j]], x = T->v[j ? kj[1] : NEXT3(k)];
            uint32_t f;
            if (x == u) continue; /* (v,u) is e0 */
            f = s->P[x].mark;
            if (f == NONE) {
                /* x is no neighbour of u: (v,x) becomes (u,x), and x's
                 * mark says so to the edge's other triangle */
                cedge *E = &s->E[e];
                if (E->v[0] == v) E->v[0] = u;
                else E->v[1] = u;
                s->P[x].mark = e;
            } else if (f != e) {
                /* (u,x) is f: (v,x) merges into it, unless the triangle
                 * before merged it */
                if (EDGE_STATE(s->E[e]) != EDGE_MERGED) merge_edge(s, e, f);
                T->e[kj[j]] = f;
            }
        }
        y1 = T->v[NEXT3(k)];
        y2 = T->v[kj[1]];
        if (y1 == u || y2 == u) {
            uint32_t o = y1 == u ? y2 : y1, f = s->P[o].mark;
            T->dead = 1;
            s->E[f].ls -= 2;
            s->E[e0].ls -= 1;
            T->anext = f;
            s->E[f].aux |= HAS_ATL;
            if (s->ndying == s->dcap &&
                !track_grow(s, (void **)&s->dying, &s->dcap, s->ndying + 1, sizeof(dying_rec)))
                return -1;
            s->dying[s->ndying].edge = f;
            s->dying[s->ndying].other = o;
            s->ndying++;
            ++died;
            continue;
        }
        T->v[k] = u;
        s->pool[vb + kept++] = c;
    }

    /* 4. v's surviving corners join u's block */
    if (s->V[u].ccnt + kept > s->pool[s->V[u].cbeg - 1]) {
        uint32_t ucap = s->pool[s->V[u].cbeg - 1], cap = ucap + ucap / 2, un = s->V[u].ccnt, oldu, oldv;
        if (cap < un + kept) cap = un + kept;
        if (cap < 8) cap = 8;
        /* the new block goes at the end; nothing is lost if the arena is
         * compacted meanwhile, because both old blocks stay owned until
         * they have been copied */
        s->V[v].ccnt = kept;
        {
            size_t need = 2 + (size_t)cap;
            if (s->pool_size + need > s->pool_cap) {
                pool_compact(s);
                if (s->pool_size + need > s->pool_cap) {
                    size_t nc = s->pool_cap + s->pool_cap / 2;
                    uint32_t *p;
                    if (nc < s->pool_size + need) nc = s->pool_size + need;
                    if (s->pool_mem) {
                        p = (uint32_t *)mdc__realloc_array(s->al, s->pool_mem, nc, sizeof(uint32_t));
                        if (!p) return -1;
                        s->bytes += (nc - s->pool_cap) * sizeof(uint32_t);
                    } else {
                        /* the first growth moves the arena out of the
                         * shared block, whose room stays unused */
                        p = (uint32_t *)mdc__malloc_array(s->al, nc, sizeof(uint32_t));
                        if (!p) return -1;
                        memcpy(p, s->pool, s->pool_size * sizeof(uint32_t));
                        s->bytes += nc * sizeof(uint32_t);
                    }
                    if (s->bytes > s->peak) s->peak = s->bytes;
                    s->pool = s->pool_mem = p;
                    s->pool_grows++;
                    s->pool_cap = nc;
                }
            }
        }
        oldu = s->V[u].cbeg;
        oldv = s->V[v].cbeg;
        s->pool[s->pool_size] = u;
        s->pool[s->pool_size + 1] = cap;
        memcpy(s->pool + s->pool_size + 2, s->pool + oldu, un * sizeof(uint32_t));
        memcpy(s->pool + s->pool_size + 2 + un, s->pool + oldv, kept * sizeof(uint32_t));
        s->pool[oldu - 2] = NONE;
        s->V[u].cbeg = (uint32_t)(s->pool_size + 2);
        s->V[u].ccnt = un + kept;
        s->pool_size += 2 + (size_t)cap;
        vb = oldv;
    } else {
        memmove(s->pool + s->V[u].cbeg + s->V[u].ccnt, s->pool + vb, kept * sizeof(uint32_t));
        s->V[u].ccnt += kept;
    }
    s->pool[vb - 2] = NONE; /* v's block is free */
    s->V[v].ccnt = 0;

    /* 5. move u to the midpoint; hand ATL(u,v), which collapsed onto the
     * point, to the dying triangles' edge that is now shortest */
    for (int k = 0; k < 3; ++k) s->P[u].pos[k] = 0.5 * (s->P[u].pos[k] + s->P[v].pos[k]);
    if ((s->E[e0].aux & HAS_ATL) && s->ndying > 0) {
        uint32_t best = s->dying[0].edge;
        uint64_t bk = edge_key(s, best) >> 32;
        for (size_t i = 1; i < s->ndying; ++i) {
            uint32_t f = s->dying[i].edge;
            uint64_t kk = edge_key(s, f) >> 32;
            if (kk < bk || (kk == bk && f < best)) {
                best = f;
                bk = kk;
            }
        }
        /* e0 forwards to best, as a merged edge does; no live triangle
         * refers to e0 any more */
        s->E[best].aux |= HAS_ATL;
        s->E[e0].v[0] = best;
        SET_STATE(s->E[e0], EDGE_MERGED);
    } else {
        SET_STATE(s->E[e0], EDGE_DEAD);
    }

    /* 6. u's live edges get their new lengths (each neighbour once: its
     * mark is cleared when seen); the spokes of a live triangle at u, in
     * corner k, are (u, corner k+1) and (corner k-1, u) */
    ub = s->V[u].cbeg;
    pu = s->P[u].pos;
    {
        const uint32_t cnt = s->V[u].ccnt, *const pc = s->pool + ub;
        const ctri *const T0 = s->T;
        vhot *const P = s->P;
        const float lmax = s->q.lmax;
        for (uint32_t i = 0; i < cnt; ++i) {
            uint32_t c = pc[i], t = CORNER_TRI(c), k = CORNER_K(c);
            uint32_t k1 = NEXT3(k), k2 = PREV3(k);
            const ctri *T = &T0[t];
            const uint32_t x1 = T->v[k1], x2 = T->v[k2]; /* live: see step 2 */
            if (P[x1].mark != NONE) {
                P[x1].mark = NONE;
                if (!q_update(s, key_of(pu, P[x1].pos, T->e[k], lmax))) return -1;
            }
            if (P[x2].mark != NONE) {
                P[x2].mark = NONE;
                if (!q_update(s, key_of(pu, P[x2].pos, T->e[k2], lmax))) return -1;
            }
        }
    }

    /* 7. edges the dying triangles left without triangles are skeletal */
    for (size_t i = 0; i < s->ndying; ++i) {
        uint32_t f = s->dying[i].edge, o = s->dying[i].other;
        s->P[o].mark = NONE;
        if (EDGE_IS_LIVE(s->E[f]) && EDGE_LIVE_COUNT(s->E[f]) == 0) {
            SET_STATE(s->E[f], EDGE_SKELETAL); /* out of the queue */
            if (!add_skeletal(s, f, u, o)) return -1;
        }
    }
    s->P[v].mark = NONE;
    s->P[u].mark = NONE;
    return died;
}

static void state_free(cstate *s)
{
    const mdc__alloc *al = s->al;
    void *arrays[] = {s->arena_mem, s->pool_mem, s->npos,  s->npart, s->sk,    s->vv,
                      s->vnext,     s->dying,    s->q.key, s->q.run, s->q.tmp, s->q.chunk};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; ++i) mdc__free(al, arrays[i]);
}

void mdc__skel_free(const mdc__alloc *al, mdc__skel *s)
{
    mdc__free(al, s->npos);
    mdc__free(al, s->npart);
    mdc__free(al, s->ev);
    mdc__free(al, s->atl_off);
    mdc__free(al, s->atl);
    mdc__free(al, s->tri_edge);
    mdc__free(al, s->atl_area);
    memset(s, 0, sizeof *s);
}

static double tri_area(const double *q, const uint32_t *t)
{
    const double *a = q + 3 * (size_t)t[0], *b = q + 3 * (size_t)t[1], *c = q + 3 * (size_t)t[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2], z = u[0] * w[1] - u[1] * w[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

/* ATLs are cut in blocks of ABLOCK triangles (in ATL order), each with its
 * bounding box, so that a plane skips the blocks it cannot cross.
 * blocks_make also sums each ATL's area into r->atl_area (zero before):
 * its pass reads every ATL triangle's positions, in ATL order, which is
 * the triangle order of the sums. */
#define ABLOCK 32u

typedef struct atl_blocks {
    uint32_t *first; /* per edge: its first block; ne + 1 entries */
    double *box;     /* per block: centre[3], half extent[3] */
} atl_blocks;

static int blocks_make(const mdc__alloc *al, const mdc_mesh *m, const double *q, mdc__skel *r,
                       atl_blocks *b)
{
    size_t nb = 0, total = r->atl_off[r->ne];
    b->first = (uint32_t *)mdc__malloc_array(al, r->ne + 1, sizeof(uint32_t));
    if (!b->first) return 0;
    for (size_t e = 0; e < r->ne; ++e) {
        b->first[e] = (uint32_t)nb;
        nb += (r->atl_off[e + 1] - r->atl_off[e] + ABLOCK - 1) / ABLOCK;
    }
    b->first[r->ne] = (uint32_t)nb;
    b->box = (double *)mdc__malloc_array(al, nb ? nb : 1, 6 * sizeof(double));
    if (!b->box) return 0;
    for (size_t e = 0; e < r->ne; ++e)
        for (uint32_t k = b->first[e]; k < b->first[e + 1]; ++k) {
            uint32_t i0 = r->atl_off[e] + (k - b->first[e]) * ABLOCK, i1 = i0 + ABLOCK;
            double lo[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, hi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
            if (i1 > r->atl_off[e + 1]) i1 = r->atl_off[e + 1];
            for (uint32_t i = i0; i < i1; ++i) {
                const uint32_t *tv = m->tri + 3 * (size_t)r->atl[i];
                /* the ATLs list triangles from all over the mesh: ask for
                 * the corners 16 ahead and their positions 8 ahead */
                if (i + 16 < total) PREFETCH(m->tri + 3 * (size_t)r->atl[i + 16]);
                if (i + 8 < total) {
                    const uint32_t *t8 = m->tri + 3 * (size_t)r->atl[i + 8];
                    for (int c = 0; c < 3; ++c) PREFETCH(q + 3 * (size_t)t8[c]);
                }
                for (int c = 0; c < 3; ++c) {
                    const double *x = q + 3 * (size_t)tv[c];
                    for (int j = 0; j < 3; ++j) {
                        if (x[j] < lo[j]) lo[j] = x[j];
                        if (x[j] > hi[j]) hi[j] = x[j];
                    }
                }
                r->atl_area[e] += tri_area(q, tv);
            }
            for (int j = 0; j < 3; ++j) {
                b->box[6 * (size_t)k + (size_t)j] = 0.5 * (lo[j] + hi[j]);
                b->box[6 * (size_t)k + 3 + (size_t)j] = 0.5 * (hi[j] - lo[j]);
            }
        }
    return 1;
}

/* Adds to (*len, acc) the plane's crossings of the triangles of ATL(e),
 * and appends the crossing points to pts (2 per crossed triangle; *npts
 * counts points, *cap the room). Returns 0 when memory ran out. A block
 * whose box lies wholly on one side, by a margin far above the rounding of
 * the signed distances, holds no crossing and is skipped: the sums come out
 * as if every triangle had been tried. */
static int cut_atl(const mdc__alloc *al, const mdc_mesh *m, const double *q, const mdc__skel *r,
                   const atl_blocks *bl, uint32_t e, const double *pv, const double *d, double *len,
                   double *acc, double **pts, size_t *npts, size_t *cap)
{
    const uint32_t i0 = r->atl_off[e], i1 = r->atl_off[e + 1];
    const double px = pv[0], py = pv[1], pz = pv[2], dx0 = d[0], dy0 = d[1], dz0 = d[2];
    for (uint32_t k0 = bl->first[e], b0 = i0; b0 < i1; ++k0, b0 += ABLOCK) {
        const double *bx = bl->box + 6 * (size_t)k0;
        const uint32_t b1 = i1 - b0 > ABLOCK ? b0 + ABLOCK : i1;
        double sc = (bx[0] - pv[0]) * d[0] + (bx[1] - pv[1]) * d[1] + (bx[2] - pv[2]) * d[2];
        double ext = fabs(d[0]) * bx[3] + fabs(d[1]) * bx[4] + fabs(d[2]) * bx[5];
        double tol = 1e-9 * (1.0 + fabs(sc) + ext);
        if (sc - ext >= tol || sc + ext <= -tol) continue;
        for (uint32_t i = b0; i < b1; ++i) {
            const uint32_t *tv = m->tri + 3 * (size_t)r->atl[i];
            const double *x0 = q + 3 * (size_t)tv[0], *x1 = q + 3 * (size_t)tv[1], *x2 = q + 3 * (size_t)tv[2];
            double s3[3], pt[2][3];
            int np2 = 0, n0, n1, n2;
            s3[0] = (x0[0] - px) * dx0 + (x0[1] - py) * dy0 + (x0[2] - pz) * dz0;
            s3[1] = (x1[0] - px) * dx0 + (x1[1] - py) * dy0 + (x1[2] - pz) * dz0;
            s3[2] = (x2[0] - px) * dx0 + (x2[1] - py) * dy0 + (x2[2] - pz) * dz0;
            n0 = s3[0] < 0.0;
            n1 = s3[1] < 0.0;
            n2 = s3[2] < 0.0;
            if (n0 == n1 && n1 == n2) continue; /* all on one side */
            for (int k = 0; k < 3 && np2 < 2; ++k) {
                int k2 = (k + 1) % 3;
                if ((s3[k] < 0.0) != (s3[k2] < 0.0)) {
                    const double *x = q + 3 * (size_t)tv[k], *y = q + 3 * (size_t)tv[k2];
                    double w = s3[k] / (s3[k] - s3[k2]);
                    for (int c = 0; c < 3; ++c) pt[np2][c] = x[c] + (y[c] - x[c]) * w;
                    ++np2;
                }
            }
            if (np2 == 2) {
                double ex = pt[1][0] - pt[0][0], ey = pt[1][1] - pt[0][1], ez = pt[1][2] - pt[0][2];
                double l = sqrt(ex * ex + ey * ey + ez * ez);
                *len += l;
                for (int c = 0; c < 3; ++c) acc[c] += l * 0.5 * (pt[0][c] + pt[1][c]);
                if (*npts + 2 > *cap) {
                    size_t nc = *cap < 64 ? 64 : 2 * *cap;
                    double *g = (double *)mdc__realloc_array(al, *pts, nc, 3 * sizeof(double));
                    if (!g) return 0;
                    *pts = g;
                    *cap = nc;
                }
                memcpy(*pts + 3 * *npts, pt, sizeof pt);
                *npts += 2;
            }
        }
    }
    return 1;
}

/* Breadth-first from the queued vertices: each triangle without an ATL
 * joins that of the vertex it is reached from, and its unlabelled
 * vertices take the label and join the queue (each vertex once). */
static void spread(const mdc_mesh *m, mdc__skel *r, uint32_t *vlab, uint32_t *queue, size_t *head,
                   size_t *tail)
{
    while (*head < *tail) {
        uint32_t v = queue[(*head)++];
        for (uint32_t i = m->vert_face_off[v]; i < m->vert_face_off[v + 1]; ++i) {
            uint32_t g = m->vert_face[i];
            if (r->tri_edge[g] != NONE) continue;
            r->tri_edge[g] = vlab[v];
            for (int k = 0; k < 3; ++k) {
                uint32_t u = m->tri[3 * (size_t)g + k];
                if (vlab[u] == NONE) {
                    vlab[u] = vlab[v];
                    queue[(*tail)++] = u;
                }
            }
        }
    }
}

/* Triangles with a repeated vertex (kept only when the mesh was not
 * cleaned) took no part in contraction. Each joins the ATL of a triangle it
 * shares a vertex with, reached breadth-first from the triangles that have
 * one (through vertices, in triangle order); a part made only of such
 * triangles gets a skeletal edge of its own, of length 0, at its first
 * vertex. So every kept triangle lies in exactly one ATL. */
static int adopt_degenerate(const mdc__alloc *al, const mdc_mesh *m, const double *q, mdc__skel *r)
{
    const size_t nv = m->nv, nf = m->nf;
    uint32_t *vlab = NULL, *queue = NULL, *first = NULL;
    size_t head = 0, tail = 0, extra = 0, missing = 0;
    int ok = 0;
    for (size_t t = 0; t < nf; ++t) missing += r->tri_edge[t] == NONE;
    if (missing == 0) return 1;
    vlab = (uint32_t *)mdc__malloc_array(al, nv ? nv : 1, sizeof(uint32_t));
    queue = (uint32_t *)mdc__malloc_array(al, nv ? nv : 1, sizeof(uint32_t));
    first = (uint32_t *)mdc__malloc_array(al, missing, sizeof(uint32_t));
    if (!vlab || !queue || !first) goto done;
    memset(vlab, 0xff, (nv ? nv : 1) * sizeof(uint32_t));
    for (int pass = 0; pass < 2; ++pass) {
        /* pass 0 spreads from the contracted triangles; pass 1 seeds one new
         * edge per part that has none */
        for (size_t t0 = 0; t0 < nf; ++t0) {
            const uint32_t *tv = m->tri + 3 * t0;
            if (pass == 0) {
                if (r->tri_edge[t0] == NONE) continue;
                for (int k = 0; k < 3; ++k)
                    if (vlab[tv[k]] == NONE) {
                        vlab[tv[k]] = r->tri_edge[t0];
                        queue[tail++] = tv[k];
                    }
                continue;
            }
            if (r->tri_edge[t0] != NONE) continue;
            /* a new edge, numbered after the skeletal ones for now */
            first[extra] = tv[0];
            vlab[tv[0]] = (uint32_t)(r->ne + extra);
            queue[tail++] = tv[0];
            ++extra;
            spread(m, r, vlab, queue, &head, &tail);
        }
        spread(m, r, vlab, queue, &head, &tail);
    }
    if (extra > 0) {
        /* room for the new edges between the skeletal and the virtual ones,
         * and two skeleton vertices each */
        const size_t ne2 = r->ne + extra, nn2 = r->nn + 2 * extra, nsk = r->nskel;
        double *np = (double *)mdc__realloc_array(al, r->npos, nn2, 3 * sizeof(double));
        uint32_t *npart, *ev, *off;
        double *area;
        if (!np) goto done;
        r->npos = np;
        npart = (uint32_t *)mdc__realloc_array(al, r->npart, nn2, sizeof(uint32_t));
        if (!npart) goto done;
        r->npart = npart;
        ev = (uint32_t *)mdc__realloc_array(al, r->ev, ne2, 2 * sizeof(uint32_t));
        if (!ev) goto done;
        r->ev = ev;
        off = (uint32_t *)mdc__realloc_array(al, r->atl_off, ne2 + 1, sizeof(uint32_t));
        if (!off) goto done;
        r->atl_off = off;
        area = (double *)mdc__realloc_array(al, r->atl_area, ne2, sizeof(double));
        if (!area) goto done;
        r->atl_area = area;
        memset(r->atl_off, 0, (ne2 + 1) * sizeof(uint32_t));
        memset(r->atl_area, 0, ne2 * sizeof(double));
        memmove(r->ev + 2 * (nsk + extra), r->ev + 2 * nsk, 2 * (r->ne - nsk) * sizeof(uint32_t));
        for (size_t x = 0; x < extra; ++x) {
            const size_t a = r->nn + 2 * x;
            uint32_t part = m->face_part[m->vert_face[m->vert_face_off[first[x]]]];
            memcpy(r->npos + 3 * a, q + 3 * (size_t)first[x], 3 * sizeof(double));
            memcpy(r->npos + 3 * (a + 1), q + 3 * (size_t)first[x], 3 * sizeof(double));
            r->npart[a] = r->npart[a + 1] = part;
            r->ev[2 * (nsk + x)] = (uint32_t)a;
            r->ev[2 * (nsk + x) + 1] = (uint32_t)(a + 1);
        }
        /* renumber: new edges follow the skeletal ones, virtual ones move up */
        for (size_t t = 0; t < nf; ++t) {
            uint32_t e = r->tri_edge[t];
            if (e >= r->ne) r->tri_edge[t] = (uint32_t)(nsk + (e - r->ne));
            else if (e >= nsk) r->tri_edge[t] = (uint32_t)(e + extra); /* never: virtual ATLs are empty */
        }
        r->nn = nn2;
        r->ne = ne2;
        r->nskel = nsk + extra;
    }
    ok = 1;
done:
    mdc__free(al, vlab);
    mdc__free(al, queue);
    mdc__free(al, first);
    return ok;
}

/* Re-centres the skeleton vertices that lie on a tube. Midpoint contraction
 * leaves a frozen vertex wherever the last collapses happened to put it,
 * which can be off the tube's axis by a good part of the radius. For a
 * vertex with two edges (skeletal or virtual), the plane through it across
 * the local skeleton direction cuts the surface around it (the triangles of
 * the ATLs of its skeletal edges, and of the skeletal edges at the far end
 * of its virtual ones) in a loop around the tube: the loop's centre is where
 * the axis passes; an end is treated alike with the plane across its only
 * edge. Junctions keep their place, and so does a vertex whose cut is not a
 * loop or whose loop centre lies farther than 1.5 radii away (the plane met
 * something else). Positions only move; the graph is unchanged. The ATL
 * areas are summed here too (blocks_make). */
static int recentre(const mdc__alloc *al, const mdc_mesh *m, const double *q, mdc__skel *r)
{
    uint32_t *deg = (uint32_t *)mdc__calloc_array(al, r->nn ? r->nn : 1, sizeof(uint32_t));
    uint32_t *inc = (uint32_t *)mdc__malloc_array(al, r->nn ? r->nn : 1, 2 * sizeof(uint32_t));
    uint32_t *sk1 = (uint32_t *)mdc__malloc_array(al, r->nn ? r->nn : 1, sizeof(uint32_t));
    double *np = (double *)mdc__malloc_array(al, r->nn ? r->nn : 1, 3 * sizeof(double));
    double *pts = NULL;
    size_t cap = 0;
    int ok = 0;
    atl_blocks bl = {NULL, NULL};
    if (!deg || !inc || !sk1 || !np || !blocks_make(al, m, q, r, &bl)) goto done;
    memset(sk1, 0xff, (r->nn ? r->nn : 1) * sizeof(uint32_t));
    for (size_t e = 0; e < r->ne; ++e)
        for (int j = 0; j < 2; ++j) {
            uint32_t v = r->ev[2 * e + (size_t)j];
            if (deg[v] < 2) inc[2 * (size_t)v + deg[v]] = (uint32_t)e;
            deg[v]++;
            if (e < r->nskel && sk1[v] == NONE) sk1[v] = (uint32_t)e;
        }
    memcpy(np, r->npos, r->nn * 3 * sizeof(double));
    for (size_t v = 0; v < r->nn; ++v) {
        const double *pv = r->npos + 3 * v;
        double d[3], len = 0.0, acc[3] = {0, 0, 0}, dl;
        uint32_t oth[2], two[2];
        size_t npts;
        if (deg[v] != 2 && deg[v] != 1) continue;
        two[0] = inc[2 * v];
        two[1] = deg[v] == 2 ? inc[2 * v + 1] : inc[2 * v];
        for (int j = 0; j < 2; ++j) {
            uint32_t e = two[j];
            oth[j] = r->ev[2 * (size_t)e] == v ? r->ev[2 * (size_t)e + 1] : r->ev[2 * (size_t)e];
        }
        /* the local direction: between the two neighbours, or along the
         * only edge of an end */
        if (deg[v] == 2)
            for (int k = 0; k < 3; ++k) d[k] = r->npos[3 * (size_t)oth[1] + k] - r->npos[3 * (size_t)oth[0] + k];
        else
            for (int k = 0; k < 3; ++k) d[k] = pv[k] - r->npos[3 * (size_t)oth[0] + k];
        dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (!(dl > 0.0)) continue;
        for (int k = 0; k < 3; ++k) d[k] /= dl;
        npts = 0;
        for (int j = 0; j < (int)deg[v]; ++j) {
            uint32_t e = two[j];
            if (e >= r->nskel) e = sk1[oth[j]];
            if (e != NONE && !cut_atl(al, m, q, r, &bl, e, pv, d, &len, acc, &pts, &npts, &cap)) goto done;
        }
        if (len > 0.0) {
            double c[3], off2 = 0.0, radius = len / (2.0 * 3.14159265358979323846), far2 = 0.0;
            for (int k = 0; k < 3; ++k) {
                c[k] = acc[k] / len;
                off2 += (c[k] - pv[k]) * (c[k] - pv[k]);
            }
            /* a loop around a tube has its points about len / 2 pi from its
             * centre; an open cut of a sheet (the planar example of the
             * paper) reaches len / 2 from it: only loops move the vertex */
            for (size_t i = 0; i < npts; ++i) {
                double dd = 0.0;
                for (int k = 0; k < 3; ++k) {
                    double x = pts[3 * i + (size_t)k] - c[k];
                    dd += x * x;
                }
                if (dd > far2) far2 = dd;
            }
            if (off2 <= 2.25 * radius * radius && far2 <= 4.0 * radius * radius)
                memcpy(np + 3 * v, c, sizeof c);
        }
    }
    memcpy(r->npos, np, r->nn * 3 * sizeof(double));
    ok = 1;
done:
    mdc__free(al, deg);
    mdc__free(al, inc);
    mdc__free(al, sk1);
    mdc__free(al, np);
    mdc__free(al, pts);
    mdc__free(al, bl.first);
    mdc__free(al, bl.box);
    return ok;
}

/* mdc__contract, with the first corner arena's room to grow (slack) as a
 * parameter: the output does not depend on it, which a test checks with
 * none at all, where every block that grows makes the arena compact and
 * grow too. */
static mdc_status contract_run(const mdc__alloc *al, const mdc_mesh *m, const double *q,
                               const mdc__progress *progress, mdc__skel *out, mdc_diag *diag,
                               unsigned slack)
{
    cstate s;
    mdc__skel r;
    size_t alive = 0, done = 0, next_report;
    const size_t report_every = 1u << 15;
    uint64_t contractions = 0;
    mdc_status st = MDC_ERROR_OUT_OF_MEMORY;

    memset(&s, 0, sizeof s);
    memset(&r, 0, sizeof r);
    s.al = al;
    s.slack = slack;
    if (m->nf > LIVE_MASK) {
        /* an edge's live-triangle count must fit its 30 bits */
        return mdc__fail_simple(diag, MDC_ERROR_LIMIT_EXCEEDED,
                                "contraction takes at most %u triangles", (unsigned)LIVE_MASK);
    }
    if (!setup(&s, m, q)) goto fail;
    for (size_t t = 0; t < m->nf; ++t) alive += !s.T[t].dead;
    next_report = report_every;
    if (mdc__report(progress, MDC_STAGE_CONTRACT, 0.0)) {
        st = MDC_ERROR_CANCELLED;
        goto fail;
    }

    for (;;) {
        int oom = 0;
        uint32_t e0 = q_pop(&s, &oom);
        long died;
        if (oom) goto fail;
        if (e0 == NONE) break;
        /* The next contractions are most likely the run's next edges:
         * start loading their records while this one is worked on (the
         * walks are latency bound), a stage per contraction, each reading
         * what the one before asked for a contraction ago */
        prefetch_ahead(&s);
        died = contract_edge(&s, e0);
        if (died < 0) goto fail;
        done += (size_t)died;
        ++contractions;
        if (contractions >= next_report) {
            next_report += report_every;
            if (mdc__report(progress, MDC_STAGE_CONTRACT, alive ? (double)done / (double)alive : 1.0)) {
                st = MDC_ERROR_CANCELLED;
                goto fail;
            }
        }
    }
    /* Slots still waiting for a node would leave virtual edges dangling;
     * contraction always freezes them through their last skeletal edge, so
     * this only guards the invariant. */
    for (size_t v = 0; v < s.nv; ++v)
        if (s.V[v].vpend != NONE && !freeze(&s, (uint32_t)v)) goto fail;

    /* gather: nodes, skeletal then virtual edges, ATLs in triangle order */
    r.nn = s.nn;
    r.nskel = s.nsk;
    r.ne = s.nsk + s.nvv;
    r.contractions = contractions;
    r.npos = (double *)mdc__malloc_array(al, r.nn ? r.nn : 1, 3 * sizeof(double));
    r.npart = (uint32_t *)mdc__malloc_array(al, r.nn ? r.nn : 1, sizeof(uint32_t));
    r.ev = (uint32_t *)mdc__malloc_array(al, r.ne ? r.ne : 1, 2 * sizeof(uint32_t));
    r.atl_off = (uint32_t *)mdc__calloc_array(al, r.ne + 1, sizeof(uint32_t));
    r.tri_edge = (uint32_t *)mdc__malloc_array(al, m->nf ? m->nf : 1, sizeof(uint32_t));
    r.atl = (uint32_t *)mdc__malloc_array(al, m->nf ? m->nf : 1, sizeof(uint32_t));
    r.atl_area = (double *)mdc__calloc_array(al, r.ne ? r.ne : 1, sizeof(double));
    if (!r.npos || !r.npart || !r.ev || !r.atl_off || !r.tri_edge || !r.atl || !r.atl_area) goto fail;
    s.bytes += r.nn * 28 + r.ne * 20 + m->nf * 8;
    if (s.bytes > s.peak) s.peak = s.bytes;
    if (r.nn) {
        memcpy(r.npos, s.npos, r.nn * 3 * sizeof(double));
        memcpy(r.npart, s.npart, r.nn * sizeof(uint32_t));
    }
    for (size_t i = 0; i < s.nsk; ++i) {
        r.ev[2 * i] = s.sk[3 * i];
        r.ev[2 * i + 1] = s.sk[3 * i + 1];
        s.E[s.sk[3 * i + 2]].aux = (uint32_t)i;
    }
    /* each triangle's ATL: follow the edge it died onto through the merges
     * (halving the paths as it goes) to the skeletal edge at the end */
    for (size_t t = 0; t < m->nf; ++t) {
        uint32_t e = s.T[t].anext;
        if (t + 16 < m->nf && s.T[t + 16].anext != NONE) PREFETCH(&s.E[s.T[t + 16].anext]);
        r.tri_edge[t] = NONE;
        if (e == NONE) continue;
        while (EDGE_STATE(s.E[e]) == EDGE_MERGED) {
            uint32_t f = s.E[e].v[0];
            if (EDGE_STATE(s.E[f]) == EDGE_MERGED) s.E[e].v[0] = s.E[f].v[0];
            e = f;
        }
        if (EDGE_STATE(s.E[e]) == EDGE_SKELETAL) r.tri_edge[t] = s.E[e].aux;
    }
    for (size_t i = 0; i < s.nvv; ++i) {
        r.ev[2 * (s.nsk + i)] = s.vv[2 * i];
        r.ev[2 * (s.nsk + i) + 1] = s.vv[2 * i + 1];
    }
    r.peak_bytes = s.peak;
    r.arena_grows = s.pool_grows;
    r.arena_compactions = s.pool_compactions;
    state_free(&s);
    memset(&s, 0, sizeof s);
    s.al = al;
    if (!adopt_degenerate(al, m, q, &r)) goto fail;
    for (size_t t = 0; t < m->nf; ++t)
        if (r.tri_edge[t] != NONE) r.atl_off[r.tri_edge[t] + 1]++; /* areas: blocks_make */
    for (size_t e = 0; e < r.ne; ++e) r.atl_off[e + 1] += r.atl_off[e];
    {
        /* fill in triangle order: each list comes out sorted */
        uint32_t *fill = (uint32_t *)mdc__malloc_array(al, r.ne ? r.ne : 1, sizeof(uint32_t));
        if (!fill) goto fail;
        memcpy(fill, r.atl_off, r.ne * sizeof(uint32_t));
        for (size_t t = 0; t < m->nf; ++t)
            if (r.tri_edge[t] != NONE) r.atl[fill[r.tri_edge[t]]++] = (uint32_t)t;
        mdc__free(al, fill);
    }
    if (!recentre(al, m, q, &r)) goto fail;
    if (mdc__report(progress, MDC_STAGE_CONTRACT, 1.0)) {
        st = MDC_ERROR_CANCELLED;
        goto fail;
    }
    *out = r;
    return MDC_OK;

fail:
    state_free(&s);
    mdc__skel_free(al, &r);
    if (st == MDC_ERROR_CANCELLED)
        return mdc__fail_simple(diag, st, "cancelled during contraction");
    return mdc__fail_simple(diag, st, "out of memory during contraction");
}

mdc_status mdc__contract(const mdc__alloc *al, const mdc_mesh *m, const double *q,
                         const mdc__progress *progress, mdc__skel *out, mdc_diag *diag)
{
    return contract_run(al, m, q, progress, out, diag, 4);
}
