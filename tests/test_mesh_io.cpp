// Tests for examples/mesh_io.h: each reader, the PLY writer, and hostile/malformed input.
// Files are written to build/tmp-mesh-io/<pid>/ (tests run from the project root); the
// per-process directory keeps concurrent runs (plain and sanitizer suites) apart, and is
// removed when the program ends.
#include <doctest/doctest.h>

#include "mesh_io.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <set>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace {

// The per-process temporary directory; remembers what it handed out and removes it at exit.
struct TmpDir {
    std::string dir;
    std::set<std::string> paths;
    TmpDir() : dir("build/tmp-mesh-io/" + std::to_string(static_cast<long>(getpid()))) {}
    ~TmpDir()
    {
        for (const std::string &p : paths)
            if (std::remove(p.c_str()) != 0) rmdir(p.c_str());
        rmdir(dir.c_str());
        rmdir("build/tmp-mesh-io");  // only succeeds when no other run is using it
    }
};
TmpDir g_tmp;

// Creates the temporary directory (and build/) if needed; returns "<dir>/<name>".
std::string tmp_path(const std::string &name)
{
    mkdir("build", 0755);
    mkdir("build/tmp-mesh-io", 0755);
    mkdir(g_tmp.dir.c_str(), 0755);
    std::string path = g_tmp.dir + "/" + name;
    g_tmp.paths.insert(path);
    return path;
}

// Writes bytes to build/tmp-mesh-io/<name> and returns the path.
std::string write_file(const std::string &name, const std::string &bytes)
{
    std::string path = tmp_path(name);
    FILE *f = std::fopen(path.c_str(), "wb");
    REQUIRE(f != nullptr);
    REQUIRE(std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size());
    std::fclose(f);
    return path;
}

bool is_zeroed(const mesh_io_mesh &m)
{
    return m.positions == nullptr && m.indices == nullptr && m.vertex_count == 0 &&
           m.triangle_count == 0;
}

// Reads a file that must parse; the mesh is returned (caller frees).
mesh_io_mesh read_ok(const std::string &path)
{
    mesh_io_mesh m;
    char error[256] = "unset";
    int rc = mesh_io_read(path.c_str(), &m, error, sizeof error);
    INFO("error: " << error);
    REQUIRE(rc == 0);
    CHECK(error[0] == 0);
    return m;
}

// Reads a file that must fail; checks the mesh is zeroed and the message is one line naming
// the file and containing `expect`.
void read_fails(const std::string &name, const std::string &bytes, const char *expect)
{
    std::string path = write_file(name, bytes);
    mesh_io_mesh m;
    std::memset(&m, 0x5a, sizeof m);
    char error[256] = "";
    int rc = mesh_io_read(path.c_str(), &m, error, sizeof error);
    INFO("file " << name << ": error: " << error);
    CHECK(rc != 0);
    CHECK(is_zeroed(m));
    CHECK(std::strstr(error, name.c_str()) != nullptr);
    CHECK(std::strchr(error, '\n') == nullptr);
    CHECK(std::strstr(error, expect) != nullptr);
}

std::vector<uint32_t> indices_of(const mesh_io_mesh &m)
{
    return std::vector<uint32_t>(m.indices, m.indices + 3 * m.triangle_count);
}

std::vector<float> positions_of(const mesh_io_mesh &m)
{
    return std::vector<float>(m.positions, m.positions + 3 * m.vertex_count);
}

// Little-endian / big-endian byte builders for binary PLY test data.
struct Bytes {
    std::string s;
    bool big = false;
    void raw(uint64_t bits, int n)
    {
        for (int i = 0; i < n; i++) {
            int shift = 8 * (big ? n - 1 - i : i);
            s += static_cast<char>((bits >> shift) & 0xff);
        }
    }
    void u8(unsigned v) { raw(v, 1); }
    void i16(int v) { raw(static_cast<uint16_t>(v), 2); }
    void i32(int32_t v) { raw(static_cast<uint32_t>(v), 4); }
    void u32(uint32_t v) { raw(v, 4); }
    void f32(float v)
    {
        uint32_t b;
        std::memcpy(&b, &v, 4);
        raw(b, 4);
    }
    void f64(double v)
    {
        uint64_t b;
        std::memcpy(&b, &v, 8);
        raw(b, 8);
    }
};

