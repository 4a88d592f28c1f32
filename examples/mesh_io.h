/* mesh_io.h - small triangle-mesh readers (.obj, .off, .ply) and a binary PLY writer for the
   ravac command-line examples. Not part of the library. Header-only, C99 (also compiles as
   C++11/17), C standard library only; every function is static.

   API:
     int  mesh_io_read(path, &mesh, error, error_size);   0 on success
     void mesh_io_free(&mesh);
     int  mesh_io_write_ply(path, positions, colors, vertex_count, indices, triangle_count,
                            error, error_size);            0 on success

   Behaviour and decisions:
   - The format is chosen by the file extension (.obj, .off, .ply, case-insensitive).
   - Polygons are fan-triangulated as (v0, vi, vi+1). Faces with fewer than 3 vertices are
     rejected as an error (not skipped). Degenerate triangles (repeated indices) are kept.
   - Vertex order is kept as in the file; unreferenced vertices are kept.
   - Coordinates must be finite and fit in a float; otherwise the file is rejected.
   - Limits: at most MESH_IO_MAX_VERTICES (2^24) vertices and MESH_IO_MAX_TRIANGLES (2^25)
     triangles after triangulation ("too large" otherwise). Files without vertices or faces
     are rejected.
   - OBJ: positive face indices must refer to vertices defined before the face line; negative
     indices are relative to the last vertex defined so far. Texture/normal parts of face
     tokens must be empty or integers and are ignored. A '#' starts a comment anywhere.
   - OFF: header OFF with optional prefixes S T C N (STOFF, COFF, NOFF, ...); headerless files
     that start with the counts are accepted; 4OFF, nOFF and OFF BINARY are refused. The counts
     may be on the header line. One vertex per line and one face per line; anything after the
     needed numbers on such a line (colors, normals) is ignored.
   - PLY: ascii, binary_little_endian and binary_big_endian 1.0. Element "vertex" needs
     scalar x, y, z of any numeric type; element "face" needs a list "vertex_indices" or
     "vertex_index" of integers. Other elements and properties (lists too) are skipped.
   - Numbers in text formats are parsed with strtod (locale-dependent: the program should
     keep the "C" numeric locale) and an own integer parser.
   - On failure *out is zeroed, nothing stays allocated, and error receives one line
     "<path>: [line N: ]<problem>". */
#ifndef MESH_IO_H
#define MESH_IO_H

#include <errno.h>
#include <float.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__) || defined(__clang__)
#define MESH_IO_FN static __attribute__((unused))
#define MESH_IO_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define MESH_IO_FN static
#define MESH_IO_PRINTF(f, a)
#endif

#define MESH_IO_MAX_VERTICES ((size_t)1 << 24)
#define MESH_IO_MAX_TRIANGLES ((size_t)1 << 25)
#define MESH_IO_PLY_MAX_ELEMENTS 64
#define MESH_IO_PLY_MAX_PROPERTIES 1024
#define MESH_IO_PLY_MAX_ROWS 0x7fffffffLL

typedef struct mesh_io_mesh {
    float *positions;        /* 3 per vertex, in file order */
    size_t vertex_count;
    uint32_t *indices;       /* 3 per triangle; polygons fan-triangulated (v0,vi,vi+1) */
    size_t triangle_count;
} mesh_io_mesh;

/* ---- internal state ------------------------------------------------------------------ */

typedef struct mesh_io_ctx {
    const char *path;          /* for messages */
    char *error;
    size_t error_size;
    const char *text;          /* whole file, NUL-terminated */
    size_t size, pos;          /* pos <= size always */
    size_t line;               /* current line (1-based); 0 where lines mean nothing */
    int comments;              /* '#' starts a comment */
} mesh_io_ctx;

typedef struct mesh_io_builder {
    mesh_io_mesh m;
    size_t vertex_cap, triangle_cap;
} mesh_io_builder;

typedef struct mesh_io_token {
    const char *s;
    size_t n;
} mesh_io_token;

typedef struct mesh_io_fan {   /* streaming fan triangulation of one polygon */
    uint32_t first, prev;
    size_t n;
} mesh_io_fan;

enum { MESH_IO_OBJ = 1, MESH_IO_OFF, MESH_IO_PLY };
enum { MESH_IO_I8 = 1, MESH_IO_U8, MESH_IO_I16, MESH_IO_U16, MESH_IO_I32, MESH_IO_U32,
       MESH_IO_F32, MESH_IO_F64 };   /* integer types sort before MESH_IO_F32 */
enum { MESH_IO_ASCII = 1, MESH_IO_LE, MESH_IO_BE };
enum { MESH_IO_ROLE_X = 1, MESH_IO_ROLE_Y, MESH_IO_ROLE_Z, MESH_IO_ROLE_FACE };
enum { MESH_IO_KIND_OTHER = 0, MESH_IO_KIND_VERTEX, MESH_IO_KIND_FACE };

typedef struct mesh_io_ply_property {
    int type;                  /* scalar type, or list item type */
    int count_type;            /* list count type; 0 for a scalar */
    int role;                  /* MESH_IO_ROLE_*, 0 for "skip" */
} mesh_io_ply_property;

typedef struct mesh_io_ply_element {
    size_t count, first, property_count;
    int kind;                  /* MESH_IO_KIND_* */
    unsigned roles;            /* bit (1 << role) for each role found */
} mesh_io_ply_element;

typedef struct mesh_io_ply_header {
    int format;                /* MESH_IO_ASCII, _LE, _BE; 0 if not given */
    size_t element_count, property_count;
    size_t vertex_element, face_element;   /* index + 1, 0 if absent */
    size_t vertex_count;                   /* declared */
    mesh_io_ply_element elements[MESH_IO_PLY_MAX_ELEMENTS];
    mesh_io_ply_property properties[MESH_IO_PLY_MAX_PROPERTIES];
} mesh_io_ply_header;

/* ---- errors and small helpers ---------------------------------------------------------- */

