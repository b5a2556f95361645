<!-- Woven cloth wrapped around a cylinder (two-scale rendering, docs/render.md): a patch
     from `loom weave` instanced over the cylinder's UVs, thread BCSDF yarns, a square
     area light to the left of the camera and a dim sky. The defaults render a plain weave
     at 30 threads per cm, threads 0.9 of their spacing, in undyed thread
     (scenes/plain_cloth.json: loom weave --pattern plain --density 30 --thickness 0.9).
     Relative file names in a scene, those given with -D among them, resolve against the
     scene's folder (scenes/), not the current one, so a patch of your own is given by
     its absolute path:
       build/loom weave --pattern plain --density 30 --out plain.json
       build/loom render scenes/fabric_cylinder.xml -D patch=$PWD/plain.json --out cloth.exr
     The patch lies on the cylinder at its own size in mm (its lattice, a along the
     weft, b along the warp): a patch woven at a real density (`loom weave --density`)
     gives a cloth of that density;
     yarns: the file defining the fiber bsdfs `warp` and `weft` (fabric_yarns.xml: the
     thread BCSDF; any file with those two ids, e.g. plies of Chiang `hair`);
     thread: the loom.thread/1 file of both yarns; warp_sigma / weft_sigma: the yarns'
     absorption (per thread radius, replacing the file's); alpha_scale and
     height_scale: the longitudinal roughness and the yarn amplitude (supplement Fig. 12);
     light_size and light_radiance: the square light's half-side in mm and its radiance
     (a smaller light draws sharper highlights).
     Its twin: `loom predict` builds this scene as values (src/loom/predict/
     cloth_cylinder.h, ClothCylinder); tests/predict/cloth_cylinder_test.cpp holds the two
     to the same pixels, so change both together. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="384"/>
    <default name="patch" value="plain_cloth.json"/>
    <default name="yarns" value="fabric_yarns.xml"/>
    <default name="thread" value="thread_sim3d.json"/>
    <default name="warp_sigma" value="0.28"/>
    <default name="weft_sigma" value="0.28"/>
    <default name="alpha_scale" value="1"/>
    <default name="height_scale" value="1"/>
    <default name="light_size" value="15"/>
    <default name="light_radiance" value="200"/>
    <integrator type="path">
        <integer name="max_depth" value="24"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="32"/>
        <transform name="to_world">
            <lookat origin="0, -160, 30" target="0, 0, 0" up="0, 0, 1"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>
    <emitter type="constant">
        <rgb name="radiance" value="0.03"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="$light_size"/>
            <rotate x="1" angle="-90"/>
            <rotate z="1" angle="-35"/>
            <translate value="-90, -130, 50"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="$light_radiance"/>
        </emitter>
    </shape>
    <include filename="$yarns"/>
    <!-- Radius 30 mm, 80 mm tall: u = angle / 2 pi, v along the axis (docs/scenes.md). -->
    <shape type="cylinder">
        <point name="p0" value="0, 0, -40"/>
        <point name="p1" value="0, 0, 40"/>
        <float name="radius" value="30"/>
        <bsdf type="fabric">
            <string name="filename" value="$patch"/>
            <float name="height_scale" value="$height_scale"/>
            <ref name="warp" id="warp"/>
            <ref name="weft" id="weft"/>
        </bsdf>
    </shape>
</scene>
