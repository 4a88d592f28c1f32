/* fuzz_ravac.c - libFuzzer harness: input bytes -> one or two bounded meshes (coordinates and
   indices straight from the bytes: NaN, infinities, huge and tiny values, out-of-range and
   repeated indices all reachable) -> ravac_shape_create, then ravac_match with options drawn
   from the bytes. Every status is accepted; what must hold is: no crash, no leak, no
   undefined behaviour (the sanitizers), and outputs that keep the API's promises (checked
   here; a broken promise aborts).

   Input layout (little endian; a short input simply ends early):
     u8  mode      bit 0: a second mesh follows (else the target is a scaled, moved copy of
                   the source with its first triangles dropped); bits 1-7: match flags
     u8  tweak[4]  option perturbations (sampling scale, threshold, max_tuple, vote scale)
     mesh: u16 vertex_count (<= 2048), u16 triangle_count (<= 4096),
           vertex_count * 3 f32, triangle_count * 3 u16 (taken modulo vertex_count + 1, so
           one value past the end is reachable)
     [second mesh, same layout]

   Build and run: make fuzz (clang -fsanitize=fuzzer,address,undefined). */
#define RAVAC_IMPLEMENTATION
#include "ravac.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define MAX_VERTICES 2048u
#define MAX_TRIANGLES 4096u

typedef struct reader {
    const uint8_t *p;
    size_t n;
} reader;

static int take(reader *r, void *out, size_t n)
{
    if (r->n < n) return 0;
    memcpy(out, r->p, n);
    r->p += n;
    r->n -= n;
    return 1;
}

typedef struct mesh {
    float *positions;
    uint32_t *indices;
    size_t vertex_count, triangle_count;
} mesh;

static int read_mesh(reader *r, mesh *m)
{
    uint16_t nv, nt, x;
    size_t i;
    memset(m, 0, sizeof *m);
    if (!take(r, &nv, 2) || !take(r, &nt, 2)) return 0;
    m->vertex_count = nv % (MAX_VERTICES + 1);
    m->triangle_count = nt % (MAX_TRIANGLES + 1);
    m->positions = (float *)malloc(m->vertex_count * 3 * sizeof(float) + 4);
    m->indices = (uint32_t *)malloc(m->triangle_count * 3 * sizeof(uint32_t) + 4);
    if (!m->positions || !m->indices) abort();
    for (i = 0; i < m->vertex_count * 3; i++)
        if (!take(r, &m->positions[i], 4)) m->positions[i] = (float)(i % 7);
    for (i = 0; i < m->triangle_count * 3; i++) {
        if (!take(r, &x, 2)) x = (uint16_t)(i / 3 + i % 3);
        m->indices[i] = (uint32_t)(x % (m->vertex_count + 1));
    }
    return 1;
}

static void free_mesh(mesh *m)
{
    free(m->positions);
    free(m->indices);
}

static ravac_mesh_desc desc_of(const mesh *m)
{
    ravac_mesh_desc d;
    memset(&d, 0, sizeof d);
    d.positions = m->positions;
    d.vertex_count = m->vertex_count;
    d.indices = m->indices;
    d.triangle_count = m->triangle_count;
    return d;
}

static void check_pairs(const ravac_pair *p, size_t n, size_t ns, size_t nt)
{
    size_t i;
    if (n && !p) abort();
    for (i = 0; i < n; i++)
        if (p[i].source >= ns || p[i].target >= nt || !(p[i].confidence >= 0.0f) ||
            !(p[i].confidence <= 1.0f))
            abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader r = {data, size};
    uint8_t mode = 0, tweak[4] = {0, 0, 0, 0};
    mesh a, b;
    ravac_mesh_desc da, db;
    ravac_shape_options so;
    ravac_match_options mo;
    ravac_shape *sa = NULL, *sb = NULL;
    ravac_correspondence *c = NULL;
    size_t i;
    take(&r, &mode, 1);
    take(&r, tweak, 4);
    if (!read_mesh(&r, &a)) return 0;
    if ((mode & 1) && read_mesh(&r, &b)) {
        /* b from the bytes */
    } else { /* a scaled, moved copy without its first triangles: a partial pair */
        b.vertex_count = a.vertex_count;
        b.triangle_count = a.triangle_count > 4 ? a.triangle_count - a.triangle_count / 4 : a.triangle_count;
        b.positions = (float *)malloc(a.vertex_count * 3 * sizeof(float) + 4);
        b.indices = (uint32_t *)malloc(b.triangle_count * 3 * sizeof(uint32_t) + 4);
        if (!b.positions || !b.indices) abort();
        for (i = 0; i < a.vertex_count * 3; i++) b.positions[i] = a.positions[i] * 2.0f + (float)(i % 3);
        memcpy(b.indices, a.indices + 3 * (a.triangle_count - b.triangle_count),
               b.triangle_count * 3 * sizeof(uint32_t));
    }
    memset(&so, 0, sizeof so);
    so.sampling_scale = (float)(tweak[0] % 32);          /* 0 = default, else 1..31 */
    da = desc_of(&a);
    db = desc_of(&b);
    if (ravac_shape_create(&da, &so, &sa) == RAVAC_OK && ravac_shape_create(&db, &so, &sb) == RAVAC_OK) {
        if (ravac_shape_vertex_count(sa) != a.vertex_count) abort();
        memset(&mo, 0, sizeof mo);
        mo.flags = (unsigned)(mode >> 1);
        mo.generator_threshold = (float)(tweak[1] % 64) / 100.0f; /* 0 = default */
        mo.max_tuple = tweak[2] % 7;                              /* 0, 1 and 6 are refused */
        mo.vote_scale = (float)(tweak[3] % 16) / 20.0f;
        /* bounded work per input: a cut-out with 30 boundary tips would otherwise vote
           with 65536 generators (minutes under the sanitizers) */
        mo.max_generators = 64u + (size_t)(tweak[1] & 0xC0u) * 4u;
        if (ravac_match(sa, sb, &mo, &c) == RAVAC_OK) {
            const uint32_t *map = ravac_correspondence_vertex_map(c);
            check_pairs(ravac_correspondence_extremities(c), ravac_correspondence_extremity_count(c),
                        a.vertex_count, b.vertex_count);
            check_pairs(ravac_correspondence_dense(c), ravac_correspondence_dense_count(c),
                        a.vertex_count, b.vertex_count);
            if (map)
                for (i = 0; i < a.vertex_count; i++)
                    if (map[i] != RAVAC_NO_MATCH && map[i] >= b.vertex_count) abort();
        } else if (c) {
            abort(); /* a failed match leaves *out NULL */
        }
    } else if ((sa && ravac_shape_vertex_count(sa) != a.vertex_count)) {
        abort();
    }
    ravac_correspondence_destroy(c);
    ravac_shape_destroy(sa);
    ravac_shape_destroy(sb);
    free_mesh(&a);
    free_mesh(&b);
    return 0;
}
