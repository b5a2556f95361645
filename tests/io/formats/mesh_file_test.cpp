// read_mesh_file on hand-written OBJ and PLY files: every OBJ face form, negative
// indices, polygon fans and the de-duplication of (v, vt, vn) triples; the same mesh
// from PLY ascii, binary little and big endian; and each bad input throwing loom::Error
// that names file:line (text) or the file (binary).

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/io/formats/mesh_file.h>

#include "support/temp_dir.h"

namespace loom::io {
namespace {

using render::TriangleMesh;
using test::TempDir;
using Triangle = std::array<std::uint32_t, 3>;

/// The message of the Error that reading \p path throws, or "" when it reads.
std::string error_of(const std::filesystem::path& path) {
    try {
        read_mesh_file(path);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

// ---------------------------------------------------------------------------------------
// OBJ

TEST(ObjFile, PositionsOnlyQuadFanAndNegativeIndices) {
    TempDir dir("mesh_obj_v");
    // A unit square as a quad, then the same second half again by negative indices.
    const auto path = dir.write("square.obj",
                                "# a square\n"
                                "mtllib square.mtl\n"
                                "o square\n"
                                "g side\n"
                                "s off\n"
                                "usemtl cloth\n"
                                "v 0 0 0\n"
                                "v 1 0 0 1.0\n"
                                "v 1 1 0\r\n"
                                "v 0 1 0 0.5 0.5 0.5\n"
                                "f 1 2 3 4   # quad\n"
                                "f -4 -2 -1\n");
    const TriangleMesh mesh = read_mesh_file(path);
    ASSERT_EQ(mesh.positions.size(), 4u);
    EXPECT_EQ(mesh.positions[2], Point3<float>(1, 1, 0));
    EXPECT_EQ(mesh.positions[3], Point3<float>(0, 1, 0));
    EXPECT_TRUE(mesh.normals.empty());
    EXPECT_TRUE(mesh.uvs.empty());
    const std::vector<Triangle> expected = {{0, 1, 2}, {0, 2, 3}, {0, 2, 3}};
    EXPECT_EQ(mesh.triangles, expected);
}

TEST(ObjFile, FullCornersAreDeduplicatedPerTriple) {
    TempDir dir("mesh_obj_full");
    const auto path = dir.write("full.obj",
                                "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1 0\n"
                                "vn 0 0 1\nvn 0 0 -1\n"
                                "f 1/1/1 2/2/1 3/3/1\n"
                                "f 1/1/1 3/3/1 4/4/1\n"       // shares two corners
                                "f -4/-1/-1 1/1/1 2/2/1\n");  // same v 1, new vt and vn
    const TriangleMesh mesh = read_mesh_file(path);
    // 4 distinct triples from the first two faces, one more from the third.
    ASSERT_EQ(mesh.positions.size(), 5u);
    ASSERT_EQ(mesh.uvs.size(), 5u);
    ASSERT_EQ(mesh.normals.size(), 5u);
    const std::vector<Triangle> expected = {{0, 1, 2}, {0, 2, 3}, {4, 0, 1}};
    EXPECT_EQ(mesh.triangles, expected);
    EXPECT_EQ(mesh.positions[4], Point3<float>(0, 0, 0));
    EXPECT_EQ(mesh.uvs[4], (Point2<float>{0, 1}));
    EXPECT_EQ(mesh.normals[4], Normal3<float>(0, 0, -1));
    EXPECT_EQ(mesh.uvs[2], (Point2<float>{1, 1}));
    EXPECT_EQ(mesh.normals[0], Normal3<float>(0, 0, 1));
}

TEST(ObjFile, UvOnlyAndNormalOnlyCorners) {
    TempDir dir("mesh_obj_forms");
    const auto uv = dir.write("uv.obj",
                              "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.25\nvt 0.5 1\n"
                              "f 1/1 2/2 3/2\n");
    const TriangleMesh a = read_mesh_file(uv);
    ASSERT_EQ(a.uvs.size(), 3u);
    EXPECT_TRUE(a.normals.empty());
    EXPECT_EQ(a.uvs[0], (Point2<float>{0.25f, 0}));  // v defaults to 0
    EXPECT_EQ(a.uvs[2], (Point2<float>{0.5f, 1}));

    const auto vn = dir.write("vn.OBJ",
                              "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 1 0 0\n"
                              "f 1//1 2//1 3//-1\n");
    const TriangleMesh b = read_mesh_file(vn);
    ASSERT_EQ(b.normals.size(), 3u);
    EXPECT_TRUE(b.uvs.empty());
    EXPECT_EQ(b.normals[2], Normal3<float>(1, 0, 0));
}

TEST(ObjFile, BadInputNamesTheLine) {
    TempDir dir("mesh_obj_bad");
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    struct Case {
        std::string text, where, what;
    };
    const std::vector<Case> cases = {
        {"v 0 0 0\nv 1 x 0\n", ":2", "expected a number, found 'x'"},
        {"v 0 0 0\nv 1e99 0 0\n", ":2", "not a finite float"},
        {"v nan 0 0\n", ":1", "not a finite float"},
        {"v inf 0 0\n", ":1", "not a finite float"},
        {"v 0 0\n", ":1", "'v' takes"},
        {tri + "f 1 2 4\n", ":4", "position index 4 is out of range"},
        {tri + "f 1 2 -4\n", ":4", "position index -4 is out of range"},
        {tri + "f 0 1 2\n", ":4", "position index 0 is out of range"},
        {tri + "f 1 2\n", ":4", "at least 3 corners"},
        {tri + "f 1 2 3/1\n", ":4", "texture coordinate index 1 is out of range"},
        {tri + "vt 0 0\nf 1/1 2 3\n", ":5", "lacks a texture coordinate"},
        {tri + "vn 0 0 1\nf 1 2 3//1\n", ":5", "has a normal"},
        {tri + "f 1/ 2 3\n", ":4", "malformed corner '1/'"},
        {tri + "f 1/1/1/1 2 3\n", ":4", "malformed corner"},
        {tri + "f a 2 3\n", ":4", "expected a position index, found 'a'"},
        {tri + "curv 0 1 1 2\n", ":4", "unsupported OBJ statement 'curv'"},
        {"v 0 0 0\nv 0 2e15 0\n", ":2",
         "2e15 is out of range: expected a number in [-1e+15, 1e+15]"},
        {tri + "vn 0 -1e20 0\n", ":4", "-1e20 is out of range"},
    };
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const auto path = dir.write("bad" + std::to_string(k) + ".obj", cases[k].text);
        const std::string e = error_of(path);
        EXPECT_NE(e.find(cases[k].what), std::string::npos) << k << ": " << e;
        EXPECT_NE(e.find(path.string() + cases[k].where), std::string::npos)
            << k << ": " << e;
    }
    // Whole-file errors name the file.
    const auto no_faces = dir.write("empty.obj", tri);
    EXPECT_NE(error_of(no_faces).find("no faces"), std::string::npos);
    const auto stl = dir.write("mesh.stl", tri + "f 1 2 3\n");
    EXPECT_NE(error_of(stl).find("unknown mesh extension '.stl'"), std::string::npos);
    EXPECT_NE(error_of(dir.path() / "missing.obj").find("cannot open"),
              std::string::npos);
}

// ---------------------------------------------------------------------------------------
// PLY

/// A PLY test mesh: a quad and a triangle over 5 vertices with normals and uvs, written
/// with an extra vertex property (uchar red), an extra face property (int flags) and an
/// extra element (edge) that the reader has to skip.
struct PlyMesh {
    std::vector<std::array<float, 8>> vertices = {
        {0, 0, 0, 0, 0, 1, 0, 0},
        {1, 0, 0, 0, 0, 1, 1, 0},
        {1, 1, 0, 0, 0, 1, 1, 1},
        {0, 1, 0, 0, 0, 1, 0, 1},
        {0.5f, 2, -0.25f, 0, 1, 0, 0.5f, 0.125f},
    };
    std::vector<std::vector<std::int32_t>> faces = {{0, 1, 2, 3}, {3, 2, 4}};
};

std::string ply_header(const std::string& format, const PlyMesh& m) {
    return "ply\nformat " + format + " 1.0\ncomment made by loom tests\n"
           + "element vertex " + std::to_string(m.vertices.size())
           + "\nproperty float x\nproperty float y\nproperty float z\n"
             "property float nx\nproperty float ny\nproperty float nz\n"
             "property float s\nproperty float t\nproperty uchar red\n"
             "element face "
           + std::to_string(m.faces.size())
           + "\nproperty list uchar int vertex_indices\nproperty int flags\n"
             "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
             "end_header\n";
}

std::string ascii_ply(const PlyMesh& m) {
    std::string s = ply_header("ascii", m);
    for (const auto& v : m.vertices) {
        for (float x : v) s += fmt::format("{} ", x);
        s += "255\n";
    }
    for (const auto& f : m.faces) {
        s += std::to_string(f.size());
        for (std::int32_t i : f) s += fmt::format(" {}", i);
        s += " 7\n";
    }
    return s + "0 1\n";
}

/// Appends the bytes of \p value in the given byte order.
template <typename T>
void put(std::string& s, T value, bool big_endian) {
    auto bytes = std::bit_cast<std::array<char, sizeof(T)>>(value);
    if (big_endian != (std::endian::native == std::endian::big))
        std::reverse(bytes.begin(), bytes.end());
    s.append(bytes.data(), bytes.size());
}

std::string binary_ply(const PlyMesh& m, bool big_endian) {
    std::string s =
        ply_header(big_endian ? "binary_big_endian" : "binary_little_endian", m);
    for (const auto& v : m.vertices) {
        for (float x : v) put(s, x, big_endian);
        put(s, std::uint8_t(255), big_endian);
    }
    for (const auto& f : m.faces) {
        put(s, std::uint8_t(f.size()), big_endian);
        for (std::int32_t i : f) put(s, i, big_endian);
        put(s, std::int32_t(7), big_endian);
    }
    put(s, std::int32_t(0), big_endian);
    put(s, std::int32_t(1), big_endian);
    return s;
}

TEST(PlyFile, AsciiAndBinaryGiveTheSameMesh) {
    TempDir dir("mesh_ply_same");
    const PlyMesh m;
    const TriangleMesh ascii = read_mesh_file(dir.write("a.ply", ascii_ply(m)));
    const TriangleMesh le = read_mesh_file(dir.write("le.ply", binary_ply(m, false)));
    const TriangleMesh be = read_mesh_file(dir.write("be.PLY", binary_ply(m, true)));

    const std::vector<Triangle> expected = {{0, 1, 2}, {0, 2, 3}, {3, 2, 4}};
    EXPECT_EQ(ascii.triangles, expected);
    ASSERT_EQ(ascii.positions.size(), 5u);
    ASSERT_EQ(ascii.normals.size(), 5u);
    ASSERT_EQ(ascii.uvs.size(), 5u);
    EXPECT_EQ(ascii.positions[4], Point3<float>(0.5f, 2, -0.25f));
    EXPECT_EQ(ascii.normals[4], Normal3<float>(0, 1, 0));
    EXPECT_EQ(ascii.uvs[4], (Point2<float>{0.5f, 0.125f}));
    for (const TriangleMesh* b : {&le, &be}) {
        EXPECT_EQ(b->positions, ascii.positions);
        EXPECT_EQ(b->normals, ascii.normals);
        EXPECT_EQ(b->uvs, ascii.uvs);
        EXPECT_EQ(b->triangles, ascii.triangles);
    }
}

TEST(PlyFile, AlternativeNamesAndNoAttributes) {
    TempDir dir("mesh_ply_names");
    const auto path = dir.write("names.ply",
                                "ply\r\nformat ascii 1.0\r\nobj_info x\r\n"
                                "element vertex 3\r\nproperty double x\r\n"
                                "property double y\r\nproperty double z\r\n"
                                "property float texture_u\r\nproperty float texture_v\r\n"
                                "element face 1\r\n"
                                "property list int uint vertex_index\r\nend_header\r\n"
                                "0 0 0 0 0\r\n1 0 0 1 0\r\n0 1 0 0 1\r\n3 2 1 0\r\n");
    const TriangleMesh mesh = read_mesh_file(path);
    EXPECT_EQ(mesh.triangles, (std::vector<Triangle>{{2, 1, 0}}));
    EXPECT_TRUE(mesh.normals.empty());
    ASSERT_EQ(mesh.uvs.size(), 3u);
    EXPECT_EQ(mesh.uvs[2], (Point2<float>{0, 1}));

    const auto plain =
        dir.write("plain.ply",
                  "ply\nformat ascii 1.0\nelement vertex 3\n"
                  "property float x\nproperty float y\nproperty float z\n"
                  "element face 1\nproperty list uchar int vertex_indices\n"
                  "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    const TriangleMesh p = read_mesh_file(plain);
    EXPECT_TRUE(p.uvs.empty());
    EXPECT_TRUE(p.normals.empty());
    EXPECT_EQ(p.positions[1], Point3<float>(1, 0, 0));
}

TEST(PlyFile, BadAsciiNamesTheLine) {
    TempDir dir("mesh_ply_bad_ascii");
    const std::string head =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
        "end_header\n";  // the body starts at line 10
    const std::string verts = "0 0 0\n1 0 0\n0 1 0\n";
    struct Case {
        std::string text, where, what;
    };
    const std::vector<Case> cases = {
        {head + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", ":11", "found 'zero'"},
        {head + "0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n", ":12", "NaN or infinite y"},
        {head + "0 0 0\n1 0 0\n0 -3e30 0\n3 0 1 2\n", ":12",
         "vertex 2: y = -3e+30 is out of range: expected a number in [-1e+15, 1e+15]"},
        {head + verts + "3 0 1 3\n", ":13", "refers to vertex 3"},
        {head + verts + "3 0 1 -1\n", ":13", "refers to vertex -1"},
        {head + verts + "2 0 1\n", ":13", "has 2 corners"},
        {head + verts + "3 0 1 2 5\n", ":13", "more values"},
        {head + verts + "3 0 1\n", ":13", "fewer values"},
        {head + verts + "3 0 1 2\n9 9 9\n", ":14", "data after the last element"},
        {head + verts + "300 0 1 2\n", ":13", "expected a PLY integer"},
        {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float16 x\n", ":4",
         "unknown PLY property type 'float16'"},
        {"ply\nformat ascii 2.0\n", ":2", "expected 'format"},
        {"ply\nformat ascii 1.0\nproperty float x\n", ":3", "before the first element"},
        {"ply\nformat ascii 1.0\nelement vertex many\n", ":3", "expected 'element"},
        {"ply\nformat ascii 1.0\nvertices 3\n", ":3", "unknown PLY header line"},
        {"ply\nformat ascii 1.0\nelement vertex 0\n", ":3", "no 'end_header'"},
        {"PLY\n", ":1", "not a PLY file"},
    };
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const auto path = dir.write("bad" + std::to_string(k) + ".ply", cases[k].text);
        const std::string e = error_of(path);
        EXPECT_NE(e.find(cases[k].what), std::string::npos) << k << ": " << e;
        EXPECT_NE(e.find(path.string() + cases[k].where), std::string::npos)
            << k << ": " << e;
    }
    const auto truncated = dir.write("short.ply", head + "0 0 0\n");
    EXPECT_NE(error_of(truncated).find("promises 3 'vertex' elements"), std::string::npos)
        << error_of(truncated);
}

TEST(PlyFile, BadBinaryNamesTheFile) {
    TempDir dir("mesh_ply_bad_binary");
    const PlyMesh m;
    const std::string good = binary_ply(m, false);

    // Cut inside the last face (the edge element's 8 bytes and 3 of the face's).
    const auto cut = dir.write("cut.ply", good.substr(0, good.size() - 11));
    const std::string e = error_of(cut);
    EXPECT_NE(e.find("ends early"), std::string::npos) << e;
    EXPECT_NE(e.find("face 1 of 2"), std::string::npos) << e;
    EXPECT_NE(e.find(cut.string() + ")"), std::string::npos) << e;

    const auto extra = dir.write("extra.ply", good + "xyz");
    EXPECT_NE(error_of(extra).find("3 bytes after the last element"), std::string::npos);

    // A header promising a billion vertices fails before anything is allocated.
    std::string huge = good;
    huge.replace(huge.find("element vertex 5"), 16, "element vertex 1000000000");
    const auto absurd = dir.write("absurd.ply", huge);
    EXPECT_NE(error_of(absurd).find("promises 1000000000 'vertex' elements"),
              std::string::npos)
        << error_of(absurd);

    PlyMesh bad_index;
    bad_index.faces[1][2] = 5;
    const auto index = dir.write("index.ply", binary_ply(bad_index, true));
    EXPECT_NE(error_of(index).find("face 1 refers to vertex 5; there are 5"),
              std::string::npos)
        << error_of(index);

    PlyMesh inf;
    inf.vertices[2][1] = std::numeric_limits<float>::infinity();
    const auto not_finite = dir.write("inf.ply", binary_ply(inf, false));
    EXPECT_NE(error_of(not_finite).find("vertex 2 has a NaN or infinite y"),
              std::string::npos)
        << error_of(not_finite);
}

}  // namespace
}  // namespace loom::io
