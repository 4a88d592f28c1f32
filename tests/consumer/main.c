/* A consumer of the installed library: the declarations only (no RAVAC_IMPLEMENTATION),
   every call goes to libravac. Exits 0 when the shared library works. */
#include <stdio.h>
#include <stdlib.h>

#include <ravac.h>

int main(void)
{
    static const float xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    static const uint32_t triangles[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    ravac_mesh_desc mesh = {0};
    ravac_shape *shape = NULL;
    ravac_status status;
    uint32_t source = 0;
    float distances[4];

    if (ravac_version() != RAVAC_VERSION) {
        printf("header version %u, library version %u\n", (unsigned)RAVAC_VERSION,
               (unsigned)ravac_version());
        return 1;
    }
    mesh.positions = xyz;
    mesh.vertex_count = 4;
    mesh.indices = triangles;
    mesh.triangle_count = 4;
    status = ravac_shape_create(&mesh, NULL, &shape);
    if (status != RAVAC_OK) {
        printf("ravac_shape_create: %s\n", ravac_status_string(status));
        return 1;
    }
    if (ravac_shape_vertex_count(shape) != 4) return 1;
    status = ravac_shape_geodesics(shape, &source, 1, distances);
    ravac_shape_destroy(shape);
    if (status != RAVAC_OK) {
        printf("ravac_shape_geodesics: %s\n", ravac_status_string(status));
        return 1;
    }
    printf("ravac_version() = %u; geodesic from vertex 0 to vertex 1 = %.4f\n",
           (unsigned)ravac_version(), distances[1]);
    /* vertex 1 is one unit edge away from vertex 0 */
    return (distances[0] == 0.0f && distances[1] > 0.999f && distances[1] < 1.001f) ? 0 : 1;
}
