/* The README's minimal example: a tetrahedron, its geodesics from vertex 0. */
#include <stdio.h>
#include <stdlib.h>

#include "ravac.h"

int main(void)
{
    static const float xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    static const uint32_t triangles[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    const size_t vertex_count = 4, triangle_count = 4;
    ravac_mesh_desc mesh = {0};
    ravac_shape *shape = NULL;
    ravac_status status;
    uint32_t source = 0;
    float *distances;
    size_t i;

    mesh.positions = xyz;
    mesh.vertex_count = vertex_count;
    mesh.indices = triangles;
    mesh.triangle_count = triangle_count;
    status = ravac_shape_create(&mesh, NULL, &shape);
    if (status != RAVAC_OK) {
        puts(ravac_status_string(status));
        return 1;
    }
    distances = (float *)malloc(ravac_shape_vertex_count(shape) * sizeof(float));
    if (!distances || ravac_shape_geodesics(shape, &source, 1, distances) != RAVAC_OK) return 1;
    for (i = 0; i < vertex_count; ++i) printf("vertex %u: geodesic %.4f\n", (unsigned)i, distances[i]);
    free(distances);
    ravac_shape_destroy(shape);
    return 0;
}