// A binary PLY with shuffled/mixed-type vertex properties, a vertex list property, an extra
// element between vertex and face, and extra face properties around the index list.
std::string binary_ply(bool big)
{
    std::string header = std::string("ply\nformat ") +
                         (big ? "binary_big_endian" : "binary_little_endian") +
                         " 1.0\n"
                         "comment extra stuff\n"
                         "obj_info whatever\n"
                         "element vertex 4\n"
                         "property float nx\n"
                         "property double z\n"
                         "property uint8 red\n"
                         "property list uchar float extra\n"
                         "property float x\n"
                         "property short y\n"
                         "element edge 2\n"
                         "property int vertex1\n"
                         "property list ushort uint32 stuff\n"
                         "property int vertex2\n"
                         "element face 2\n"
                         "property uchar flags\n"
                         "property list uint8 int32 vertex_indices\n"
                         "property list int char texnumber\n"
                         "element empty 1000000000\n"
                         "end_header\n";
    Bytes b;
    b.big = big;
    b.s = header;
    const float xs[4] = {0.5f, -1.25f, 3.0f, 1e-3f};
    const int ys[4] = {0, -7, 300, 1};
    const double zs[4] = {0.125, 2.5, -4.0, 1e10};
    for (int i = 0; i < 4; i++) {
        b.f32(9.0f);
        b.f64(zs[i]);
        b.u8(200);
        b.u8(static_cast<unsigned>(i));  // list of i floats
        for (int k = 0; k < i; k++) b.f32(7.0f);
        b.f32(xs[i]);
        b.i16(ys[i]);
    }
    for (int e = 0; e < 2; e++) {
        b.i32(e);
        b.raw(3, 2);
        b.u32(1);
        b.u32(2);
        b.u32(3);
        b.i32(e + 1);
    }
    b.u8(1);  // quad
    b.u8(4);
    b.i32(0);
    b.i32(1);
    b.i32(2);
    b.i32(3);
    b.i32(2);  // texnumber list: 2 chars
    b.u8(5);
    b.u8(6);
    b.u8(0);  // triangle
    b.u8(3);
    b.i32(3);
    b.i32(2);
    b.i32(1);
    b.i32(0);
    return b.s;
}

void check_binary_ply_mesh(const mesh_io_mesh &m)
{
    REQUIRE(m.vertex_count == 4);
    REQUIRE(m.triangle_count == 3);
    CHECK(positions_of(m) == std::vector<float>({0.5f, 0.0f, 0.125f, -1.25f, -7.0f, 2.5f, 3.0f,
                                                 300.0f, -4.0f, 1e-3f, 1.0f, 1e10f}));
    CHECK(indices_of(m) == std::vector<uint32_t>({0, 1, 2, 0, 2, 3, 3, 2, 1}));
}

const char *const kCubeObj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";

}  // namespace

