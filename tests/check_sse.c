/* The bucket queue's SSE2 test of four neighbours at a time (RAVAC__SSE2) against plain C:
   the Makefile builds this twice, with and without it, and compares what the two print:
   the bits of geodesic fields on the chord graph of a wavy grid, and its extremities. */
#define RAVAC_STATIC
#define RAVAC_IMPLEMENTATION
#include "ravac.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

#define CELLS 48
#define SIDE (CELLS + 1)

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
    printf("\n");
    ravac_shape_destroy(s);
    return count > 0 ? 0 : 1;
}
