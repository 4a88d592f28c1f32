/* RAVAC_STATIC: a private copy of the implementation in this file links and runs. */
#define RAVAC_STATIC
#define RAVAC_IMPLEMENTATION
#include "ravac.h"
#include <stdio.h>

int main(void)
{
    float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    uint32_t t[3] = {0, 1, 2}, src = 0;
    float d[3];
    ravac_mesh_desc m = {0};
    ravac_shape *s = NULL;
    m.positions = p;
    m.vertex_count = 3;
    m.indices = t;
    m.triangle_count = 1;
    if (ravac_shape_create(&m, NULL, &s) != RAVAC_OK) return 1;
    if (ravac_shape_geodesics(s, &src, 1, d) != RAVAC_OK) return 1;
    ravac_shape_destroy(s);
    printf("static build: d = %.3f %.3f %.3f, version %u\n", d[0], d[1], d[2], (unsigned)ravac_version());
    return d[1] == 1.0f ? 0 : 1;
}
