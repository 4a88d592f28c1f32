/* picture.h - pictures of a correspondence for the ravac command-line example: colours
   transferred through a vertex map, extremity pairs as coloured spheres (for PLY files), and
   a PNG of the two shapes side by side with the pairs joined by lines, drawn by a small
   software rasteriser and written by a small PNG encoder (stored deflate blocks). Not part of
   the library. Header-only, C99, C standard library only; every function is static.

   API:
     picture_source_colors(positions, n, rgb)             colour by position (bounding box)
     picture_transfer(...)                                target colours through the map
     picture_pair_color(i, rgb)                           the colour of pair i
     picture_spheres(...)                                 append one sphere per marked vertex
     picture_render(...)                                  the side-by-side image (RGB)
     picture_write_png(path, rgb, width, height)          0 on success
*/
#ifndef PICTURE_H
#define PICTURE_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__) || defined(__clang__)
#define PICTURE_FN static __attribute__((unused))
#else
#define PICTURE_FN static
#endif

#define PICTURE_GREY 150   /* target vertices that nothing maps to */

/* A triangle mesh with a colour per vertex, as the pictures need it. */
typedef struct picture_mesh {
    const float *positions;       /* 3 per vertex */
    size_t vertex_count;
    const uint32_t *indices;      /* 3 per triangle */
    size_t triangle_count;
    const unsigned char *rgb;     /* 3 per vertex */
} picture_mesh;

/* Bounding box of n points. */
PICTURE_FN void picture_bounds(const float *p, size_t n, float lo[3], float hi[3])
{
    size_t i;
    int k;
    for (k = 0; k < 3; k++) lo[k] = hi[k] = n ? p[k] : 0.0f;
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++) {
            if (p[3 * i + k] < lo[k]) lo[k] = p[3 * i + k];
            if (p[3 * i + k] > hi[k]) hi[k] = p[3 * i + k];
        }
}

/* Source colours: red, green and blue follow x, y and z across the bounding box, so that
   neighbouring parts get neighbouring colours and every part a different one. */
PICTURE_FN void picture_source_colors(const float *p, size_t n, unsigned char *rgb)
{
    float lo[3], hi[3];
    size_t i;
    int k;
    picture_bounds(p, n, lo, hi);
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++) {
            float span = hi[k] - lo[k], t = span > 0.0f ? (p[3 * i + k] - lo[k]) / span : 0.5f;
            rgb[3 * i + k] = (unsigned char)(30.0f + 225.0f * t);
        }
}

/* Target colours through map (source vertex -> target vertex or 0xFFFFFFFF): the mean of
   the source colours mapped to each target vertex; vertices nothing maps to take the colour
   of a mapped vertex at most `rings` edges away (breadth first), else grey. Returns 0, or 1
   when out of memory. */
PICTURE_FN int picture_transfer(const unsigned char *source_rgb, size_t source_count,
                                const uint32_t *map, size_t target_count,
                                const uint32_t *indices, size_t triangle_count, int rings,
                                unsigned char *target_rgb)
{
    double *sum = (double *)calloc(target_count * 3 + 1, sizeof(double));
    uint32_t *hits = (uint32_t *)calloc(target_count + 1, sizeof(uint32_t));
    int *depth = (int *)malloc((target_count + 1) * sizeof(int));
    size_t i, t, changed;
    int k, ring;
    if (!sum || !hits || !depth) {
        free(sum);
        free(hits);
        free(depth);
        return 1;
    }
    for (i = 0; i < source_count; i++)
        if (map[i] < target_count) {
            for (k = 0; k < 3; k++) sum[3 * (size_t)map[i] + k] += source_rgb[3 * i + k];
            hits[map[i]]++;
        }
    for (i = 0; i < target_count; i++) {
        depth[i] = hits[i] ? 0 : -1;
        for (k = 0; k < 3; k++)
            target_rgb[3 * i + k] = hits[i] ? (unsigned char)(sum[3 * i + k] / hits[i] + 0.5)
                                            : (unsigned char)PICTURE_GREY;
    }
    for (ring = 1; ring <= rings; ring++) { /* grow the coloured part by one ring */
        changed = 0;
        for (t = 0; t < triangle_count; t++) {
            const uint32_t *f = indices + 3 * t;
            int a, b;
            for (a = 0; a < 3; a++)
                for (b = 0; b < 3; b++) {
                    uint32_t from = f[a], to = f[b];
                    if (depth[from] < 0 || depth[from] == ring || depth[to] >= 0) continue;
                    depth[to] = ring;
                    memcpy(target_rgb + 3 * (size_t)to, target_rgb + 3 * (size_t)from, 3);
                    changed++;
                }
        }
        if (!changed) break;
    }
    free(sum);
    free(hits);
    free(depth);
    return 0;
}

