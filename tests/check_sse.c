/* The SSE2 paths (RAVAC__SSE2: the bucket queue's test of four neighbours at a time, the
   assignment solver's scan of two columns at a time) against plain C: the Makefile builds
   this twice, with and without them, and compares what the two print: the bits of geodesic
   fields on the chord graph of a wavy grid, its extremities, and the assignments of
   problems full of ties (costs of a few values) and forbidden entries, of both shapes. */
#define RAVAC_STATIC
#define RAVAC_IMPLEMENTATION
#include "ravac.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

#define CELLS 48
#define SIDE (CELLS + 1)

/* A hash of the assignments of a few problems drawn with a fixed linear congruential
   generator: square, wide and tall, with costs of 4 values (ties everywhere) and 1 in 8
   entries forbidden, or of a continuum; 0 on a failure. */
static uint64_t assignment_hash(void)
{
    static float cost[61 * 47];
    static uint32_t match[61];
    static const size_t shapes[][2] = {{40, 40}, {33, 47}, {61, 29}, {47, 47}, {1, 9}, {9, 1}};
    uint64_t hash = 1469598103934665603u, state = 12345u;
    size_t p, i, rounds;
    for (rounds = 0; rounds < 4; ++rounds)
        for (p = 0; p < sizeof shapes / sizeof shapes[0]; ++p) {
            size_t rows = shapes[p][0], cols = shapes[p][1];
            double total = 0.0;
            for (i = 0; i < rows * cols; ++i) {
                uint32_t r;
                state = state * 6364136223846793005u + 1442695040888963407u;
                r = (uint32_t)(state >> 33);
                if (rounds & 1) cost[i] = (float)(r % 1000003u) / 1000.0f;
                else cost[i] = (r & 7u) == 0 && rounds == 2 ? INFINITY : (float)(r % 4u);
            }
            if (ravac_assign(cost, rows, cols, NULL, 0, NULL, match, &total) != RAVAC_OK) return 0;
            for (i = 0; i < rows; ++i) hash = (hash ^ match[i]) * 1099511628211u;
            hash = (hash ^ (uint64_t)(total * 1000.0)) * 1099511628211u;
        }
    return hash;
}

int main(void)
{
    static float p[3 * SIDE * SIDE], d[SIDE * SIDE];
    static uint32_t t[6 * CELLS * CELLS];
    uint32_t x, y, k = 0, sources[3] = {0, SIDE * SIDE / 2 + 7, SIDE * SIDE - 1}, i;
    uint64_t hash = 1469598103934665603u;
    ravac_mesh_desc m;
    ravac_shape *s = NULL;
    const ravac_extremity *e;
    size_t count, j;
    for (y = 0; y < SIDE; ++y)
        for (x = 0; x < SIDE; ++x) {
            float *q = p + 3 * (y * SIDE + x);
            q[0] = (float)x + 0.3f * (float)sin(0.7 * y);
            q[1] = (float)y;
            q[2] = 3.0f * (float)(sin(0.25 * x) * cos(0.2 * y));
        }
    for (y = 0; y < CELLS; ++y)
        for (x = 0; x < CELLS; ++x) {
            uint32_t a = y * SIDE + x, b = a + 1, c = a + SIDE, dd = c + 1;
            t[k++] = a, t[k++] = b, t[k++] = dd, t[k++] = a, t[k++] = dd, t[k++] = c;
        }
    memset(&m, 0, sizeof m);
    m.positions = p;
    m.vertex_count = SIDE * SIDE;
    m.indices = t;
    m.triangle_count = 2 * CELLS * CELLS;
    if (ravac_shape_create(&m, NULL, &s) != RAVAC_OK) return 1;
    for (i = 0; i < 3; ++i) {
        if (ravac_shape_geodesics(s, &sources[i], 1, d) != RAVAC_OK) return 1;
        for (j = 0; j < SIDE * SIDE; ++j) {
            uint32_t bits;
            memcpy(&bits, &d[j], sizeof bits);
            hash = (hash ^ bits) * 1099511628211u;
        }
    }
    e = ravac_shape_extremities(s);
    count = ravac_shape_extremity_count(s);
    printf("fields %016llx, %u extremities:", (unsigned long long)hash, (unsigned)count);
    for (j = 0; j < count; ++j) printf(" %u", (unsigned)e[j].vertex);
    printf(", assignments %016llx\n", (unsigned long long)assignment_hash());
    ravac_shape_destroy(s);
    return count > 0 ? 0 : 1;
}