/* Writes "<path>: [line N: ]<message>" into the error buffer as one line; returns 1. */
MESH_IO_FN MESH_IO_PRINTF(2, 3) int mesh_io_fail(mesh_io_ctx *c, const char *fmt, ...)
{
    char msg[256];
    size_t i;
    va_list ap;
    if (!c->error || !c->error_size) return 1;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (c->line) snprintf(c->error, c->error_size, "%s: line %zu: %s", c->path, c->line, msg);
    else snprintf(c->error, c->error_size, "%s: %s", c->path, msg);
    for (i = 0; c->error[i]; i++)          /* keep it one printable line */
        if ((unsigned char)c->error[i] < 32 || c->error[i] == 127) c->error[i] = '?';
    return 1;
}

/* Copies a token into buf (NUL-terminated, shortened, control bytes replaced) for messages. */
MESH_IO_FN const char *mesh_io_show(const mesh_io_token *t, char *buf, size_t size)
{
    size_t i, n = t->n < size - 1 ? t->n : size - 1;
    for (i = 0; i < n; i++) {
        unsigned char ch = (unsigned char)t->s[i];
        buf[i] = (ch < 32 || ch >= 127) ? '?' : (char)ch;
    }
    if (n < t->n && n >= 3) memcpy(buf + n - 3, "...", 3);
    buf[n] = 0;
    return buf;
}

/* Case-insensitive (ASCII) comparison of two NUL-terminated strings; 1 if equal. */
MESH_IO_FN int mesh_io_ieq(const char *a, const char *b)
{
    for (;; a++, b++) {
        int x = (unsigned char)*a, y = (unsigned char)*b;
        if (x >= 'A' && x <= 'Z') x += 'a' - 'A';
        if (y >= 'A' && y <= 'Z') y += 'a' - 'A';
        if (x != y) return 0;
        if (!x) return 1;
    }
}

/* 1 if the token is exactly the string s. */
MESH_IO_FN int mesh_io_tok_is(const mesh_io_token *t, const char *s)
{
    size_t n = strlen(s);
    return t->n == n && memcmp(t->s, s, n) == 0;
}

/* Grows an array to at least need elements of elem bytes (doubling). Returns the new block,
   or NULL (old block still valid) on size overflow or out of memory. */
MESH_IO_FN void *mesh_io_grow(void *data, size_t *cap, size_t need, size_t elem)
{
    size_t n = *cap ? *cap : 256;
    void *p;
    if (need <= *cap) return data;
    while (n < need) {
        if (n > SIZE_MAX / 2) return NULL;
        n *= 2;
    }
    if (n > SIZE_MAX / elem) return NULL;
    p = realloc(data, n * elem);
    if (p) *cap = n;
    return p;
}

/* ---- mesh building ---------------------------------------------------------------------- */

/* Appends one vertex, enforcing the vertex limit. */
MESH_IO_FN int mesh_io_add_vertex(mesh_io_ctx *c, mesh_io_builder *b, const float xyz[3])
{
    size_t n = b->m.vertex_count;
    if (n >= MESH_IO_MAX_VERTICES)
        return mesh_io_fail(c, "too large: more than %zu vertices", MESH_IO_MAX_VERTICES);
    if (n == b->vertex_cap) {
        void *p = mesh_io_grow(b->m.positions, &b->vertex_cap, n + 1, 3 * sizeof(float));
        if (!p) return mesh_io_fail(c, "out of memory");
        b->m.positions = (float *)p;
    }
    memcpy(b->m.positions + 3 * n, xyz, 3 * sizeof(float));
    b->m.vertex_count = n + 1;
    return 0;
}

/* Appends one triangle, enforcing the triangle limit. */
MESH_IO_FN int mesh_io_add_triangle(mesh_io_ctx *c, mesh_io_builder *b, uint32_t i0,
                                    uint32_t i1, uint32_t i2)
{
    size_t n = b->m.triangle_count;
    uint32_t *t;
    if (n >= MESH_IO_MAX_TRIANGLES)
        return mesh_io_fail(c, "too large: more than %zu triangles", MESH_IO_MAX_TRIANGLES);
    if (n == b->triangle_cap) {
        void *p = mesh_io_grow(b->m.indices, &b->triangle_cap, n + 1, 3 * sizeof(uint32_t));
        if (!p) return mesh_io_fail(c, "out of memory");
        b->m.indices = (uint32_t *)p;
    }
    t = b->m.indices + 3 * n;
    t[0] = i0;
    t[1] = i1;
    t[2] = i2;
    b->m.triangle_count = n + 1;
    return 0;
}

/* Feeds the next polygon corner (already validated) into a fan triangulation. */
MESH_IO_FN int mesh_io_fan_add(mesh_io_ctx *c, mesh_io_builder *b, mesh_io_fan *f, uint32_t v)
{
    int rc = 0;
    if (f->n == 0) f->first = v;
    else if (f->n >= 2) rc = mesh_io_add_triangle(c, b, f->first, f->prev, v);
    f->prev = v;
    f->n++;
    return rc;
}

/* Checks the final mesh is not empty and trims the arrays to size. */
MESH_IO_FN int mesh_io_finish(mesh_io_ctx *c, mesh_io_builder *b)
{
    void *p;
    c->line = 0;
    if (!b->m.vertex_count) return mesh_io_fail(c, "no vertices");
    if (!b->m.triangle_count) return mesh_io_fail(c, "no faces");
    p = realloc(b->m.positions, b->m.vertex_count * 3 * sizeof(float));
    if (p) b->m.positions = (float *)p;
    p = realloc(b->m.indices, b->m.triangle_count * 3 * sizeof(uint32_t));
    if (p) b->m.indices = (uint32_t *)p;
    return 0;
}

/* ---- tokens and numbers ----------------------------------------------------------------- */

/* Blank characters inside a line. */
MESH_IO_FN int mesh_io_blank(char ch)
{
    return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\v' || ch == '\f';
}

/* Finds the next token (run of non-blank bytes). Crosses line ends (and so skips blank and
   comment lines) only if cross is set. Returns 1 with c->pos just after the token, else 0. */