/* The colour of pair i: well separated hues, bright. */
PICTURE_FN void picture_pair_color(size_t i, unsigned char rgb[3])
{
    static const unsigned char palette[12][3] = {
        {230, 25, 75}, {60, 180, 75}, {255, 225, 25}, {0, 130, 200}, {245, 130, 48},
        {145, 30, 180}, {70, 240, 240}, {240, 50, 230}, {210, 245, 60}, {250, 190, 212},
        {0, 128, 128}, {170, 110, 40}};
    memcpy(rgb, palette[i % 12], 3);
}

/* Appends to (positions, rgb, indices), which must have room for 42 more vertices and 80
   more triangles per centre, a sphere of the given radius around each centre, coloured
   with picture_pair_color(i). *vertex_count and *triangle_count grow. */
PICTURE_FN void picture_spheres(const float *centres, size_t count, float radius, float *positions,
                                unsigned char *rgb, size_t *vertex_count, uint32_t *indices,
                                size_t *triangle_count)
{
    /* an icosahedron subdivided once: 12 + 30 vertices, 80 faces */
    static const int ico[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
                                   {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                   {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
                                   {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    double g = (1.0 + sqrt(5.0)) / 2.0, v[42][3];
    int edge_mid[12][12], nv = 12, f, a, k;
    size_t c;
    const double base[12][3] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                                {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                                {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    int faces[80][3], nf = 0;
    memset(edge_mid, -1, sizeof edge_mid);
    for (a = 0; a < 12; a++) memcpy(v[a], base[a], sizeof v[a]);
    for (f = 0; f < 20; f++) {
        int m[3];
        for (a = 0; a < 3; a++) {
            int p = ico[f][a], q = ico[f][(a + 1) % 3];
            if (edge_mid[p][q] < 0) {
                for (k = 0; k < 3; k++) v[nv][k] = (v[p][k] + v[q][k]) / 2.0;
                edge_mid[p][q] = edge_mid[q][p] = nv++;
            }
            m[a] = edge_mid[p][q];
        }
        faces[nf][0] = ico[f][0], faces[nf][1] = m[0], faces[nf][2] = m[2], nf++;
        faces[nf][0] = ico[f][1], faces[nf][1] = m[1], faces[nf][2] = m[0], nf++;
        faces[nf][0] = ico[f][2], faces[nf][1] = m[2], faces[nf][2] = m[1], nf++;
        faces[nf][0] = m[0], faces[nf][1] = m[1], faces[nf][2] = m[2], nf++;
    }
    for (c = 0; c < count; c++) {
        size_t first = *vertex_count;
        unsigned char color[3];
        picture_pair_color(c, color);
        for (a = 0; a < nv; a++) {
            double len = sqrt(v[a][0] * v[a][0] + v[a][1] * v[a][1] + v[a][2] * v[a][2]);
            for (k = 0; k < 3; k++)
                positions[3 * *vertex_count + k] = centres[3 * c + k] + (float)(radius * v[a][k] / len);
            memcpy(rgb + 3 * *vertex_count, color, 3);
            (*vertex_count)++;
        }
        for (f = 0; f < nf; f++) {
            for (k = 0; k < 3; k++) indices[3 * *triangle_count + k] = (uint32_t)(first + faces[f][k]);
            (*triangle_count)++;
        }
    }
}

/* ---- rasteriser ---------------------------------------------------------------------------- */

/* Where a mesh goes in the image: orthographic, looking along its thinnest bounding-box
   axis, scaled to fit a panel of the image. */
typedef struct picture_view {
    int u, v, w;          /* image right, image up, towards the viewer: axes 0..2 */
    float centre[3], scale;
    int x0, y0, size;     /* the panel: left, top, side in pixels */
} picture_view;

PICTURE_FN picture_view picture_make_view(const picture_mesh *m, int x0, int y0, int size)
{
    picture_view view;
    float lo[3], hi[3], ext[3];
    int k, thin = 0;
    picture_bounds(m->positions, m->vertex_count, lo, hi);
    for (k = 0; k < 3; k++) {
        ext[k] = hi[k] - lo[k];
        view.centre[k] = 0.5f * (lo[k] + hi[k]);
        if (ext[k] < ext[thin]) thin = k;
    }
    view.w = thin;
    view.u = (thin + 1) % 3;
    view.v = (thin + 2) % 3;
    if (ext[view.u] < ext[view.v] && ext[view.v] > 2.0f * ext[view.u]) { /* tall: keep it up */
        int t = view.u;
        view.u = view.v;
        view.v = t;
    }
    {
        float big = ext[view.u] > ext[view.v] ? ext[view.u] : ext[view.v];
        view.scale = big > 0.0f ? 0.9f * (float)size / big : 1.0f;
    }
    view.x0 = x0;
    view.y0 = y0;
    view.size = size;
    return view;
}

/* Looks along axis w instead, keeping the panel, and rescales to fit. */
PICTURE_FN void picture_fit_axes(picture_view *view, const picture_mesh *m, int u, int v, int w)
{
    float lo[3], hi[3], big;
    picture_bounds(m->positions, m->vertex_count, lo, hi);
    view->u = u;
    view->v = v;
    view->w = w;
    big = hi[u] - lo[u] > hi[v] - lo[v] ? hi[u] - lo[u] : hi[v] - lo[v];
    view->scale = big > 0.0f ? 0.9f * (float)view->size / big : 1.0f;
}

/* Image position (x, y) and depth of a point. */
PICTURE_FN void picture_project(const picture_view *view, const float *p, float out[3])
{
    out[0] = (float)view->x0 + 0.5f * (float)view->size + (p[view->u] - view->centre[view->u]) * view->scale;
    out[1] = (float)view->y0 + 0.5f * (float)view->size - (p[view->v] - view->centre[view->v]) * view->scale;
    out[2] = (p[view->w] - view->centre[view->w]) * view->scale;
}

/* Draws the mesh with a depth buffer: vertex colours interpolated, shaded by the facing of
   each triangle (both sides lit, so the winding does not matter). */
PICTURE_FN void picture_draw_mesh(unsigned char *image, float *depth, int width, int height,
                                  const picture_mesh *m, const picture_view *view)
{
    size_t t;
    for (t = 0; t < m->triangle_count; t++) {
        const uint32_t *f = m->indices + 3 * t;
        float q[3][3], e1[3], e2[3], n[3], len, shade, area;
        int k, x, y, xmin, xmax, ymin, ymax;
        for (k = 0; k < 3; k++) picture_project(view, m->positions + 3 * (size_t)f[k], q[k]);
        for (k = 0; k < 3; k++) {
            e1[k] = m->positions[3 * (size_t)f[1] + k] - m->positions[3 * (size_t)f[0] + k];
            e2[k] = m->positions[3 * (size_t)f[2] + k] - m->positions[3 * (size_t)f[0] + k];
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        len = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        shade = len > 0.0f ? 0.35f + 0.65f * fabsf(n[view->w]) / len : 0.35f;
        area = (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[2][0] - q[0][0]) * (q[1][1] - q[0][1]);
        if (fabsf(area) < 1e-12f) continue;
        xmin = (int)floorf(fminf(q[0][0], fminf(q[1][0], q[2][0])));
        xmax = (int)ceilf(fmaxf(q[0][0], fmaxf(q[1][0], q[2][0])));
        ymin = (int)floorf(fminf(q[0][1], fminf(q[1][1], q[2][1])));
        ymax = (int)ceilf(fmaxf(q[0][1], fmaxf(q[1][1], q[2][1])));
        if (xmin < 0) xmin = 0;
        if (ymin < 0) ymin = 0;
        if (xmax >= width) xmax = width - 1;
        if (ymax >= height) ymax = height - 1;
        for (y = ymin; y <= ymax; y++)
            for (x = xmin; x <= xmax; x++) {
                float px = (float)x + 0.5f, py = (float)y + 0.5f, b[3], z;
                b[0] = ((q[1][0] - px) * (q[2][1] - py) - (q[2][0] - px) * (q[1][1] - py)) / area;
                b[1] = ((q[2][0] - px) * (q[0][1] - py) - (q[0][0] - px) * (q[2][1] - py)) / area;
                b[2] = 1.0f - b[0] - b[1];
                if (b[0] < 0.0f || b[1] < 0.0f || b[2] < 0.0f) continue;
                z = b[0] * q[0][2] + b[1] * q[1][2] + b[2] * q[2][2];
                if (z <= depth[(size_t)y * width + x]) continue;
                depth[(size_t)y * width + x] = z;
                for (k = 0; k < 3; k++) {
                    float c = b[0] * m->rgb[3 * (size_t)f[0] + k] + b[1] * m->rgb[3 * (size_t)f[1] + k] +
                              b[2] * m->rgb[3 * (size_t)f[2] + k];
                    image[3 * ((size_t)y * width + x) + k] = (unsigned char)(c * shade);
                }
            }
    }
}

/* A line of the given width (pixels) and colour. */
PICTURE_FN void picture_line(unsigned char *image, int width, int height, float x0, float y0,
                             float x1, float y1, int thick, const unsigned char rgb[3])
{
    float dx = x1 - x0, dy = y1 - y0, len = sqrtf(dx * dx + dy * dy), s;
    int steps = (int)len + 1, i, ox, oy;
    for (i = 0; i <= steps; i++) {
        s = (float)i / (float)steps;
        for (oy = -thick / 2; oy <= thick / 2; oy++)
            for (ox = -thick / 2; ox <= thick / 2; ox++) {
                int x = (int)(x0 + s * dx) + ox, y = (int)(y0 + s * dy) + oy;
                if (x >= 0 && y >= 0 && x < width && y < height) memcpy(image + 3 * ((size_t)y * width + x), rgb, 3);
            }
    }
}

/* A filled disc with a dark rim. */
PICTURE_FN void picture_disc(unsigned char *image, int width, int height, float cx, float cy,
                             float r, const unsigned char rgb[3])
{
    static const unsigned char rim[3] = {20, 20, 20};
    int x, y;
    for (y = (int)(cy - r - 2); y <= (int)(cy + r + 2); y++)
        for (x = (int)(cx - r - 2); x <= (int)(cx + r + 2); x++) {
            float d = sqrtf(((float)x + 0.5f - cx) * ((float)x + 0.5f - cx) + ((float)y + 0.5f - cy) * ((float)y + 0.5f - cy));
            if (x < 0 || y < 0 || x >= width || y >= height || d > r + 1.5f) continue;
            memcpy(image + 3 * ((size_t)y * width + x), d <= r ? rgb : rim, 3);
        }
}

/* The picture: source on the left, target on the right (each in a square panel of side
   height, both seen along the thinnest bounding-box axis of the target), white background, and for each pair (source vertex a[i], target vertex b[i]) a
   line between the two and a disc on each, in picture_pair_color(i). image: 3 * width *
   height bytes with width = 2 * height. Returns 0, or 1 when out of memory. */
PICTURE_FN int picture_render(unsigned char *image, int height, const picture_mesh *source,
                              const picture_mesh *target, const uint32_t *a, const uint32_t *b,
                              size_t pairs)
{
    int width = 2 * height;
    size_t i, n = (size_t)width * height;
    float *depth = (float *)malloc(n * sizeof(float));
    picture_view vt = picture_make_view(target, height, 0, height);
    picture_view vs = picture_make_view(source, 0, 0, height);
    if (!depth) return 1;
    picture_fit_axes(&vs, source, vt.u, vt.v, vt.w); /* one view direction for both */
    memset(image, 255, 3 * n);
    for (i = 0; i < n; i++) depth[i] = -INFINITY;
    picture_draw_mesh(image, depth, width, height, source, &vs);
    picture_draw_mesh(image, depth, width, height, target, &vt);
    for (i = 0; i < pairs; i++) {
        float p[3], q[3];
        unsigned char c[3];
        picture_pair_color(i, c);
        picture_project(&vs, source->positions + 3 * (size_t)a[i], p);
        picture_project(&vt, target->positions + 3 * (size_t)b[i], q);
        picture_line(image, width, height, p[0], p[1], q[0], q[1], 3, c);
    }
    for (i = 0; i < pairs; i++) { /* discs over the lines */
        float p[3], q[3];
        unsigned char c[3];
        picture_pair_color(i, c);
        picture_project(&vs, source->positions + 3 * (size_t)a[i], p);
        picture_project(&vt, target->positions + 3 * (size_t)b[i], q);
        picture_disc(image, width, height, p[0], p[1], 0.012f * (float)height, c);
        picture_disc(image, width, height, q[0], q[1], 0.012f * (float)height, c);
    }
    free(depth);
    return 0;
}

/* ---- PNG ------------------------------------------------------------------------------------- */

PICTURE_FN uint32_t picture_crc(uint32_t crc, const unsigned char *p, size_t n)
{
    size_t i;
    int k;
    crc = ~crc;
    for (i = 0; i < n; i++) {
        crc ^= p[i];
        for (k = 0; k < 8; k++) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

PICTURE_FN void picture_be32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

/* One chunk: length, type, data, CRC of type and data. Returns 0 or 1 (write error). */
PICTURE_FN int picture_chunk(FILE *f, const char *type, const unsigned char *data, size_t n)
{
    unsigned char head[8], tail[4];
    uint32_t crc;
    picture_be32(head, (uint32_t)n);
    memcpy(head + 4, type, 4);
    crc = picture_crc(0, head + 4, 4);
    crc = picture_crc(crc, data, n);
    picture_be32(tail, crc);
    return fwrite(head, 1, 8, f) != 8 || (n && fwrite(data, 1, n, f) != n) || fwrite(tail, 1, 4, f) != 4;
}

/* An 8-bit RGB PNG: every row with filter 0, the zlib stream made of stored deflate blocks
   (no compression: simple and exact). Returns 0, or 1 on a write or memory error. */
PICTURE_FN int picture_write_png(const char *path, const unsigned char *rgb, int width, int height)
{
    static const unsigned char signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    size_t row = (size_t)width * 3 + 1, raw_size = row * (size_t)height, blocks, i, at = 0, pos;
    unsigned char *raw, *z, ihdr[13];
    uint32_t s1 = 1, s2 = 0;
    FILE *f;
    int failed;
    blocks = (raw_size + 65534) / 65535;
    raw = (unsigned char *)malloc(raw_size);
    z = (unsigned char *)malloc(raw_size + blocks * 5 + 6);
    if (!raw || !z) {
        free(raw);
        free(z);
        return 1;
    }
    for (i = 0; i < (size_t)height; i++) {
        raw[i * row] = 0;
        memcpy(raw + i * row + 1, rgb + i * (row - 1), row - 1);
    }
    z[at++] = 0x78; /* deflate, 32K window */
    z[at++] = 0x01;
    for (pos = 0; pos < raw_size;) {
        size_t n = raw_size - pos > 65535 ? 65535 : raw_size - pos;
        z[at++] = (unsigned char)(pos + n == raw_size ? 1 : 0); /* BFINAL, BTYPE 00 */
        z[at++] = (unsigned char)(n & 0xff);
        z[at++] = (unsigned char)(n >> 8);
        z[at++] = (unsigned char)(~n & 0xff);
        z[at++] = (unsigned char)((~n >> 8) & 0xff);
        memcpy(z + at, raw + pos, n);
        at += n;
        pos += n;
    }
    for (i = 0; i < raw_size; i++) { /* Adler-32 */
        s1 = (s1 + raw[i]) % 65521u;
        s2 = (s2 + s1) % 65521u;
    }
    picture_be32(z + at, (s2 << 16) | s1);
    at += 4;
    picture_be32(ihdr, (uint32_t)width);
    picture_be32(ihdr + 4, (uint32_t)height);
    ihdr[8] = 8;  /* bit depth */
    ihdr[9] = 2;  /* RGB */
    ihdr[10] = ihdr[11] = ihdr[12] = 0;
    f = fopen(path, "wb");
    failed = !f;
    if (f) {
        failed |= fwrite(signature, 1, 8, f) != 8;
        failed |= picture_chunk(f, "IHDR", ihdr, 13);
        failed |= picture_chunk(f, "IDAT", z, at);
        failed |= picture_chunk(f, "IEND", NULL, 0);
        failed |= fclose(f) != 0;
    }
    free(raw);
    free(z);
    return failed;
}

#endif /* PICTURE_H */
