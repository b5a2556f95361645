#!/usr/bin/env python3
"""Writes the hand-made seeds of fuzz/corpus/ and the assets of fuzz/assets/.

Run from the repository root (python3 fuzz/make_seeds.py); it overwrites only the files it
names. The seeds are small valid files of each format, plus copies of the scenes/ files
that fit (relative paths made local to the fuzz scratch directory). JPEG seeds are not
made here: fuzz/corpus/png_jpeg/*.jpg were written once, with stb_image_write (baseline)
and Pillow (progressive).
"""

import json
import os
import re
import struct
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")
ASSETS = os.path.join(ROOT, "fuzz", "assets")


def put(folder, name, data):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


def seed(target, name, data):
    put(os.path.join(CORPUS, target), name, data)


def scene_file(name):
    with open(os.path.join(ROOT, "scenes", name)) as f:
        return f.read()


def localised(xml):
    """A scenes/ file with its file references pointing into the fuzz scratch directory
    (where fuzz/assets/ is copied) and its header comment dropped."""
    xml = re.sub(r"<!--.*?-->\s*", "", xml, flags=re.S)
    xml = xml.replace("../", "").replace("twill_patch.json", "plain_patch.json")
    return xml


# --- WIF -------------------------------------------------------------------------------

WIF_HEAD = """[WIF]
Version=1.1
Date=December 17, 2026
Developers=loom fuzz seeds
Source Program=make_seeds.py
[CONTENTS]
COLOR PALETTE=true
COLOR TABLE=true
WEAVING=true
WARP=true
WEFT=true
THREADING=true
"""


def numbered(section, values, first=1):
    return "[%s]\n" % section + "".join(
        "%d=%s\n" % (i + first, v) for i, v in enumerate(values))


def wif_seeds():
    common = ("[COLOR PALETTE]\nEntries=2\nRange=0,255\n"
              + numbered("COLOR TABLE", ["255,255,255", "200,30,30"])
              + "[WARP]\nThreads=4\nUnits=Centimeters\nSpacing=0.1\nThickness=0.08\n"
              "Color=1\n"
              + "[WEFT]\nThreads=4\nUnits=Inches\nSpacing=0.04\nThickness=0.03\nColor=2\n"
              + numbered("THREADING", ["1", "2", "3", "4"]))
    seed("wif", "twill_treadling.wif", WIF_HEAD + "TIEUP=true\nTREADLING=true\n"
         + "[WEAVING]\nShafts=4\nTreadles=4\nRising Shed=true\n" + common
         + numbered("TIEUP", ["1,2", "2,3", "3,4", "4,1"])
         + numbered("TREADLING", ["1", "2", "3", "4"]))
    seed("wif", "twill_liftplan.wif", WIF_HEAD.replace("\n", "\r\n") + "LIFTPLAN=true\r\n"
         + ("[WEAVING]\nShafts=4\nTreadles=0\nRising Shed=false\n" + common
            + numbered("LIFTPLAN", ["1,2", "2,3", "3,4", "4,1"])
            + "; a comment\n[PRIVATE LOOM]\nAnything=goes\n"
            + numbered("WARP COLORS", ["2", "1"])).replace("\n", "\r\n"))
    seed("wif", "plain_zero_based.wif", WIF_HEAD + "TIEUP=true\nTREADLING=true\n"
         + "[WEAVING]\nShafts=2\nTreadles=2\n"
         + "[WARP]\nThreads=2\nUnits=Decipoints\nSpacing=10\n"
         + "[WEFT]\nThreads=3\n"
         + numbered("THREADING", ["0", "1"], first=0)
         + numbered("TIEUP", ["0", "1"], first=0)
         + numbered("TREADLING", ["0", "1"], first=0) + "[TEXT]\nTitle=plain\n")


# --- Scenes ----------------------------------------------------------------------------