MESH_IO_FN int mesh_io_next(mesh_io_ctx *c, mesh_io_token *t, int cross)
{
    while (c->pos < c->size) {
        char ch = c->text[c->pos];
        if (ch == '\n') {
            if (!cross) return 0;
            c->pos++;
            if (c->line) c->line++;
        } else if (mesh_io_blank(ch)) {
            c->pos++;
        } else if (ch == '#' && c->comments) {
            while (c->pos < c->size && c->text[c->pos] != '\n') c->pos++;
        } else {
            break;
        }
    }
    if (c->pos >= c->size) return 0;
    t->s = c->text + c->pos;
    while (c->pos < c->size && c->text[c->pos] != '\n' && !mesh_io_blank(c->text[c->pos]))
        c->pos++;
    t->n = (size_t)(c->text + c->pos - t->s);
    return 1;
}

/* Moves just past the end of the current line. */
MESH_IO_FN void mesh_io_skip_line(mesh_io_ctx *c)
{
    const char *nl = (const char *)memchr(c->text + c->pos, '\n', c->size - c->pos);
    if (!nl) {
        c->pos = c->size;
        return;
    }
    c->pos = (size_t)(nl - c->text) + 1;
    if (c->line) c->line++;
}

/* Parses s[0..n) as a decimal integer with optional sign; magnitudes saturate near 1e18.
   Returns 0 on success. */
MESH_IO_FN int mesh_io_parse_int(const char *s, size_t n, long long *out)
{
    size_t i = 0;
    long long v = 0;
    int neg = 0;
    if (i < n && (s[i] == '+' || s[i] == '-')) neg = s[i++] == '-';
    if (i == n) return 1;
    for (; i < n; i++) {
        if (s[i] < '0' || s[i] > '9') return 1;
        if (v <= 100000000000000000LL) v = v * 10 + (s[i] - '0');
    }
    *out = neg ? -v : v;
    return 0;
}

/* Parses a whole token as a floating point number (strtod). Returns 0 on success. */
MESH_IO_FN int mesh_io_parse_double(const mesh_io_token *t, double *out)
{
    char buf[128];
    char *end;
    if (t->n == 0 || t->n >= sizeof buf) return 1;
    memcpy(buf, t->s, t->n);
    buf[t->n] = 0;
    *out = strtod(buf, &end);
    return end != buf + t->n;
}

/* Reports a missing number: end of file, or end of line. */
MESH_IO_FN int mesh_io_missing(mesh_io_ctx *c, const char *what)
{
    if (c->pos >= c->size) return mesh_io_fail(c, "unexpected end of file (expected %s)", what);
    return mesh_io_fail(c, "missing %s", what);
}

/* Reads the next token as an integer; fails naming what was expected. */
MESH_IO_FN int mesh_io_need_int(mesh_io_ctx *c, int cross, const char *what, long long *out)
{
    mesh_io_token t;
    char shown[48];
    if (!mesh_io_next(c, &t, cross)) return mesh_io_missing(c, what);
    if (mesh_io_parse_int(t.s, t.n, out))
        return mesh_io_fail(c, "expected %s, got '%s'", what, mesh_io_show(&t, shown, sizeof shown));
    return 0;
}

/* Reads the next token as a floating point number; fails naming what was expected. */
MESH_IO_FN int mesh_io_need_double(mesh_io_ctx *c, int cross, const char *what, double *out)
{
    mesh_io_token t;
    char shown[48];
    if (!mesh_io_next(c, &t, cross)) return mesh_io_missing(c, what);
    if (mesh_io_parse_double(&t, out))
        return mesh_io_fail(c, "expected %s, got '%s'", what, mesh_io_show(&t, shown, sizeof shown));
    return 0;
}

/* Converts a coordinate to float, rejecting NaN, infinities and values beyond float range. */
MESH_IO_FN int mesh_io_coord(mesh_io_ctx *c, double v, float *out)
{
    if (!(v >= -FLT_MAX && v <= FLT_MAX))
        return mesh_io_fail(c, "coordinate %g is not finite or out of float range", v);
    *out = (float)v;
    return 0;
}

/* Reads three coordinates; the first may be on a later line if cross is set. */
MESH_IO_FN int mesh_io_need_xyz(mesh_io_ctx *c, int cross, float xyz[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        double v = 0;
        if (mesh_io_need_double(c, i == 0 && cross, "vertex coordinate", &v)) return 1;
        if (mesh_io_coord(c, v, &xyz[i])) return 1;
    }
    return 0;
}

/* ---- OBJ ---------------------------------------------------------------------------------- */

/* Checks the texture/normal parts of a face token ("/b", "//c", "/b/c"): empty or integers. */
MESH_IO_FN int mesh_io_obj_rest(const char *s, size_t n)
{
    size_t i = 0, parts = 0;
    long long dummy = 0;
    while (i < n) {                        /* s[i] == '/' here */
        size_t j = ++i;
        while (j < n && s[j] != '/') j++;
        if (++parts > 2 || (j > i && mesh_io_parse_int(s + i, j - i, &dummy))) return 1;
        i = j;
    }
    return 0;
}

/* Resolves an OBJ face token to a 0-based vertex index (1-based or negative = relative). */
MESH_IO_FN int mesh_io_obj_index(mesh_io_ctx *c, const mesh_io_token *t, size_t vertex_count,
                                 uint32_t *out)
{
    size_t k = 0;
    long long v = 0;
    char shown[48];
    while (k < t->n && t->s[k] != '/') k++;
    if (mesh_io_parse_int(t->s, k, &v) || mesh_io_obj_rest(t->s + k, t->n - k))
        return mesh_io_fail(c, "bad face vertex '%s'", mesh_io_show(t, shown, sizeof shown));
    if (v < 0) v += (long long)vertex_count + 1;          /* -1 is the last vertex so far */
    if (v < 1 || v > (long long)vertex_count)
        return mesh_io_fail(c, "face index %.*s out of range (%zu vertices)", (int)k, t->s,
                            vertex_count);
    *out = (uint32_t)(v - 1);
    return 0;
}