TEST_CASE("mesh_io: OBJ with quads, slashes, negative indices, CRLF and ignored records")
{
    std::string obj =
        "# a comment\r\n"
        "mtllib foo.mtl\r\n"
        "o thing\r\n"
        "g group\r\n"
        "\r\n"
        "v 0 0 0\r\n"
        "v 1.5 0 0 1.0\r\n"          // w ignored
        "v 1 1 0 0.2 0.3 0.4\r\n"    // vertex colors ignored
        "v -2e-1 1 0\r\n"
        "v 9 9 9\r\n"                // unreferenced, kept
        "vt 0 0\r\nvt 1 0\r\nvt 1 1\r\n"
        "vn 0 0 1\r\n"
        "usemtl red\r\n"
        "s off\r\n"
        "f 1/1/1 2/2/1 3/3/1 4//1\r\n"  // quad with slashes
        "f -5 -3 -2 # trailing comment\r\n"  // negative: vertices 1 3 4
        "\tf  2/1  3  5  \r\n"
        "l 1 2\r\n"
        "v 5 5 5\r\n"
        "f -1 1 2";                  // last line without newline; -1 = vertex 6
    mesh_io_mesh m = read_ok(write_file("shapes.obj", obj));
    CHECK(m.vertex_count == 6);
    CHECK(positions_of(m) == std::vector<float>({0, 0, 0, 1.5f, 0, 0, 1, 1, 0, -0.2f, 1, 0,
                                                 9, 9, 9, 5, 5, 5}));
    CHECK(indices_of(m) ==
          std::vector<uint32_t>({0, 1, 2, 0, 2, 3, 0, 2, 3, 1, 2, 4, 5, 0, 1}));
    mesh_io_free(&m);
    CHECK(is_zeroed(m));
    mesh_io_free(&m);      // again: zeroed mesh
    mesh_io_free(nullptr);
}

TEST_CASE("mesh_io: extension is case-insensitive")
{
    mesh_io_mesh m = read_ok(write_file("UPPER.OBJ", kCubeObj));
    CHECK(m.vertex_count == 4);
    CHECK(m.triangle_count == 2);
    mesh_io_free(&m);
}

TEST_CASE("mesh_io: OFF variants")
{
    SUBCASE("plain OFF with comments, polygon and face colors")
    {
        mesh_io_mesh m = read_ok(write_file("plain.off",
                                            "OFF\n# comment\n5 3 0\n\n"
                                            "0 0 0\n1 0 0\n1 1 0 # c\n0 1 0\n0.5 0.5 1\n"
                                            "4 0 1 2 3 255 0 0\n"
                                            "3 0 1 4\n"
                                            "# between\n"
                                            "3 1 2 4 0.1 0.2 0.3 1.0\n"));
        CHECK(m.vertex_count == 5);
        CHECK(positions_of(m) ==
              std::vector<float>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5f, 0.5f, 1}));
        CHECK(indices_of(m) == std::vector<uint32_t>({0, 1, 2, 0, 2, 3, 0, 1, 4, 1, 2, 4}));
        mesh_io_free(&m);
    }
    SUBCASE("counts on the header line, CRLF")
    {
        mesh_io_mesh m = read_ok(write_file("sameline.off",
                                            "OFF 3 1 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 2 1 0\r\n"));
        CHECK(m.vertex_count == 3);
        CHECK(indices_of(m) == std::vector<uint32_t>({2, 1, 0}));
        mesh_io_free(&m);
    }
    SUBCASE("COFF with vertex colors, NOFF with normals, headerless")
    {
        mesh_io_mesh m = read_ok(write_file("color.off",
                                            "COFF\n3 1 3\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
                                            "0 1 0 0 0 255 255\n3 0 1 2\n"));
        CHECK(positions_of(m) == std::vector<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}));
        mesh_io_free(&m);
        m = read_ok(write_file("normal.off",
                               "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n"));
        CHECK(m.triangle_count == 1);
        mesh_io_free(&m);
        m = read_ok(write_file("noheader.off", "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
        CHECK(m.vertex_count == 3);
        mesh_io_free(&m);
    }
}

TEST_CASE("mesh_io: PLY ascii")
{
    std::string ply =
        "ply\r\n"
        "format ascii 1.0\r\n"
        "comment made by hand\r\n"
        "element vertex 4\r\n"
        "property float32 y\r\n"
        "property float x\r\n"
        "property uchar red\r\n"
        "property list uchar int junk\r\n"
        "property double z\r\n"
        "element material 1\r\n"
        "property list int float values\r\n"
        "element face 2\r\n"
        "property list uint8 uint vertex_index\r\n"
        "property float quality\r\n"
        "end_header\r\n"
        "0 1 255 2 7 8 -1\r\n"
        "2 3 0 0 -2.5\r\n"
        "4 5 10 1 9 1e2\r\n"
        "6 7 20 0 0\r\n"
        "3 0.5 0.25 0.125\r\n"
        "4 0 1 2 3 0.5\r\n"
        "3 3 2 1 1\r\n";
    mesh_io_mesh m = read_ok(write_file("hand.ply", ply));
    REQUIRE(m.vertex_count == 4);
    CHECK(positions_of(m) == std::vector<float>({1, 0, -1, 3, 2, -2.5f, 5, 4, 100, 7, 6, 0}));
    CHECK(indices_of(m) == std::vector<uint32_t>({0, 1, 2, 0, 2, 3, 3, 2, 1}));
    mesh_io_free(&m);
}