SENSOR = """    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, -5, 2" target="0, 0, 0" up="0, 0, 1"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="16"/><integer name="height" value="12"/>
            <rfilter type="gaussian"/>
        </film>
    </sensor>
"""


def scene(body, head=""):
    return ('<scene version="3.0.0">\n' + head + '    <integrator type="path">'
            '<integer name="max_depth" value="8"/></integrator>\n' + SENSOR + body
            + "</scene>\n")


YARN_DEFAULTS = ('    <default name="thread" value="thread_sim3d.json"/>\n'
                 '    <default name="warp_sigma" value="0.2"/>\n'
                 '    <default name="weft_sigma" value="0.3"/>\n'
                 '    <default name="alpha_scale" value="1"/>\n')


def scene_seeds():
    for name in ["fabric_cylinder.xml", "fabric_yarns.xml", "hairball.xml",
                 "yarn_patch.xml", "yarn_plane/brute_force.xml",
                 "yarn_plane/common.xml", "yarn_plane/two_scale.xml",
                 "capture/truth_yarns.xml"]:
        xml = localised(scene_file(name))
        if name == "fabric_yarns.xml":  # what its includer defines
            xml = xml.replace('<scene version="3.0.0">\n', '<scene version="3.0.0">\n'
                              + YARN_DEFAULTS)
        flat = name.replace("/", "_")
        seed("scene_xml", flat, xml)
        if "yarns" not in name:  # bsdfs without a sensor
            seed("scene_build", flat, xml)
    made = {
        "meshes.xml": scene("""    <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.5"/></bsdf>
    <shape type="obj">
        <string name="filename" value="mesh.obj"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world"><scale value="2"/><rotate z="1" angle="30"/></transform>
        <ref id="grey"/>
    </shape>
    <shape type="ply">
        <string name="filename" value="mesh.ply"/>
        <boolean name="flip_normals" value="true"/>
        <bsdf type="twosided"><bsdf type="roughconductor">
            <float name="alpha" value="0.2"/><string name="distribution" value="ggx"/>
            <rgb name="eta" value="0.2, 0.9, 1.1"/><rgb name="k" value="3.9, 2.4, 2.2"/>
        </bsdf></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><matrix value="1 0 0 0  0 1 0 0  0 0 1 3  0 0 0 1"/>
        </transform>
        <emitter type="area"><rgb name="radiance" value="5, 4, 3"/></emitter>
    </shape>
"""),
        "primitives.xml": scene("""    <default name="r" value="0.5"/>
    <shape type="sphere">
        <point name="center" x="1" y="0" z="0"/><float name="radius" value="$r"/>
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/></bsdf>
    </shape>
    <shape type="cylinder">
        <point name="p0" value="0"/><point name="p1" value="0, 0, 1"/>
        <float name="radius" value="0.25"/>
        <bsdf type="conductor"/>
    </shape>
    <emitter type="point"><point name="position" value="0, 0, 4"/>
        <rgb name="intensity" value="10"/></emitter>
    <emitter type="directional"><vector name="direction" value="0, 0, -1"/>
        <spectrum name="irradiance" value="2"/></emitter>
    <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
"""),
        "curves.xml": scene("""    <bsdf type="hair" id="fiber">
        <float name="eumelanin" value="1.3"/><float name="pheomelanin" value="0.2"/>
        <float name="longitudinal_roughness" value="0.3"/>
        <float name="azimuthal_roughness" value="0.3"/>
        <float name="scale_tilt" value="2"/>
    </bsdf>
    <shape type="bsplinecurve"><string name="filename" value="curves.txt"/>
        <ref id="fiber"/></shape>
    <shape type="linearcurve"><string name="filename" value="curves.txt"/>
        <transform name="to_world"><translate x="1"/></transform>
        <bsdf type="thread"><string name="filename" value="thread_sim3d.json"/></bsdf>
    </shape>
    <shape type="hair"><string name="filename" value="strands.hair"/>
        <ref id="fiber"/></shape>
    <shape type="patch"><string name="filename" value="plain_patch.json"/>
        <integer name="tiles_x" value="2"/><integer name="tiles_y" value="1"/>
        <bsdf type="hair"><rgb name="sigma_a" value="0.2, 0.5, 1"/></bsdf>
    </shape>
    <emitter type="envmap"><string name="filename" value="sky.exr"/></emitter>
"""),
        "include.xml": scene("""    <include filename="fabric_yarns.xml"/>
    <shape type="rectangle">
        <bsdf type="fabric">
            <string name="filename" value="plain_patch.json"/>
            <float name="patch_u" value="0.5"/><float name="patch_v" value="0.25"/>
            <ref name="warp" id="warp"/><ref name="weft" id="weft"/>
        </bsdf>
    </shape>
""", head=YARN_DEFAULTS),
    }
    for name, xml in made.items():
        seed("scene_xml", name, xml)
        seed("scene_build", name, xml)