/* Parses the rest of an OBJ "f" line and fan-triangulates it. */
MESH_IO_FN int mesh_io_obj_face(mesh_io_ctx *c, mesh_io_builder *b)
{
    mesh_io_fan fan = {0, 0, 0};
    mesh_io_token t;
    while (mesh_io_next(c, &t, 0)) {
        uint32_t v = 0;
        if (mesh_io_obj_index(c, &t, b->m.vertex_count, &v)) return 1;
        if (mesh_io_fan_add(c, b, &fan, v)) return 1;
    }
    if (fan.n < 3) return mesh_io_fail(c, "face with fewer than 3 vertices");
    return 0;
}

/* Reads an OBJ file: "v" and "f" records; every other record is ignored. */
MESH_IO_FN int mesh_io_read_obj(mesh_io_ctx *c, mesh_io_builder *b)
{
    c->comments = 1;
    while (c->pos < c->size) {
        mesh_io_token t;
        if (mesh_io_next(c, &t, 0)) {
            float xyz[3] = {0, 0, 0};
            if (mesh_io_tok_is(&t, "v")) {
                if (mesh_io_need_xyz(c, 0, xyz) || mesh_io_add_vertex(c, b, xyz)) return 1;
            } else if (mesh_io_tok_is(&t, "f")) {
                if (mesh_io_obj_face(c, b)) return 1;
            }
        }
        mesh_io_skip_line(c);
    }
    return 0;
}

/* ---- OFF ---------------------------------------------------------------------------------- */

/* Reads the OFF keyword ([ST][C][N]OFF); a file starting with a number has no keyword. */
MESH_IO_FN int mesh_io_off_header(mesh_io_ctx *c)
{
    mesh_io_token t;
    long long dummy = 0;
    char shown[48];
    size_t i;
    if (!mesh_io_next(c, &t, 1)) return mesh_io_fail(c, "empty file");
    if (!mesh_io_parse_int(t.s, t.n, &dummy)) {
        c->pos = (size_t)(t.s - c->text);              /* headerless: counts come first */
        return 0;
    }
    if (t.n < 3 || memcmp(t.s + t.n - 3, "OFF", 3) != 0)
        return mesh_io_fail(c, "missing OFF header (got '%s')", mesh_io_show(&t, shown, sizeof shown));
    for (i = 0; i + 3 < t.n; i++)
        if (!strchr("STCN", t.s[i]) || t.s[i] == 0)
            return mesh_io_fail(c, "unsupported OFF variant '%s'", mesh_io_show(&t, shown, sizeof shown));
    if (mesh_io_next(c, &t, 0)) {
        if (mesh_io_tok_is(&t, "BINARY")) return mesh_io_fail(c, "binary OFF is not supported");
        c->pos = (size_t)(t.s - c->text);              /* counts on the header line */
    }
    return 0;
}

/* Reads the "V F [E]" counts line and checks the limits. */
MESH_IO_FN int mesh_io_off_counts(mesh_io_ctx *c, size_t *nv, size_t *nf)
{
    long long v = 0, f = 0;
    if (mesh_io_need_int(c, 1, "vertex count", &v) || mesh_io_need_int(c, 0, "face count", &f))
        return 1;
    if (v < 0 || f < 0) return mesh_io_fail(c, "negative count");
    if (v > (long long)MESH_IO_MAX_VERTICES)
        return mesh_io_fail(c, "too large: %lld vertices (limit %zu)", v, MESH_IO_MAX_VERTICES);
    if (f > (long long)MESH_IO_MAX_TRIANGLES)
        return mesh_io_fail(c, "too large: %lld faces (limit %zu)", f, MESH_IO_MAX_TRIANGLES);
    *nv = (size_t)v;
    *nf = (size_t)f;
    mesh_io_skip_line(c);                              /* edge count ignored */
    return 0;
}

/* Reads one OFF face line "n i0 ... i(n-1) [color]" against nv vertices. */
MESH_IO_FN int mesh_io_off_face(mesh_io_ctx *c, mesh_io_builder *b, size_t nv)
{
    mesh_io_fan fan = {0, 0, 0};
    long long n = 0, k, idx = 0;
    if (mesh_io_need_int(c, 1, "face vertex count", &n)) return 1;
    if (n < 3) return mesh_io_fail(c, "face with fewer than 3 vertices");
    for (k = 0; k < n; k++) {
        if (mesh_io_need_int(c, 0, "face index", &idx)) return 1;
        if (idx < 0 || idx >= (long long)nv)
            return mesh_io_fail(c, "face index %lld out of range (%zu vertices)", idx, nv);
        if (mesh_io_fan_add(c, b, &fan, (uint32_t)idx)) return 1;
    }
    mesh_io_skip_line(c);
    return 0;
}

/* Reads an OFF file. */
MESH_IO_FN int mesh_io_read_off(mesh_io_ctx *c, mesh_io_builder *b)
{
    size_t nv = 0, nf = 0, i;
    float xyz[3] = {0, 0, 0};
    c->comments = 1;
    if (mesh_io_off_header(c) || mesh_io_off_counts(c, &nv, &nf)) return 1;
    for (i = 0; i < nv; i++) {
        if (mesh_io_need_xyz(c, 1, xyz) || mesh_io_add_vertex(c, b, xyz)) return 1;
        mesh_io_skip_line(c);
    }
    for (i = 0; i < nf; i++)
        if (mesh_io_off_face(c, b, nv)) return 1;
    return 0;
}

/* ---- PLY header ------------------------------------------------------------------------- */

/* Maps a PLY type name to MESH_IO_I8..MESH_IO_F64, or 0 if unknown. */
MESH_IO_FN int mesh_io_ply_type(const mesh_io_token *t)
{
    static const char *const names[] = {"char", "int8", "uchar", "uint8", "short", "int16",
                                        "ushort", "uint16", "int", "int32", "uint", "uint32",
                                        "float", "float32", "double", "float64"};
    int i;
    for (i = 0; i < 16; i++)
        if (mesh_io_tok_is(t, names[i])) return MESH_IO_I8 + i / 2;
    return 0;
}

