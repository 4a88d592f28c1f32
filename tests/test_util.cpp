#include "test_util.h"

#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sys/stat.h>
#include <algorithm>
#include <thread>
#include <atomic>

ravac_mesh_desc TestMesh::desc() const
{
    ravac_mesh_desc d;
    std::memset(&d, 0, sizeof d);
    d.positions = positions.data();
    d.vertex_count = vertex_count();
    d.indices = indices.data();
    d.triangle_count = triangle_count();
    return d;
}

static bool is_dir(const std::string &p)
{
    struct stat st;
    return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string corpus_dir()
{
    const char *env = std::getenv("RAVAC_DATA");
    if (env && is_dir(env)) return env;
    const char *candidates[] = {"../shared/data", "../../shared/data"};
    for (const char *c : candidates)
        if (is_dir(std::string(c) + "/meshes")) return c;
    return std::string();
}

void report_skip(const char *what)
{
    static std::set<std::string> said;
    if (said.insert(what).second)
        std::printf("SKIPPED (no ../shared/data corpus): %s\n", what);
}

bool load_obj(const std::string &path, TestMesh &out)
{
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    std::string full = corpus_dir() + "/" + path;
    if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, full.c_str(), nullptr, true))
        return false;
    out.positions.assign(attrib.vertices.begin(), attrib.vertices.end());
    out.indices.clear();
    for (const auto &s : shapes)
        for (const auto &ix : s.mesh.indices) out.indices.push_back((uint32_t)ix.vertex_index);
    return !out.indices.empty();
}

static void grid_triangles(TestMesh &m, int nx, int ny, bool wrap_x, Rng &rng)
{
    int cols = wrap_x ? nx : nx - 1;
    for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i < cols; ++i) {
            uint32_t a = (uint32_t)(j * nx + i), b = (uint32_t)(j * nx + (i + 1) % nx);
            uint32_t c = (uint32_t)((j + 1) * nx + i), d = (uint32_t)((j + 1) * nx + (i + 1) % nx);
            if (rng.below(2)) {
                uint32_t t[6] = {a, b, d, a, d, c};
                m.indices.insert(m.indices.end(), t, t + 6);
            } else {
                uint32_t t[6] = {a, b, c, b, d, c};
                m.indices.insert(m.indices.end(), t, t + 6);
            }
        }
}

TestMesh make_plane(int nx, int ny, unsigned seed, float jitter)
{
    TestMesh m;
    Rng rng(seed);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            double x = (double)i / (nx - 1), y = (double)j / (ny - 1);
            if (i > 0 && i < nx - 1) x += (rng.uniform() - 0.5) * jitter / (nx - 1);
            if (j > 0 && j < ny - 1) y += (rng.uniform() - 0.5) * jitter / (ny - 1);
            m.positions.push_back((float)x);
            m.positions.push_back((float)y);
            m.positions.push_back(0.0f);
        }
    grid_triangles(m, nx, ny, false, rng);
    return m;
}

TestMesh make_cylinder(int n_around, int n_up, float r, float h, unsigned seed)
{
    TestMesh m;
    Rng rng(seed);
    const double pi = 3.14159265358979323846;
    for (int j = 0; j < n_up; ++j)
        for (int i = 0; i < n_around; ++i) {
            double a = 2.0 * pi * (i + (rng.uniform() - 0.5) * 0.35) / n_around;
            double z = h * (double)j / (n_up - 1);
            if (j > 0 && j < n_up - 1) z += (rng.uniform() - 0.5) * 0.35 * h / (n_up - 1);
            m.positions.push_back((float)(r * std::cos(a)));
            m.positions.push_back((float)(r * std::sin(a)));
            m.positions.push_back((float)z);
        }
    grid_triangles(m, n_around, n_up, true, rng);
    return m;
}