# --- JSON documents --------------------------------------------------------------------


def compact(obj):
    return json.dumps(obj, separators=(",", ":")) + "\n"


def json_seeds():
    with open(os.path.join(ROOT, "scenes", "plain_patch.json")) as f:
        patch = json.load(f)
    seed("patch", "plain_patch.json", compact(patch))
    small = dict(patch)
    small["yarns"] = patch["yarns"][:2]
    for yarn in small["yarns"]:
        yarn["centerline"] = yarn["centerline"][:6]
        yarn["plies"] = yarn["plies"][:1]
        for ply in yarn["plies"]:
            ply["control_points"] = ply["control_points"][:6]
    seed("patch", "two_yarns.json", compact(small))

    for name in ["thread_sim3d.json", "capture/truth.json"]:
        with open(os.path.join(ROOT, "scenes", name)) as f:
            seed("thread", name.replace("/", "_"), compact(json.load(f)))
    seed("thread", "eq5.json", compact({
        "schema": "loom.thread/1", "model": "thread", "eta": 1.55,
        "sigma_a": [0.1, 0.2, 0.3], "alpha": [0.3, 0.15, 0.6],
        "beta": [0.9, 0.8, 0.3],
        "scale": {"form": "eq5", "r0a": 0.5, "r0b": 1.0, "r0c": 0.2, "r1a": 0.3,
                  "r2a": 0.1, "r2b": 1.0, "r2c": 0.2}}))
    seed("thread", "chiang.json", compact({
        "schema": "loom.thread/1", "model": "chiang", "eta": 1.55,
        "sigma_a": [0.3, 0.7, 1.4], "beta_m": 0.25, "beta_n": 0.4, "tilt_deg": 3.0}))

    params = {"thread_radius": 1.0, "eta": 1.55, "fiber_radius": 0.05}
    seed("sim2d", "two_angles.json", compact({
        "schema": "loom.sim2d/1", "params": params, "bins": 8, "complete": True,
        "results": [
            {"fiber_radius": 0.05, "theta_i_deg": t, "sigma_a": 0.1,
             "intensity": [0.3, 0.2, 0.1, 0.05, 0.05, 0.1, 0.2, 0.3],
             "unscattered": 0.1, "absorbed": 0.2, "lost": 0.0, "mean_fibers": 40.0,
             "packing_fraction": 0.6, "rays": 1000} for t in (0, 30)]}))
    seed("sim2d", "no_radius.json", compact({
        "schema": "loom.sim2d/1", "params": params, "bins": 4, "complete": False,
        "results": [{"fiber_radius": None, "theta_i_deg": -10, "sigma_a": 0,
                     "intensity": [1, 0, 0.5, 0.25]}]}))
    seed("sim3d", "three_rows.json", compact({
        "schema": "loom.sim3d/1", "params": params, "bins": 4, "theta_bins": 3,
        "complete": True,
        "results": [{"fiber_radius": 0.05, "theta_i_deg": t, "sigma_a": 0.05,
                     "intensity": [[0.1, 0.2, 0.2, 0.1], [0.4, 0.3, 0.3, 0.4],
                                   [0.1, 0.0, 0.0, 0.1]]} for t in (0, 45)]}))

    # Parts of sharded runs (loom.sim2d-part/1): a whole single-circle run in one part
    # (two rays, four bins: its lobes add up to its histogram), a shard of a random run
    # that built one of its two packings, and a rough (sim3d) part.
    unit = 2 ** 28
    run = {"fibers": "single", "thread_radius": 10.0, "fiber_radii": [], "gap": 0.05,
           "attempts": 20000, "configs": 1, "rays": 2, "eta": 1.55, "sigma_a": [0.0],
           "theta_i_deg": [0.0], "bins": 4, "seed": 0, "include_unscattered": False,
           "max_interactions": 1000}
    seed("sim2d_part", "single.json", compact({
        "schema": "loom.sim2d-part/1", "params": run, "shard": "1/1", "complete": True,
        "settings": [{"rays": 2, "unscattered": 0, "lost": [0],
                      "hist": [0, unit, 0, unit],
                      "lobe_hist": [0, 0, 0, 0, 0, unit, 0, 0, 0, 0, 0, unit,
                                    0, 0, 0, 0]}],
        "sections": [[[1, 1.0]]]}))
    random_run = dict(run, fibers="random", fiber_radii=[2.0], configs=2, rays=3,
                      sigma_a=[0.0, 0.1])
    seed("sim2d_part", "random_shard.json", compact({
        "schema": "loom.sim2d-part/1", "params": random_run, "shard": "2/2",
        "complete": True,
        "settings": [{"rays": 3, "unscattered": 1, "lost": [0, 0],
                      "hist": [unit, 0, unit, 0, unit // 2, 0, unit // 3, 0],
                      "lobe_hist": []}],
        "sections": [[None, [11, 0.42]]]}))
    rough_run = dict(random_run, configs=1, sigma_a=[0.0], theta_bins=2, roughness=0.1)
    seed("sim2d_part", "rough.json", compact({
        "schema": "loom.sim3d-part/1", "params": rough_run, "shard": "1/1",
        "complete": True,
        "settings": [{"rays": 3, "unscattered": 0, "lost": [unit],
                      "hist": [0, unit, 0, 0, 0, 0, unit, 0], "lobe_hist": []}],
        "sections": [[[12, 0.45]]]}))

    with open(os.path.join(ROOT, "scenes", "capture", "capture.json")) as f:
        capture = json.load(f)
    seed("capture", "capture.json", compact(capture))
    camera = {"fov": 20, "origin": [0, -3, 1], "target": [0, 0, 0], "up": [0, 0, 1]}
    seed("capture", "lights_mask_curves.json", compact({
        "schema": "loom.capture/1", "units": "mm",
        "thread": {"type": "curves", "filename": "curves.txt", "basis": "bspline",
                   "radius": 0.1},
        "photos": [
            {"name": "photo", "image": "photo.pfm", "exposure": 1, "mask": "mask.png",
             "camera": camera,
             "lights": [{"type": "area", "center": [0, 0, 2], "normal": [0, 0, -1],
                         "size": [1, 0.5], "up": [0, 1, 0], "radiance": [3, 3, 3]},
                        {"type": "directional", "direction": [0, 1, -1],
                         "irradiance": [1, 1, 1]}]},
            {"name": "second", "image": "photo.png", "camera": dict(camera, fov=30),
             "lights": [{"type": "point", "position": [1, 1, 1],
                         "intensity": [2, 2, 2]}]}]}))


# --- Text geometry ---------------------------------------------------------------------

OBJ = """# a quad and a triangle with uvs and normals
o square
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
f 1/1/1 2/2/1 3/3/1 4/4/1
f -4/-4/-1 -2/-2/-1 -1/-1/-1
"""

CURVES = "0 0 0 0.1\n0 0 1 0.1\n0 0.5 2 0.1\n0 1 3 0.05\n\n1 0 0 0.1\n1 0 1 0.1\n" \
         "1 0.5 2 0.2\n1 1 3 0.1\n1 1.5 4 0.1\n"


def text_seeds():
    seed("obj", "quad_uv_normals.obj", OBJ)
    seed("obj", "positions_only.obj",
         "v 0 0 0\nv 1 0 0 1\nv 1 1 0\r\nv 0 1 0 0.5 0.5 0.5\ng g\ns off\nusemtl m\n"
         "f 1 2 3 4\nl 1 2\np 1\nmg 1\nf -4 -3 -2\n")
    seed("obj", "normals_only.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0.6 0.8\n"
         "f 1//1 2//1 3//2\n")
    seed("obj", "uv_only.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0\nvt 1 0 0\nvt 0 1\n"
         "f 1/1 2/2 3/3\n")
    seed("curve", "two_strands.txt", CURVES)
    seed("curve", "crlf_blank_lines.txt",
         "\n-1 0 -1 0.1\r\n1\t0  1 +0.2\r\n\n\n0 1 0 0.3\n0 1.5 0 0.25\n  \t \n"
         "0 2 0 0\n0 3 0 1e-3\n4e0 5 6 0.5")
    seed("circles", "three_fibers.txt", "# measured\n0 0 0.2\n\n  0.5 0 0.2   # right\r\n"
         "-0.5 0 0.2\n")
    seed("circles", "ring.txt", "".join(
        "%g %g 0.1\n" % (0.6 * x, 0.6 * y) for x, y in
        [(1, 0), (0, 1), (-1, 0), (0, -1), (0.7, 0.7), (-0.7, -0.7)]))


# --- PLY -------------------------------------------------------------------------------

PLY_VERTS = [(0, 0, 0, 0, 0, 1, 0, 0), (1, 0, 0, 0, 0, 1, 1, 0),
             (1, 1, 0, 0, 0, 1, 1, 1), (0, 1, 0, 0, 0, 1, 0, 1)]


def ply_header(fmt, extra=""):
    return ("ply\nformat %s 1.0\ncomment loom fuzz seed\nelement vertex 4\n"
            "property float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\n"
            "property float u\nproperty float v\n%s"
            "element face 1\nproperty list uchar int vertex_indices\n"
            "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
            "end_header\n" % (fmt, extra))


def ply_seeds():
    body = "".join(" ".join("%g" % x for x in v) + "\n" for v in PLY_VERTS)
    seed("ply", "ascii.ply", ply_header("ascii") + body + "4 0 1 2 3\n0 1\n")
    for fmt, end in [("binary_little_endian", "<"), ("binary_big_endian", ">")]:
        data = ply_header(fmt).encode()
        for v in PLY_VERTS:
            data += struct.pack(end + "8f", *v)
        data += struct.pack(end + "B4i", 4, 0, 1, 2, 3) + struct.pack(end + "2i", 0, 1)
        seed("ply", fmt + ".ply", data)
    data = ("ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
            "property double x\nproperty double y\nproperty double z\n"
            "property uchar red\nelement face 1\n"
            "property list uint8 uint32 vertex_index\nend_header\n").encode()
    for v in [(0, 0, 0), (1, 0, 0), (0, 1, 0)]:
        data += struct.pack("<3dB", *v, 200)
    seed("ply", "doubles_colour.ply", data + struct.pack("<B3I", 3, 0, 1, 2))


# --- .hair -----------------------------------------------------------------------------


def hair(strands, arrays, points, segments=None, thickness=None, default_segments=3):
    bits = arrays
    header = b"HAIR" + struct.pack("<IIII", len(strands), len(points), bits,
                                   default_segments)
    header += struct.pack("<ff3f", 0.02, 0.0, 0.5, 0.4, 0.3)
    header += b"loom fuzz seed".ljust(88, b"\0")
    data = header
    if bits & 1:
        data += struct.pack("<%dH" % len(strands), *strands)
    data += b"".join(struct.pack("<3f", *p) for p in points)
    if bits & 4:
        data += struct.pack("<%df" % len(points), *thickness)
    if bits & 8:
        data += struct.pack("<%df" % len(points), *[0.1] * len(points))
    if bits & 16:
        data += b"".join(struct.pack("<3f", 0.5, 0.3, 0.2) for _ in points)
    return data


def hair_seeds():
    points = [(0, 0, 0), (0, 0, 1), (0, 0.2, 2), (1, 0, 0), (1, 0.5, 1)]
    seed("hair", "segments_thickness.hair",
         hair([2, 1], 1 | 2 | 4, points, thickness=[0.02, 0.03, 0.01, 0.02, 0.02]))
    seed("hair", "all_arrays.hair",
         hair([2, 1], 1 | 2 | 4 | 8 | 16, points, thickness=[0.02] * 5))
    seed("hair", "default_segments.hair",
         hair([0, 0], 2, [(0, 0, 0), (0, 1, 0), (0, 2, 0), (0, 3, 0), (1, 0, 0),
                          (1, 1, 0), (1, 2, 0), (1, 3, 0)]))
    put(ASSETS, "strands.hair", hair([2, 1], 1 | 2, points))


# --- Images ----------------------------------------------------------------------------


def pfm(kind, w, h, little, scale=1.0):
    end = "<" if little else ">"
    channels = 3 if kind == "PF" else 1
    head = "%s\n%d %d\n%g\n" % (kind, w, h, -scale if little else scale)
    values = [float((i * 7) % 11) / 10 for i in range(w * h * channels)]
    return head.encode() + struct.pack(end + "%df" % len(values), *values)


def png(w, h, colour_type, depth, rows, palette=None):
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    raw = b"".join(b"\0" + row for row in rows)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth,
                                                              colour_type, 0, 0, 0))
    if palette:
        data += chunk(b"PLTE", palette)
    return data + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def half(x):
    return struct.pack("<e", x)