/* Size in bytes of a PLY type. */
MESH_IO_FN size_t mesh_io_ply_size(int type)
{
    static const size_t sizes[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
    return sizes[type];
}

/* Reads one type name token from the header line. */
MESH_IO_FN int mesh_io_ply_type_token(mesh_io_ctx *c, int *type)
{
    mesh_io_token t;
    char shown[48];
    if (!mesh_io_next(c, &t, 0)) return mesh_io_fail(c, "incomplete property line");
    *type = mesh_io_ply_type(&t);
    if (!*type) return mesh_io_fail(c, "unknown property type '%s'", mesh_io_show(&t, shown, sizeof shown));
    return 0;
}

/* Parses "format <ascii|binary_little_endian|binary_big_endian> 1.0". */
MESH_IO_FN int mesh_io_ply_format_line(mesh_io_ctx *c, mesh_io_ply_header *h)
{
    mesh_io_token t;
    char shown[48];
    if (!mesh_io_next(c, &t, 0)) return mesh_io_fail(c, "incomplete format line");
    if (mesh_io_tok_is(&t, "ascii")) h->format = MESH_IO_ASCII;
    else if (mesh_io_tok_is(&t, "binary_little_endian")) h->format = MESH_IO_LE;
    else if (mesh_io_tok_is(&t, "binary_big_endian")) h->format = MESH_IO_BE;
    else return mesh_io_fail(c, "unknown PLY format '%s'", mesh_io_show(&t, shown, sizeof shown));
    if (!mesh_io_next(c, &t, 0) || !mesh_io_tok_is(&t, "1.0"))
        return mesh_io_fail(c, "unsupported PLY version (expected 1.0)");
    return 0;
}

/* Parses "element <name> <count>"; the vertex and face counts are checked against limits. */
MESH_IO_FN int mesh_io_ply_element_line(mesh_io_ctx *c, mesh_io_ply_header *h)
{
    mesh_io_token name;
    mesh_io_ply_element *e = &h->elements[h->element_count];
    long long n = 0;
    if (h->element_count == MESH_IO_PLY_MAX_ELEMENTS) return mesh_io_fail(c, "too many elements");
    if (!mesh_io_next(c, &name, 0)) return mesh_io_fail(c, "element without a name");
    if (mesh_io_need_int(c, 0, "element count", &n)) return 1;
    if (n < 0) return mesh_io_fail(c, "negative element count");
    memset(e, 0, sizeof *e);
    if (mesh_io_tok_is(&name, "vertex")) e->kind = MESH_IO_KIND_VERTEX;
    if (mesh_io_tok_is(&name, "face")) e->kind = MESH_IO_KIND_FACE;
    if ((e->kind == MESH_IO_KIND_VERTEX && h->vertex_element) ||
        (e->kind == MESH_IO_KIND_FACE && h->face_element))
        return mesh_io_fail(c, "duplicate element");
    if (e->kind == MESH_IO_KIND_VERTEX && n > (long long)MESH_IO_MAX_VERTICES)
        return mesh_io_fail(c, "too large: %lld vertices (limit %zu)", n, MESH_IO_MAX_VERTICES);
    if (e->kind == MESH_IO_KIND_FACE && n > (long long)MESH_IO_MAX_TRIANGLES)
        return mesh_io_fail(c, "too large: %lld faces (limit %zu)", n, MESH_IO_MAX_TRIANGLES);
    if (n > MESH_IO_PLY_MAX_ROWS) return mesh_io_fail(c, "too large: element count %lld", n);
    e->count = (size_t)n;
    e->first = h->property_count;
    if (e->kind == MESH_IO_KIND_VERTEX) h->vertex_element = h->element_count + 1;
    if (e->kind == MESH_IO_KIND_VERTEX) h->vertex_count = e->count;
    if (e->kind == MESH_IO_KIND_FACE) h->face_element = h->element_count + 1;
    h->element_count++;
    return 0;
}

/* Gives a property its meaning (x, y, z, face index list) and checks its type. */
MESH_IO_FN int mesh_io_ply_role(mesh_io_ctx *c, mesh_io_ply_element *e, mesh_io_ply_property *p,
                                const mesh_io_token *name)
{
    int role = 0;
    char shown[48];
    if (e->kind == MESH_IO_KIND_VERTEX)
        role = mesh_io_tok_is(name, "x") ? MESH_IO_ROLE_X : mesh_io_tok_is(name, "y") ? MESH_IO_ROLE_Y
             : mesh_io_tok_is(name, "z") ? MESH_IO_ROLE_Z : 0;
    else if (e->kind == MESH_IO_KIND_FACE &&
             (mesh_io_tok_is(name, "vertex_indices") || mesh_io_tok_is(name, "vertex_index")))
        role = MESH_IO_ROLE_FACE;
    if (!role) return 0;
    mesh_io_show(name, shown, sizeof shown);
    if (e->roles & (1u << role)) return mesh_io_fail(c, "duplicate property '%s'", shown);
    if (role != MESH_IO_ROLE_FACE && p->count_type)
        return mesh_io_fail(c, "property '%s' must not be a list", shown);
    if (role == MESH_IO_ROLE_FACE && (!p->count_type || p->type >= MESH_IO_F32))
        return mesh_io_fail(c, "property '%s' must be a list of integers", shown);
    p->role = role;
    e->roles |= 1u << role;
    return 0;
}

/* Parses "property <type> <name>" or "property list <count type> <item type> <name>". */
MESH_IO_FN int mesh_io_ply_property_line(mesh_io_ctx *c, mesh_io_ply_header *h)
{
    mesh_io_ply_property p = {0, 0, 0};
    mesh_io_token t;
    char shown[48];
    if (!h->element_count) return mesh_io_fail(c, "property before any element");
    if (h->property_count == MESH_IO_PLY_MAX_PROPERTIES) return mesh_io_fail(c, "too many properties");
    if (!mesh_io_next(c, &t, 0)) return mesh_io_fail(c, "incomplete property line");
    if (mesh_io_tok_is(&t, "list")) {
        if (mesh_io_ply_type_token(c, &p.count_type) || mesh_io_ply_type_token(c, &p.type)) return 1;
        if (p.count_type >= MESH_IO_F32) return mesh_io_fail(c, "list count type must be an integer type");
    } else if (!(p.type = mesh_io_ply_type(&t))) {
        return mesh_io_fail(c, "unknown property type '%s'", mesh_io_show(&t, shown, sizeof shown));
    }
    if (!mesh_io_next(c, &t, 0)) return mesh_io_fail(c, "property without a name");
    if (mesh_io_ply_role(c, &h->elements[h->element_count - 1], &p, &t)) return 1;
    h->properties[h->property_count++] = p;
    h->elements[h->element_count - 1].property_count++;
    return 0;
}

/* Handles one header line; sets *done on "end_header". */
MESH_IO_FN int mesh_io_ply_header_line(mesh_io_ctx *c, mesh_io_ply_header *h, int *done)
{
    mesh_io_token t;
    char shown[48];
    int rc = 0;
    if (c->pos >= c->size) return mesh_io_fail(c, "unexpected end of file in header (no end_header)");
    if (!mesh_io_next(c, &t, 0)) rc = 0;                          /* blank line */
    else if (mesh_io_tok_is(&t, "format")) rc = mesh_io_ply_format_line(c, h);
    else if (mesh_io_tok_is(&t, "element")) rc = mesh_io_ply_element_line(c, h);
    else if (mesh_io_tok_is(&t, "property")) rc = mesh_io_ply_property_line(c, h);
    else if (mesh_io_tok_is(&t, "end_header")) *done = 1;
    else if (!mesh_io_tok_is(&t, "comment") && !mesh_io_tok_is(&t, "obj_info"))
        rc = mesh_io_fail(c, "unknown header line '%s'", mesh_io_show(&t, shown, sizeof shown));
    if (!rc) mesh_io_skip_line(c);
    return rc;
}

/* Checks the parsed header has a format, x/y/z and a face index list. */
MESH_IO_FN int mesh_io_ply_check(mesh_io_ctx *c, const mesh_io_ply_header *h)
{
    unsigned xyz = (1u << MESH_IO_ROLE_X) | (1u << MESH_IO_ROLE_Y) | (1u << MESH_IO_ROLE_Z);
    size_t line = c->line;
    c->line = 0;
    if (!h->format) return mesh_io_fail(c, "missing format line");
    if (!h->vertex_element) return mesh_io_fail(c, "no vertex element");
    if ((h->elements[h->vertex_element - 1].roles & xyz) != xyz)
        return mesh_io_fail(c, "vertex element lacks an x, y or z property");
    if (!h->face_element) return mesh_io_fail(c, "no faces (no face element)");
    if (!(h->elements[h->face_element - 1].roles & (1u << MESH_IO_ROLE_FACE)))
        return mesh_io_fail(c, "face element has no vertex_indices list");
    c->line = h->format == MESH_IO_ASCII ? line : 0;
    return 0;
}

/* Reads the header, from "ply" to "end_header" (data starts after that line). */
MESH_IO_FN int mesh_io_ply_header_read(mesh_io_ctx *c, mesh_io_ply_header *h)
{
    mesh_io_token t;
    int done = 0;
    c->comments = 0;
    if (!mesh_io_next(c, &t, 0) || !mesh_io_tok_is(&t, "ply"))
        return mesh_io_fail(c, "not a PLY file (missing 'ply' magic)");
    mesh_io_skip_line(c);
    while (!done)
        if (mesh_io_ply_header_line(c, h, &done)) return 1;
    return mesh_io_ply_check(c, h);
}

/* ---- PLY data ----------------------------------------------------------------------------- */

/* Decodes one binary value of the given type (little or big endian) to a double. */
MESH_IO_FN double mesh_io_ply_decode(const unsigned char *p, int type, int big)
{
    size_t i, n = mesh_io_ply_size(type);
    uint64_t bits = 0;
    uint32_t u32;
    float f;
    double d;
    for (i = 0; i < n; i++) bits |= (uint64_t)p[i] << (8 * (big ? n - 1 - i : i));
    switch (type) {
    case MESH_IO_I8: return bits < 0x80u ? (double)bits : (double)bits - 256.0;
    case MESH_IO_I16: return bits < 0x8000u ? (double)bits : (double)bits - 65536.0;
    case MESH_IO_I32: return bits < 0x80000000u ? (double)bits : (double)bits - 4294967296.0;
    case MESH_IO_F32:
        u32 = (uint32_t)bits;
        memcpy(&f, &u32, sizeof f);
        return (double)f;
    case MESH_IO_F64:
        memcpy(&d, &bits, sizeof d);
        return d;
    default: return (double)bits;       /* unsigned integer types */
    }
}

/* Reads one scalar of the given type (ascii token or binary bytes). */
MESH_IO_FN int mesh_io_ply_value(mesh_io_ctx *c, const mesh_io_ply_header *h, int type, double *out)
{
    size_t n = mesh_io_ply_size(type);
    if (h->format == MESH_IO_ASCII) return mesh_io_need_double(c, 1, "property value", out);
    if (c->size - c->pos < n) return mesh_io_fail(c, "unexpected end of file (truncated data)");
    *out = mesh_io_ply_decode((const unsigned char *)c->text + c->pos, type, h->format == MESH_IO_BE);
    c->pos += n;
    return 0;
}

/* Reads one integer of an integer type (list counts and indices). */
MESH_IO_FN int mesh_io_ply_int(mesh_io_ctx *c, const mesh_io_ply_header *h, int type, long long *out)
{
    double v = 0;
    if (h->format == MESH_IO_ASCII) return mesh_io_need_int(c, 1, "integer", out);
    if (mesh_io_ply_value(c, h, type, &v)) return 1;
    *out = (long long)v;                  /* exact: at most 32-bit integers */
    return 0;
}

/* Skips n list items; binary data is checked against the remaining bytes first. */
MESH_IO_FN int mesh_io_ply_skip(mesh_io_ctx *c, const mesh_io_ply_header *h, int type, long long n)
{
    size_t size = mesh_io_ply_size(type);
    long long k;
    double v = 0;
    if (h->format != MESH_IO_ASCII) {
        if ((unsigned long long)n > (c->size - c->pos) / size)
            return mesh_io_fail(c, "unexpected end of file (truncated data)");
        c->pos += (size_t)n * size;
        return 0;
    }
    for (k = 0; k < n; k++)
        if (mesh_io_ply_value(c, h, type, &v)) return 1;
    return 0;
}

/* Reads one list property; the face index list is fan-triangulated, others skipped. */
MESH_IO_FN int mesh_io_ply_list(mesh_io_ctx *c, const mesh_io_ply_header *h,
                                const mesh_io_ply_property *p, mesh_io_builder *b)
{
    mesh_io_fan fan = {0, 0, 0};
    long long n = 0, k, idx = 0;
    if (mesh_io_ply_int(c, h, p->count_type, &n)) return 1;
    if (n < 0) return mesh_io_fail(c, "negative list length %lld", n);
    if (p->role != MESH_IO_ROLE_FACE) return mesh_io_ply_skip(c, h, p->type, n);
    if (n < 3) return mesh_io_fail(c, "face with fewer than 3 vertices");
    if (h->format != MESH_IO_ASCII &&
        (unsigned long long)n > (c->size - c->pos) / mesh_io_ply_size(p->type))
        return mesh_io_fail(c, "unexpected end of file (truncated data)");
    for (k = 0; k < n; k++) {
        if (mesh_io_ply_int(c, h, p->type, &idx)) return 1;
        if (idx < 0 || idx >= (long long)h->vertex_count)
            return mesh_io_fail(c, "face index %lld out of range (%zu vertices)", idx, h->vertex_count);
        if (mesh_io_fan_add(c, b, &fan, (uint32_t)idx)) return 1;
    }
    return 0;
}

/* Reads one row of an element; a vertex row appends its x, y, z. */
MESH_IO_FN int mesh_io_ply_row(mesh_io_ctx *c, const mesh_io_ply_header *h,
                               const mesh_io_ply_element *e, mesh_io_builder *b)
{
    float xyz[3] = {0, 0, 0};
    size_t i;
    for (i = 0; i < e->property_count; i++) {
        const mesh_io_ply_property *p = &h->properties[e->first + i];
        double v = 0;
        if (p->count_type) {
            if (mesh_io_ply_list(c, h, p, b)) return 1;
        } else {
            if (mesh_io_ply_value(c, h, p->type, &v)) return 1;
            if (p->role && mesh_io_coord(c, v, &xyz[p->role - MESH_IO_ROLE_X])) return 1;
        }
    }
    return e->kind == MESH_IO_KIND_VERTEX ? mesh_io_add_vertex(c, b, xyz) : 0;
}

/* Reads a PLY file: header, then every element's rows in order. */
MESH_IO_FN int mesh_io_read_ply(mesh_io_ctx *c, mesh_io_builder *b)
{
    mesh_io_ply_header h;
    size_t i, r;
    memset(&h, 0, sizeof h);
    if (mesh_io_ply_header_read(c, &h)) return 1;
    for (i = 0; i < h.element_count; i++) {
        const mesh_io_ply_element *e = &h.elements[i];
        if (!e->property_count) continue;  /* rows without properties take no space */
        for (r = 0; r < e->count; r++)
            if (mesh_io_ply_row(c, &h, e, b)) return 1;
    }
    return 0;
}

/* ---- reading: entry points ------------------------------------------------------------- */

/* Format from the file extension (case-insensitive), or 0. */
MESH_IO_FN int mesh_io_format_of(const char *path)
{
    const char *dot = strrchr(path, '.');
    if (!dot || strchr(dot, '/') || strchr(dot, '\\')) return 0;
    if (mesh_io_ieq(dot + 1, "obj")) return MESH_IO_OBJ;
    if (mesh_io_ieq(dot + 1, "off")) return MESH_IO_OFF;
    if (mesh_io_ieq(dot + 1, "ply")) return MESH_IO_PLY;
    return 0;
}

/* Reads the whole file (fopen/fread) into a NUL-terminated malloc'd buffer. */
MESH_IO_FN int mesh_io_slurp(mesh_io_ctx *c, char **data, size_t *size)
{
    FILE *f = fopen(c->path, "rb");
    char *buf = NULL;
    size_t len = 0, cap = 0;
    int failed;
    if (!f) return mesh_io_fail(c, "cannot open: %s", strerror(errno));
    for (;;) {
        size_t got;
        if (cap - len < 2) {
            void *p = mesh_io_grow(buf, &cap, cap < 65536 ? 65536 : cap + 1, 1);
            if (!p) break;
            buf = (char *)p;
        }
        got = fread(buf + len, 1, cap - len - 1, f);
        len += got;
        if (got == 0) break;
    }
    failed = ferror(f) || !feof(f);
    fclose(f);
    if (failed) {
        free(buf);
        return mesh_io_fail(c, "read error (or out of memory)");
    }
    buf[len] = 0;
    *data = buf;
    *size = len;
    return 0;
}

/* Reads an .obj, .off or .ply file into out (see the top of this file). */
MESH_IO_FN int mesh_io_read(const char *path, mesh_io_mesh *out, char *error, size_t error_size)
{
    mesh_io_ctx c;
    mesh_io_builder b;
    char *data = NULL;
    size_t size = 0;
    int format, rc;
    memset(&c, 0, sizeof c);
    memset(&b, 0, sizeof b);
    c.path = path ? path : "(null)";
    c.error = error;
    c.error_size = error_size;
    if (error && error_size) error[0] = 0;
    if (!out) return mesh_io_fail(&c, "no output mesh given");
    memset(out, 0, sizeof *out);
    if (!path) return mesh_io_fail(&c, "no file name given");
    format = mesh_io_format_of(path);
    if (!format) return mesh_io_fail(&c, "unknown file extension (expected .obj, .off or .ply)");
    if (mesh_io_slurp(&c, &data, &size)) return 1;
    c.text = data;
    c.size = size;
    c.line = 1;
    rc = format == MESH_IO_OBJ ? mesh_io_read_obj(&c, &b)
       : format == MESH_IO_OFF ? mesh_io_read_off(&c, &b) : mesh_io_read_ply(&c, &b);
    if (!rc) rc = mesh_io_finish(&c, &b);
    free(data);
    if (rc) {
        free(b.m.positions);
        free(b.m.indices);
        return 1;
    }
    *out = b.m;
    return 0;
}

/* Frees a mesh from mesh_io_read and zeroes it; NULL-safe. */
MESH_IO_FN void mesh_io_free(mesh_io_mesh *mesh)
{
    if (!mesh) return;
    free(mesh->positions);
    free(mesh->indices);
    memset(mesh, 0, sizeof *mesh);
}

/* ---- writing ------------------------------------------------------------------------------ */

typedef struct mesh_io_out {   /* buffered binary output */
    FILE *f;
    unsigned char buf[8192];
    size_t len;
    int failed;
} mesh_io_out;

/* Appends bytes to the output buffer, flushing when full. */
MESH_IO_FN void mesh_io_put(mesh_io_out *o, const unsigned char *p, size_t n)
{
    if (o->len + n > sizeof o->buf) {
        if (fwrite(o->buf, 1, o->len, o->f) != o->len) o->failed = 1;
        o->len = 0;
    }
    memcpy(o->buf + o->len, p, n);
    o->len += n;
}

/* Appends a 32-bit value little-endian. */
MESH_IO_FN void mesh_io_put_u32(mesh_io_out *o, uint32_t v)
{
    unsigned char b[4];
    b[0] = (unsigned char)(v & 0xff);
    b[1] = (unsigned char)((v >> 8) & 0xff);
    b[2] = (unsigned char)((v >> 16) & 0xff);
    b[3] = (unsigned char)(v >> 24);
    mesh_io_put(o, b, 4);
}

/* Checks the writer's arguments: pointers present, sizes in range, indices valid. */
MESH_IO_FN int mesh_io_write_check(mesh_io_ctx *c, const float *positions, size_t vertex_count,
                                   const uint32_t *indices, size_t triangle_count)
{
    size_t i;
    if (vertex_count && !positions) return mesh_io_fail(c, "positions are NULL");
    if (triangle_count && !indices) return mesh_io_fail(c, "indices are NULL");
    if (vertex_count > 0x7fffffffu || triangle_count > 0x7fffffffu)
        return mesh_io_fail(c, "too large to write");
    for (i = 0; i < 3 * triangle_count; i++)
        if (indices[i] >= vertex_count)
            return mesh_io_fail(c, "triangle %zu: index %lu out of range (%zu vertices)", i / 3,
                                (unsigned long)indices[i], vertex_count);
    return 0;
}

/* Writes the vertex and face records in binary little-endian. */
MESH_IO_FN void mesh_io_write_data(mesh_io_out *o, const float *positions,
                                   const unsigned char *colors, size_t vertex_count,
                                   const uint32_t *indices, size_t triangle_count)
{
    static const unsigned char three = 3;
    size_t i, k;
    for (i = 0; i < vertex_count; i++) {
        for (k = 0; k < 3; k++) {
            uint32_t bits;
            memcpy(&bits, positions + 3 * i + k, sizeof bits);
            mesh_io_put_u32(o, bits);
        }
        if (colors) mesh_io_put(o, colors + 3 * i, 3);
    }
    for (i = 0; i < triangle_count; i++) {
        mesh_io_put(o, &three, 1);
        for (k = 0; k < 3; k++) mesh_io_put_u32(o, indices[3 * i + k]);
    }
    if (o->len && fwrite(o->buf, 1, o->len, o->f) != o->len) o->failed = 1;
    o->len = 0;
}

/* Writes a binary little-endian PLY with optional per-vertex rgb colors. Returns 0 on success. */
MESH_IO_FN int mesh_io_write_ply(const char *path, const float *positions,
                                 const unsigned char *colors, size_t vertex_count,
                                 const uint32_t *indices, size_t triangle_count, char *error,
                                 size_t error_size)
{
    mesh_io_ctx c;
    mesh_io_out *o;
    int failed;
    memset(&c, 0, sizeof c);
    c.path = path ? path : "(null)";
    c.error = error;
    c.error_size = error_size;
    if (error && error_size) error[0] = 0;
    if (!path) return mesh_io_fail(&c, "no file name given");
    if (mesh_io_write_check(&c, positions, vertex_count, indices, triangle_count)) return 1;
    o = (mesh_io_out *)calloc(1, sizeof *o);
    if (!o) return mesh_io_fail(&c, "out of memory");
    o->f = fopen(path, "wb");
    if (!o->f) {
        free(o);
        return mesh_io_fail(&c, "cannot create: %s", strerror(errno));
    }
    fprintf(o->f, "ply\nformat binary_little_endian 1.0\ncomment written by mesh_io.h\n"
                  "element vertex %zu\nproperty float x\nproperty float y\nproperty float z\n%s"
                  "element face %zu\nproperty list uchar int vertex_indices\nend_header\n",
            vertex_count,
            colors ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "",
            triangle_count);
    mesh_io_write_data(o, positions, colors, vertex_count, indices, triangle_count);
    failed = o->failed || ferror(o->f);
    failed |= fclose(o->f) != 0;
    free(o);
    if (failed) {
        remove(path);
        return mesh_io_fail(&c, "write error");
    }
    return 0;
}

#endif /* MESH_IO_H */