TEST_CASE("mesh_io: PLY binary little-endian with extra properties and elements")
{
    mesh_io_mesh m = read_ok(write_file("binary_le.ply", binary_ply(false)));
    check_binary_ply_mesh(m);
    mesh_io_free(&m);
}

TEST_CASE("mesh_io: PLY binary big-endian")
{
    mesh_io_mesh m = read_ok(write_file("binary_be.ply", binary_ply(true)));
    check_binary_ply_mesh(m);
    mesh_io_free(&m);
}

TEST_CASE("mesh_io: write_ply then read back is exact")
{
    const float positions[] = {0.1f, -0.2f, 0.3f, 1e-30f, 3.14159265f, -1e30f, -0.0f, 123456.789f,
                               7.0f, 1.0f / 3.0f, 2.0f / 3.0f, 16777217.0f};
    const unsigned char colors[] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30};
    const uint32_t indices[] = {0, 1, 2, 0, 2, 3, 3, 2, 1};
    const std::vector<float> pos(positions, positions + 12);
    const std::vector<uint32_t> idx(indices, indices + 9);
    for (int with_colors = 0; with_colors < 2; with_colors++) {
        std::string path = tmp_path(with_colors ? "written_rgb.ply" : "written.ply");
        char error[256] = "unset";
        int rc = mesh_io_write_ply(path.c_str(), positions, with_colors ? colors : nullptr, 4,
                                   indices, 3, error, sizeof error);
        INFO("error: " << error);
        REQUIRE(rc == 0);
        CHECK(error[0] == 0);
        mesh_io_mesh m = read_ok(path);
        CHECK(positions_of(m) == pos);
        CHECK(indices_of(m) == idx);
        for (int i = 0; i < 12; i++)  // bitwise, including the sign of -0
            CHECK(std::memcmp(&m.positions[i], &positions[i], sizeof(float)) == 0);
        mesh_io_free(&m);
    }
}

TEST_CASE("mesh_io: write_ply errors")
{
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint32_t bad[] = {0, 1, 3};
    char error[256];
    std::string path = tmp_path("bad_index.ply");
    CHECK(mesh_io_write_ply(path.c_str(), positions, nullptr, 3, bad, 1, error, sizeof error) != 0);
    CHECK(std::strstr(error, "bad_index.ply") != nullptr);
    CHECK(std::strstr(error, "out of range") != nullptr);
    path = tmp_path("no-such-dir/x.ply");
    CHECK(mesh_io_write_ply(path.c_str(), positions, nullptr, 3, bad, 0, error, sizeof error) != 0);
    CHECK(std::strstr(error, "x.ply") != nullptr);
    CHECK(mesh_io_write_ply(tmp_path("null.ply").c_str(), nullptr, nullptr, 3, nullptr, 0, error,
                            sizeof error) != 0);
    CHECK(std::strstr(error, "null.ply") != nullptr);
    CHECK(mesh_io_write_ply(nullptr, positions, nullptr, 3, nullptr, 0, nullptr, 0) != 0);
}