def exr(w, h, channels, pixel_type, compression, data_window=None):
    """A scan-line OpenEXR file; pixel_type 1 = half, 2 = float; compression 0 = none,
    2 = ZIPS (one line per block), 3 = ZIP (16 lines per block)."""
    x0, y0, x1, y1 = data_window or (0, 0, w - 1, h - 1)

    def attr(name, kind, value):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack(
            "<i", len(value)) + value
    chlist = b"".join(c.encode() + b"\0" + struct.pack("<iB3xii", pixel_type, 0, 1, 1)
                      for c in sorted(channels)) + b"\0"
    header = (attr("channels", "chlist", chlist)
              + attr("compression", "compression", bytes([compression]))
              + attr("dataWindow", "box2i", struct.pack("<4i", x0, y0, x1, y1))
              + attr("displayWindow", "box2i", struct.pack("<4i", 0, 0, w - 1, h - 1))
              + attr("lineOrder", "lineOrder", b"\0")
              + attr("pixelAspectRatio", "float", struct.pack("<f", 1))
              + attr("screenWindowCenter", "v2f", struct.pack("<2f", 0, 0))
              + attr("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0")
    width, lines = x1 - x0 + 1, y1 - y0 + 1
    per_block = {0: 1, 2: 1, 3: 16}[compression]

    def line(y):
        out = b""
        for c in sorted(channels):
            for x in range(width):
                v = (x + y + ord(c)) % 5 / 4
                out += half(v) if pixel_type == 1 else struct.pack("<f", v)
        return out

    def zip_block(raw):
        # OpenEXR's ZIP: bytes split into even and odd halves, delta coded, deflated.
        t = bytearray(raw[0::2] + raw[1::2])
        prev = t[0]
        for i in range(1, len(t)):
            d = (t[i] - prev + 128) & 0xFF
            prev = t[i]
            t[i] = d
        packed = zlib.compress(bytes(t))
        return packed if len(packed) < len(raw) else raw

    blocks = []
    for first in range(y0, y1 + 1, per_block):
        raw = b"".join(line(y) for y in range(first, min(first + per_block, y1 + 1)))
        blocks.append(struct.pack("<i", first) + (
            raw if compression == 0 else zip_block(raw)))
    blocks = [b[:4] + struct.pack("<i", len(b) - 4) + b[4:] for b in blocks]
    start = 8 + len(header) + 8 * len(blocks)
    offsets, pos = [], start
    for b in blocks:
        offsets.append(pos)
        pos += len(b)
    return (struct.pack("<ii", 20000630, 2) + header
            + b"".join(struct.pack("<Q", o) for o in offsets) + b"".join(blocks))


def image_seeds():
    seed("pfm", "rgb_little.pfm", pfm("PF", 4, 3, True))
    seed("pfm", "rgb_big.pfm", pfm("PF", 3, 2, False, 2.0))
    seed("pfm", "grey_little.pfm", pfm("Pf", 5, 2, True, 0.5))
    rgb_rows = [bytes((x * 60 + y * 20) % 256 for x in range(12)) for y in range(3)]
    seed("png_jpeg", "rgb8.png", png(4, 3, 2, 8, rgb_rows))
    seed("png_jpeg", "grey16.png",
         png(3, 2, 0, 16, [struct.pack(">3H", 0, 30000, 65535)] * 2))
    seed("png_jpeg", "grey_alpha.png", png(2, 2, 4, 8, [b"\x10\xff\x80\x00"] * 2))
    seed("png_jpeg", "rgba8.png", png(2, 2, 6, 8, [bytes(range(8))] * 2))
    seed("png_jpeg", "palette.png",
         png(4, 2, 3, 8, [b"\0\1\2\1"] * 2, palette=bytes([255, 0, 0, 0, 255, 0, 0, 0,
                                                          255])))
    seed("exr", "rgb_half_none.exr", exr(4, 3, "RGB", 1, 0))
    seed("exr", "rgb_float_zips.exr", exr(5, 4, "RGB", 2, 2))
    seed("exr", "rgba_half_zip.exr", exr(6, 20, "ABGR", 1, 3))
    seed("exr", "y_float_window.exr", exr(6, 5, "Y", 2, 0, data_window=(1, 1, 3, 2)))
    put(ASSETS, "sky.exr", exr(8, 4, "RGB", 1, 3))


# --- Assets ----------------------------------------------------------------------------


def asset_files():
    put(ASSETS, "mesh.obj", OBJ)
    put(ASSETS, "curves.txt", CURVES)
    with open(os.path.join(CORPUS, "ply", "binary_little_endian.ply"), "rb") as f:
        put(ASSETS, "mesh.ply", f.read())
    for name in ["plain_patch.json", "thread_sim3d.json"]:
        with open(os.path.join(ROOT, "scenes", name)) as f:
            put(ASSETS, name, compact(json.load(f)))
    put(ASSETS, "fabric_yarns.xml", localised(scene_file("fabric_yarns.xml")))
    put(ASSETS, "common.xml", localised(scene_file("yarn_plane/common.xml")))
    # hairball.xml's curves, cut to its first strands.
    strands = scene_file("hairball.txt").split("\n\n")[:8]
    put(ASSETS, "hairball.txt", "\n\n".join(strands).strip() + "\n")


if __name__ == "__main__":
    wif_seeds()
    scene_seeds()
    json_seeds()
    text_seeds()
    ply_seeds()
    hair_seeds()
    image_seeds()
    asset_files()