TestMesh make_sphere(int levels, unsigned seed, float jitter)
{
    TestMesh m;
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    double v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                       {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    uint32_t f[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
                         {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                         {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
                         {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    std::vector<double> p;
    for (auto &q : v) {
        double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        for (int k = 0; k < 3; ++k) p.push_back(q[k] / n);
    }
    std::vector<uint32_t> tri(&f[0][0], &f[0][0] + 60);
    for (int l = 0; l < levels; ++l) {
        std::vector<uint32_t> next;
        std::vector<std::pair<uint64_t, uint32_t>> mids;
        auto mid = [&](uint32_t a, uint32_t b) {
            uint64_t key = a < b ? ((uint64_t)a << 32 | b) : ((uint64_t)b << 32 | a);
            for (auto &e : mids)
                if (e.first == key) return e.second;
            double q[3], n = 0;
            for (int k = 0; k < 3; ++k) { q[k] = p[3 * a + k] + p[3 * b + k]; n += q[k] * q[k]; }
            n = std::sqrt(n);
            uint32_t id = (uint32_t)(p.size() / 3);
            for (int k = 0; k < 3; ++k) p.push_back(q[k] / n);
            mids.push_back({key, id});
            return id;
        };
        for (size_t i = 0; i < tri.size(); i += 3) {
            uint32_t a = tri[i], b = tri[i + 1], c = tri[i + 2];
            uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
            uint32_t nt[12] = {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca};
            next.insert(next.end(), nt, nt + 12);
        }
        tri.swap(next);
    }
    /* jitter tangentially by a fraction of the local edge length, then re-project */
    Rng rng(seed);
    double edge = 1.1 / std::pow(2.0, levels);
    for (size_t i = 0; i < p.size(); i += 3) {
        double q[3], n = 0;
        for (int k = 0; k < 3; ++k) { q[k] = p[i + k] + (rng.uniform() - 0.5) * jitter * edge; n += q[k] * q[k]; }
        n = std::sqrt(n);
        for (int k = 0; k < 3; ++k) m.positions.push_back((float)(q[k] / n));
    }
    m.indices = tri;
    return m;
}

void append_mesh(TestMesh &a, const TestMesh &b, float dx)
{
    uint32_t base = (uint32_t)a.vertex_count();
    for (size_t i = 0; i < b.positions.size(); ++i)
        a.positions.push_back(b.positions[i] + (i % 3 == 0 ? dx : 0.0f));
    for (uint32_t ix : b.indices) a.indices.push_back(ix + base);
}

/* Every block carries its size in a 16-byte prefix so the counter can track bytes. */
static void *counting_allocate(size_t size, void *user)
{
    CountingAllocator *c = static_cast<CountingAllocator *>(user);
    ++c->calls;
    if (c->fail_at && c->calls == c->fail_at) return nullptr;
    unsigned char *p = static_cast<unsigned char *>(std::malloc(size + 16));
    if (!p) return nullptr;
    std::memcpy(p, &size, sizeof size);
    ++c->live;
    c->bytes += size;
    if (c->bytes > c->peak_bytes) c->peak_bytes = c->bytes;
    return p + 16;
}

static void counting_deallocate(void *pointer, void *user)
{
    CountingAllocator *c = static_cast<CountingAllocator *>(user);
    if (!pointer) return;
    unsigned char *p = static_cast<unsigned char *>(pointer) - 16;
    size_t size;
    std::memcpy(&size, p, sizeof size);
    c->bytes -= size;
    --c->live;
    std::free(p);
}

ravac_allocator CountingAllocator::get()
{
    ravac_allocator a;
    a.allocate = counting_allocate;
    a.deallocate = counting_deallocate;
    a.user = this;
    return a;
}

ravac_shape *create_shape(const TestMesh &mesh, const ravac_shape_options *options,
                          ravac_status *status)
{
    ravac_mesh_desc d = mesh.desc();
    ravac_shape *s = nullptr;
    ravac_status st = ravac_shape_create(&d, options, &s);
    if (status) *status = st;
    return s;
}

static const double kLimbDirections[8][3] = {{1, 0, 0}, {-1, 0.2, 0}, {0, 1, 0.1}, {0.1, -1, 0},
                                             {0, 0, 1}, {0, 0.1, -1}, {0.6, 0.6, 0.5}, {-0.6, -0.5, 0.6}};

TestMesh make_hedgehog(int levels, int limbs, std::vector<uint32_t> *tips, unsigned seed)
{
    TestMesh m = make_sphere(levels, seed, 0.2f);
    std::vector<double> dirs;
    for (int k = 0; k < limbs; ++k) {
        const double *d = kLimbDirections[k];
        double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int c = 0; c < 3; ++c) dirs.push_back(d[c] / n);
    }
    std::vector<double> best(limbs, -2.0);
    if (tips) tips->assign(limbs, 0);
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        float *p = &m.positions[3 * v];
        double r = 1.0;
        for (int k = 0; k < limbs; ++k) {
            double dot = p[0] * dirs[3 * k] + p[1] * dirs[3 * k + 1] + p[2] * dirs[3 * k + 2];
            double ang = std::acos(std::max(-1.0, std::min(1.0, dot)));
            r += (1.0 + 0.15 * k) * std::exp(-ang * ang / (2 * 0.18 * 0.18));
            if (tips && dot > best[k]) {
                best[k] = dot;
                (*tips)[k] = (uint32_t)v;
            }
        }
        for (int c = 0; c < 3; ++c) p[c] = (float)(p[c] * r);
    }
    return m;
}

void transform_mesh(TestMesh &m, double angle, float scale, const float t[3])
{
    double ax[3] = {0.48, 0.6, 0.64}; /* unit axis */
    double c = std::cos(angle), s = std::sin(angle);
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        double p[3] = {m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]}, q[3];
        double d = ax[0] * p[0] + ax[1] * p[1] + ax[2] * p[2];
        double x[3] = {ax[1] * p[2] - ax[2] * p[1], ax[2] * p[0] - ax[0] * p[2], ax[0] * p[1] - ax[1] * p[0]};
        for (int k = 0; k < 3; ++k) q[k] = p[k] * c + x[k] * s + ax[k] * d * (1 - c);
        for (int k = 0; k < 3; ++k) m.positions[3 * v + k] = (float)(q[k] * scale + t[k]);
    }
}

TestMesh renumber(const TestMesh &m, unsigned seed, std::vector<uint32_t> &new_of_old)
{
    Rng rng(seed);
    size_t n = m.vertex_count(), t = m.triangle_count();
    new_of_old.resize(n);
    for (size_t i = 0; i < n; ++i) new_of_old[i] = (uint32_t)i;
    for (size_t i = n; i > 1; --i) std::swap(new_of_old[i - 1], new_of_old[rng.next() % i]);
    TestMesh r;
    r.positions.resize(m.positions.size());
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) r.positions[3 * new_of_old[i] + k] = m.positions[3 * i + k];
    std::vector<size_t> order(t);
    for (size_t i = 0; i < t; ++i) order[i] = i;
    for (size_t i = t; i > 1; --i) std::swap(order[i - 1], order[rng.next() % i]);
    for (size_t i = 0; i < t; ++i) {
        int rot = (int)(rng.next() % 3); /* rotate the corners, keeping the orientation */
        for (int k = 0; k < 3; ++k) r.indices.push_back(new_of_old[m.indices[3 * order[i] + (k + rot) % 3]]);
    }
    return r;
}

void thread_parallel_for(size_t count, void (*body)(size_t, void *), void *context, void *user)
{
    size_t threads = (size_t)(intptr_t)user;
    if (threads < 1) threads = 1;
    std::vector<std::thread> pool;
    std::atomic<size_t> next(0);
    for (size_t t = 0; t < threads; ++t)
        pool.emplace_back([&] {
            for (size_t i; (i = next.fetch_add(1)) < count;) body(i, context);
        });
    for (auto &th : pool) th.join();
}