TEST_CASE("mesh_io: OBJ errors")
{
    read_fails("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n", "line 5: face index 4 out of range (3 vertices)");
    read_fails("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "out of range");
    read_fails("negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "out of range");
    read_fails("huge_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999999\n", "out of range");
    read_fails("forward.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n", "out of range");
    read_fails("word.obj", "v 0 x 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "line 1: expected vertex coordinate, got 'x'");
    read_fails("short_v.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "missing vertex coordinate");
    read_fails("two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "fewer than 3");
    read_fails("bad_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n", "bad face vertex '3x'");
    read_fails("bad_slash.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/a\n", "bad face vertex");
    read_fails("slashes.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/1/1/1\n", "bad face vertex");
    read_fails("empty_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 /1\n", "bad face vertex");
    read_fails("nan.obj", "v 0 nan 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "not finite");
    read_fails("big.obj", "v 0 1e300 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "out of float range");
    read_fails("nofaces.obj", "v 0 0 0\nv 1 0 0\n", "no faces");
    read_fails("empty.obj", "", "no vertices");
    read_fails("binary.obj", std::string("v 0 0 0\0\x01\x02\n", 11), "expected vertex coordinate");
}

TEST_CASE("mesh_io: OFF errors")
{
    const std::string tri = "0 0 0\n1 0 0\n0 1 0\n";
    read_fails("truncated.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "unexpected end of file");
    read_fails("truncated_face.off", "OFF\n3 1 0\n" + tri + "3 0 1", "unexpected end of file (expected face index)");
    read_fails("no_face_line.off", "OFF\n3 1 0\n" + tri, "unexpected end of file");
    read_fails("toolarge.off", "OFF\n16777217 1 0\n" + tri, "too large");
    read_fails("toomanyfaces.off", "OFF\n3 33554433 0\n" + tri, "too large");
    read_fails("overflow.off", "OFF\n99999999999999999999999999 1 0\n", "too large");
    read_fails("negative.off", "OFF\n-3 1 0\n", "negative count");
    read_fails("word.off", "OFF\nthree 1 0\n", "line 2: expected vertex count, got 'three'");
    read_fails("word2.off", "OFF\n3 one 0\n", "expected face count, got 'one'");
    read_fails("range.off", "OFF\n3 1 0\n" + tri + "3 0 1 3\n", "line 6: face index 3 out of range (3 vertices)");
    read_fails("negindex.off", "OFF\n3 1 0\n" + tri + "3 0 1 -1\n", "out of range");
    read_fails("two.off", "OFF\n3 1 0\n" + tri + "2 0 1\n", "fewer than 3");
    read_fails("coord.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "expected vertex coordinate");
    read_fails("shortvertex.off", "OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "missing vertex coordinate");
    read_fails("header.off", "HELLO\n3 1 0\n", "missing OFF header");
    read_fails("4off.off", "4OFF\n3 1 0\n", "unsupported OFF variant");
    read_fails("binary.off", "OFF BINARY\n3 1 0\n", "binary OFF");
    read_fails("novertices.off", "OFF\n0 0 0\n", "no vertices");
    read_fails("nofaces.off", "OFF\n3 0 0\n" + tri, "no faces");
    read_fails("empty.off", "", "empty file");
}

TEST_CASE("mesh_io: PLY errors")
{
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                             "property float y\nproperty float z\n";
    const std::string face = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const std::string verts = "0 0 0\n1 0 0\n0 1 0\n";
    read_fails("magic.ply", "plx\nformat ascii 1.0\n", "missing 'ply' magic");
    read_fails("noend.ply", head + "element face 1\n", "no end_header");
    read_fails("format.ply", "ply\nformat binary_middle_endian 1.0\n", "unknown PLY format");
    read_fails("version.ply", "ply\nformat ascii 2.0\n", "version");
    read_fails("noformat.ply", "ply\nelement vertex 0\nend_header\n", "missing format");
    read_fails("novertex.ply", "ply\nformat ascii 1.0\n" + face, "no vertex element");
    read_fails("noz.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                          "property float y\n" + face, "lacks an x, y or z");
    read_fails("noface.ply", head + "end_header\n" + verts, "no face element");
    read_fails("nolist.ply", head + "element face 1\nproperty int foo\nend_header\n" + verts,
               "no vertex_indices");
    read_fails("scalarlist.ply", head + "element face 1\nproperty int vertex_indices\nend_header\n",
               "must be a list of integers");
    read_fails("floatlist.ply", head + "element face 1\nproperty list uchar float vertex_indices\n",
               "must be a list of integers");
    read_fails("floatcount.ply", head + "element face 1\nproperty list float int vertex_indices\n",
               "count type must be an integer");
    read_fails("xlist.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty list uchar float x\n",
               "must not be a list");
    read_fails("dupx.ply", head + "property double x\n", "duplicate property 'x'");
    read_fails("type.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty flot x\n",
               "unknown property type 'flot'");
    read_fails("orphan.ply", "ply\nformat ascii 1.0\nproperty float x\n", "property before any element");
    read_fails("header.ply", head + "elephant 3\n", "unknown header line 'elephant'");
    read_fails("count.ply", "ply\nformat ascii 1.0\nelement vertex lots\n", "expected element count");
    read_fails("toolarge.ply", "ply\nformat ascii 1.0\nelement vertex 16777217\n", "too large");
    read_fails("toomanyfaces.ply", head + "element face 33554433\n", "too large");
    read_fails("hugeother.ply", head + "element junk 99999999999999999999\n", "too large");
    read_fails("truncated.ply", head + face + "0 0 0\n1 0 0\n", "unexpected end of file");
    read_fails("word.ply", head + face + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n",
               "line 11: expected property value, got 'zero'");
    read_fails("range.ply", head + face + verts + "3 0 1 3\n", "face index 3 out of range (3 vertices)");
    read_fails("two.ply", head + face + verts + "2 0 1\n", "fewer than 3");
    read_fails("nofaces.ply", head + "element face 0\nproperty list uchar int vertex_indices\n"
                              "end_header\n" + verts, "no faces");
    read_fails("novertices.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
               "property float y\nproperty float z\n" + face + "3 0 1 2\n", "out of range");

    // binary: truncations at every length, a hostile list count, an out-of-range index
    const std::string good = binary_ply(false);
    const size_t data_start = good.find("end_header\n") + 11;
    for (size_t len = data_start; len < good.size(); len += 7)
        read_fails("cut.ply", good.substr(0, len), "unexpected end of file");
    std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 1\n"
                      "property list uint int vertex_indices\nend_header\n";
    Bytes b;
    for (int i = 0; i < 9; i++) b.f32(static_cast<float>(i));
    std::string hostile = bin + b.s + std::string("\xff\xff\xff\xff", 4) + std::string(12, '\0');
    read_fails("hostile_list.ply", hostile, "unexpected end of file");
    Bytes f;
    f.u32(3);
    f.i32(0);
    f.i32(1);
    f.i32(-5);
    read_fails("binrange.ply", bin + b.s + f.s, "face index -5 out of range (3 vertices)");
    Bytes nan;
    nan.f32(0.0f);
    nan.u32(0x7fc00000u);  // NaN
    read_fails("binnan.ply", bin + nan.s + b.s.substr(8) + f.s, "not finite");
}

TEST_CASE("mesh_io: other failures")
{
    read_fails("mesh.stl", "solid\n", "unknown file extension");
    read_fails("noext", "v 0 0 0\n", "unknown file extension");

    mesh_io_mesh m;
    char error[256];
    std::string missing = tmp_path("does-not-exist.obj");
    CHECK(mesh_io_read(missing.c_str(), &m, error, sizeof error) != 0);
    CHECK(is_zeroed(m));
    CHECK(std::strstr(error, "does-not-exist.obj") != nullptr);
    CHECK(std::strstr(error, "cannot open") != nullptr);

    CHECK(mesh_io_read(tmp_path("").c_str(), &m, error, sizeof error) != 0);  // the directory

    std::string dir = tmp_path("dir.obj");
    mkdir(dir.c_str(), 0755);
    CHECK(mesh_io_read(dir.c_str(), &m, error, sizeof error) != 0);
    CHECK(is_zeroed(m));
    CHECK(std::strstr(error, "dir.obj") != nullptr);

    // no error buffer, tiny error buffer, NULL arguments
    std::string bad = write_file("tiny.obj", "v 0 0 0\nf 1 2 3\n");
    CHECK(mesh_io_read(bad.c_str(), &m, nullptr, 0) != 0);
    char small[8];
    CHECK(mesh_io_read(bad.c_str(), &m, small, sizeof small) != 0);
    CHECK(std::strlen(small) == 7);
    CHECK(mesh_io_read(bad.c_str(), nullptr, error, sizeof error) != 0);
    CHECK(mesh_io_read(nullptr, &m, error, sizeof error) != 0);
    CHECK(is_zeroed(m));
}

TEST_CASE("mesh_io: corrupted files never crash")
{
    // Every prefix and many single-byte corruptions of valid files of each format: each read
    // either succeeds with valid indices or fails with a message naming the file.
    std::vector<std::pair<std::string, std::string>> files;
    files.emplace_back("fuzz.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1 2/2 3/3 -1\nf 1 2 3\n");
    files.emplace_back("fuzz.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 1 2\n");
    files.emplace_back("fuzz.ply", binary_ply(false));
    files.emplace_back("fuzzbe.ply", binary_ply(true));
    files.emplace_back("fuzza.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                    "property float y\nproperty float z\nelement face 1\n"
                                    "property list uchar int vertex_indices\nend_header\n"
                                    "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    const char replacements[] = {'\0', '\n', ' ', '-', '9', 'x', '/', '#', '\xff', '\x80'};
    int failures = 0, successes = 0;
    for (const auto &file : files) {
        std::vector<std::string> variants;
        for (size_t len = 0; len < file.second.size(); len++)
            variants.push_back(file.second.substr(0, len));
        for (size_t i = 0; i < file.second.size(); i++)
            for (char r : replacements) {
                std::string v = file.second;
                v[i] = r;
                variants.push_back(v);
            }
        for (const std::string &v : variants) {
            std::string path = write_file(file.first, v);
            mesh_io_mesh m;
            char error[256] = "";
            if (mesh_io_read(path.c_str(), &m, error, sizeof error) == 0) {
                successes++;
                bool ok = m.vertex_count > 0 && m.triangle_count > 0;
                for (size_t k = 0; k < 3 * m.triangle_count; k++) ok = ok && m.indices[k] < m.vertex_count;
                CHECK(ok);
                mesh_io_free(&m);
            } else {
                failures++;
                if (!is_zeroed(m) || !std::strstr(error, file.first.c_str()) || std::strchr(error, '\n'))
                    CHECK_MESSAGE(false, "bad failure report: " << error);
            }
        }
    }
    CHECK(failures > 0);
    CHECK(successes > 0);
}

TEST_CASE("mesh_io: real file horse0.obj")
{
    const char *path = "../shared/data/meshes/tosca-lowres/horse0.obj";
    FILE *f = std::fopen(path, "rb");
    if (!f) {
        std::printf("SKIPPED mesh_io real-file test: %s not found\n", path);
        return;
    }
    std::fclose(f);
    mesh_io_mesh m = read_ok(path);
    CHECK(m.vertex_count == 3400);
    CHECK(m.triangle_count > 0);
    bool ok = true;
    for (size_t k = 0; k < 3 * m.triangle_count; k++) ok = ok && m.indices[k] < m.vertex_count;
    CHECK(ok);
    CHECK(m.positions[0] == doctest::Approx(-34.17909241));
    CHECK(m.positions[1] == doctest::Approx(86.84976959));
    CHECK(m.positions[2] == doctest::Approx(136.50007629));

    // and through the writer and back, bit-exact
    std::string out = tmp_path("horse0.ply");
    char error[256];
    REQUIRE(mesh_io_write_ply(out.c_str(), m.positions, nullptr, m.vertex_count, m.indices,
                              m.triangle_count, error, sizeof error) == 0);
    mesh_io_mesh back = read_ok(out);
    CHECK(positions_of(back) == positions_of(m));
    CHECK(indices_of(back) == indices_of(m));
    mesh_io_free(&back);
    mesh_io_free(&m);
}
